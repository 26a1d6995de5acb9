"""The command-line apps: Hydra entry points over the configs shipped in pixelreach/conf.

Installed as console scripts (``pixelreach-train``, ``pixelreach-evaluate``), reachable as
``python -m pixelreach train|evaluate ...``, and wrapped by the repository's train.py and
evaluate.py. The configs live inside the package, so an installed wheel runs from any directory.
Torch, Hydra and the rest are imported inside the entry points, so that a Ctrl-C while they load
is one line too.
"""

from __future__ import annotations

import sys

from pixelreach.training import startup

CONFIGS = "pkg://pixelreach.conf"


def train() -> None:
    """``pixelreach-train [overrides]``: train (``-m`` sweeps), the report's values by default."""
    # Ctrl-C and SIGTERM are recorded until the loop's own handler takes over, and acted on
    # after the imports, after the preflight, and before the run starts (training/startup.py).
    startup.install()
    try:
        import hydra

        from pixelreach.training import agents, config, launch, preflight

        startup.check()
        bad = agents.bad_agent_choice(sys.argv[1:])
        if bad:  # Hydra's own message for an unknown group option spans several lines
            print(f"error: bad config: {bad}", file=sys.stderr)
            sys.exit(2)
        config.register()
        try:
            sys.argv[1:] = preflight.prepare(sys.argv[1:])
        except preflight.Refused as err:
            preflight.refuse(err)
        startup.check()
        hydra.main(version_base="1.3", config_path=CONFIGS, config_name="config")(launch.run_job)()
    except KeyboardInterrupt as err:  # while starting up: nothing to resume
        print(f"error: interrupted ({err or 'SIGINT'}) before training started", file=sys.stderr)
        sys.exit(130)
    finally:  # however it ends, what it wrote is final: a signal now would only kill the exit
        startup.done()


def evaluate_main() -> None:
    """``pixelreach-evaluate checkpoint=<run dir> [episodes=100] [sim_gap=true]``."""
    startup.install()  # as train(): recorded while loading, raised where it lands once playing
    try:
        import hydra

        from pixelreach.training import evaluate, preflight

        startup.check()
        evaluate.register()
        try:
            preflight.check_evaluate(sys.argv[1:])
        except preflight.Refused as err:
            preflight.refuse(err)
        startup.check()
        hydra.main(version_base="1.3", config_path=CONFIGS, config_name="evaluate")(evaluate.cli)()
    except KeyboardInterrupt as err:  # its results are written at the end, atomically
        why = err or "SIGINT"
        print(f"error: interrupted ({why}) before the results were written", file=sys.stderr)
        sys.exit(130)
    finally:
        startup.done()
