"""The one way pixelreach writes a file: to a temporary name beside it, flushed to disk, then
renamed over the target, so a reader (or a resume after a crash) sees the old file or the new
one, never half of one. Files get the user's umask, like any other file they create."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import secrets
from collections.abc import Iterator
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


PART = ".part"  # in a temporary's name: .<stem>.<8 hex>.part<suffix>


def remove_orphans(directory: Path) -> list[Path]:
    """Remove the temporaries that a process killed while writing left in ``directory`` (a
    video, a checkpoint): what a resume finds there before it writes its own."""
    orphans = [p for p in directory.glob(f".*{PART}*") if p.is_file()]
    for p in orphans:
        p.unlink(missing_ok=True)
    return orphans


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path to write ``path``'s new contents to (same folder, same suffix, so a
    writer that picks its format by extension still can); on success it is synced and renamed
    over ``path``, on any failure removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{secrets.token_hex(4)}{PART}{path.suffix}")
    try:
        yield tmp
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_bytes(data: bytes, path: str | Path) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(text: str, path: str | Path) -> Path:
    return write_bytes(text.encode(), path)


def write_json(data: dict, path: str | Path) -> Path:
    return write_text(json.dumps(data, indent=2, default=str) + "\n", path)


def write_csv(rows: list[dict], path: str | Path) -> Path:
    """``rows`` under a header of the first row's keys."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]) if rows else [], lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return write_text(buf.getvalue(), path)
