"""Evaluate a trained run greedily: `python evaluate.py checkpoint=<run dir> episodes=100
sim_gap=true video=true` (the installed `pixelreach-evaluate`; see README)."""

from pixelreach.cli.app import evaluate_main

if __name__ == "__main__":
    evaluate_main()
