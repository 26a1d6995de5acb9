"""The real train.py and evaluate.py in subprocesses, for the CLI tests of this folder."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
# A run of a few seconds through every code path (and a few seconds more with a video).
TINY = ["+experiment=debug", "train.episodes=2", "env.max_steps=10", "train.video_episodes=0"]


def run_cli(
    script: str, *args: str, cwd: Path = ROOT, timeout: float = 300, **kw
) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / script), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        **kw,
    )


def start_cli(script: str, *args: str, cwd: Path = ROOT, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(ROOT / script), *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kw,
    )


def one_line_error(proc) -> str:
    """The single ``error: ...`` line a refused command prints (and nothing else on stderr)."""
    err = proc.stderr if isinstance(proc.stderr, str) else proc.stderr.read()
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


def tree(path: Path) -> dict[str, tuple[int, int]]:
    """Every file and folder under ``path`` with its size and mtime: to show nothing changed."""
    if not path.exists():
        return {}
    if path.is_file():
        st = path.stat()
        return {".": (st.st_size, st.st_mtime_ns)}
    return {
        str(p.relative_to(path)): (p.stat().st_size if p.is_file() else -1, p.stat().st_mtime_ns)
        for p in sorted(path.rglob("*"))
    }


@pytest.fixture
def cli():
    class CLI:
        run = staticmethod(run_cli)
        start = staticmethod(start_cli)
        error = staticmethod(one_line_error)
        tree = staticmethod(tree)
        tiny = TINY

    return CLI
