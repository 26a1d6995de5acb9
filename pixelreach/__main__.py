"""``python -m pixelreach <command> [arguments]``: the console scripts under one name."""

from __future__ import annotations

import sys

COMMANDS = ("train", "evaluate", "study", "bench", "reproduce", "lesson")


def main() -> int:
    if len(sys.argv) < 2 or sys.argv[1] not in COMMANDS:
        print(f"usage: python -m pixelreach {{{','.join(COMMANDS)}}} [arguments]", file=sys.stderr)
        return 2
    command = sys.argv.pop(1)
    sys.argv[0] = f"pixelreach-{command}"
    if command == "train":
        from pixelreach.training.app import train

        train()
        return 0
    if command == "evaluate":
        from pixelreach.training.app import evaluate_main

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
