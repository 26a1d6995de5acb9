"""``python -m pixelreach <command> [arguments]``: the console scripts under one name."""

from __future__ import annotations

import sys

COMMANDS = {
    "train": "train an agent (pixelreach-train; Hydra overrides, e.g. lr=0.01 objective=gripper)",
    "evaluate": "play a trained run's policy (pixelreach-evaluate checkpoint=<run dir>)",
    "study": "tables and figures of a sweep (pixelreach-study latest)",
    "bench": "speed and learning benchmarks (pixelreach-bench env|learn|sac|learner|...)",
    "reproduce": "the report's sessions, lr study and original agent (pixelreach-reproduce)",
    "lesson": "the course page's hill climber and claims (python -m pixelreach.lesson)",
}
USAGE = f"usage: python -m pixelreach {{{','.join(COMMANDS)}}} [arguments]"


def main() -> int:
    if len(sys.argv) >= 2 and sys.argv[1] in ("-h", "--help"):
        print(USAGE + "\n\ncommands:")
        for name, what in COMMANDS.items():
            print(f"  {name:<10} {what}")
        print("\n`python -m pixelreach <command> --help` shows a command's own options.")
        return 0
    if len(sys.argv) < 2 or sys.argv[1] not in COMMANDS:
        print(USAGE + " (--help lists them)", file=sys.stderr)
        return 2
    command = sys.argv.pop(1)
    sys.argv[0] = f"pixelreach-{command}"
    if command == "train":
        from pixelreach.cli.app import train

        train()
        return 0
    if command == "evaluate":
        from pixelreach.cli.app import evaluate_main

        evaluate_main()
        return 0
    if command == "study":
        from pixelreach.tools.study import main as run
    elif command == "bench":
        from pixelreach.tools.bench import main as run
    elif command == "reproduce":
        from pixelreach.tools.reproduce import main as run
    else:
        from pixelreach.lesson.hill_climb import main as run
    return run()


if __name__ == "__main__":
    sys.exit(main())
