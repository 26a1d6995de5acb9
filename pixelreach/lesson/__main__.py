"""python -m pixelreach.lesson: the course page's hill climber; `... claims`: its reward claims
measured with SAC (claims.py); `... simgap`: SAC trained clean and randomised, on the sim gap."""

import sys

if len(sys.argv) > 1 and sys.argv[1] in ("claims", "simgap"):
    command = sys.argv.pop(1)
    if command == "claims":
        from pixelreach.lesson.claims import main
    else:
        from pixelreach.lesson.simgap_sac import main
else:
    from pixelreach.lesson.hill_climb import main

sys.exit(main())
