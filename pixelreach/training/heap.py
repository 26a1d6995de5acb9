"""Keep freed memory in the process instead of handing it back to the OS after every update.

glibc's malloc serves a large block with mmap (above a threshold it adapts, at most 32 MiB)
and gives the free top of its heap back to the OS once more than twice that threshold lies
there. A pixel agent's update allocates and frees tens of MiB each time (its frames as floats,
the convolutions' activations and gradients). Under those defaults its buffers can return as
fresh pages that fault in one by one, at a large share of the update's time (docs/agents.md,
"Page faults", has the measurement). Whether they do depends on the
process's history (the blocks freed first set the thresholds), so one loop can run at either
speed. A fixed mmap threshold at glibc's maximum and a trim threshold of 256 MiB keep those
pages mapped every time. The process then holds its peak heap; the arithmetic, and so every
number, is the same.
"""

from __future__ import annotations

import ctypes
import sys

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # mallopt's parameter numbers (malloc.h)
MMAP_THRESHOLD = 32 * 2**20  # bytes: glibc's largest on 64-bit; larger blocks are still mmap'd
TRIM_THRESHOLD = 256 * 2**20  # bytes of free heap top kept before any is given back


def keep_freed_memory() -> bool:
    """Set both thresholds for this whole process, from now on (nothing undoes it). False where
    malloc is not glibc's (macOS, Windows, musl's mallopt does nothing): the defaults stay."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(
        mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD) and mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD)
    )
