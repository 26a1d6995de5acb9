import sys

from pixelreach.lesson.hill_climb import main

sys.exit(main())
