"""The command-line apps: Hydra entry points over the configs shipped in pixelreach/conf.

Installed as console scripts (``pixelreach-train``, ``pixelreach-evaluate``), reachable as
``python -m pixelreach train|evaluate ...``, and wrapped by the repository's train.py and
evaluate.py. The configs live inside the package, so an installed wheel runs from any directory.
Torch, Hydra and the rest are imported inside the entry points, so that a Ctrl-C while they load
is one line too.
"""

from __future__ import annotations

import signal
import sys

CONFIGS = "pkg://pixelreach.conf"


_signalled: list[str] = []  # the signals that arrived while starting up


def _as_interrupt(signum, frame):
    _signalled.append(signal.Signals(signum).name)
    raise KeyboardInterrupt(signal.Signals(signum).name)


def train() -> None:
    """``pixelreach-train [overrides]``: train (``-m`` sweeps), the report's values by default."""
    # SIGTERM stops like Ctrl-C (the loop's own handler takes over while it trains). Both are
    # also recorded: a library that imports its optional parts under a bare `except:` swallows
    # the KeyboardInterrupt, and the run would go on as if nothing had been pressed.
    signal.signal(signal.SIGTERM, _as_interrupt)
    signal.signal(signal.SIGINT, _as_interrupt)
    try:
        import hydra

        from pixelreach.training import agents, config, launch, preflight

        if _signalled:
            raise KeyboardInterrupt(_signalled[0])

        bad = agents.bad_agent_choice(sys.argv[1:])
        if bad:  # Hydra's own message for an unknown group option spans several lines
            print(f"error: bad config: {bad}", file=sys.stderr)
            sys.exit(2)
        config.register()
        try:
            sys.argv[1:] = preflight.prepare(sys.argv[1:])
        except preflight.Refused as err:
            preflight.refuse(err)
        if _signalled:
            raise KeyboardInterrupt(_signalled[0])
        hydra.main(version_base="1.3", config_path=CONFIGS, config_name="config")(launch.run_job)()
    except KeyboardInterrupt as err:  # while starting up or shutting down: nothing to resume
        print(f"error: interrupted ({err or 'SIGINT'}) before training started", file=sys.stderr)
        sys.exit(130)


def evaluate_main() -> None:
    """``pixelreach-evaluate checkpoint=<run dir> [episodes=100] [sim_gap=true]``."""
    import hydra

    from pixelreach.training import evaluate

    evaluate.register()
    hydra.main(version_base="1.3", config_path=CONFIGS, config_name="evaluate")(evaluate.cli)()
