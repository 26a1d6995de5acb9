"""The golden set a test checks bit for bit: the one whose fingerprints hold this machine's."""

from __future__ import annotations

import functools
import json

import pytest

from .fingerprint import fingerprint
from .record import KINDS, SETS


@functools.cache
def _fingerprint(kind: str) -> str:
    return fingerprint(KINDS[kind])


def golden_digests(kind: str) -> dict[str, str]:
    """This machine's recorded digests of ``kind`` ("env" or "agent"); skips when none is."""
    key = _fingerprint(kind)
    for entry in json.loads(SETS.read_text())[kind]:
        if key in entry["fingerprints"]:
            return entry["digests"]
    pytest.skip(
        f"no golden {kind} digests for kernel fingerprint {key}: "
        "`make golden` records them (the behaviour guard still runs)"
    )
