"""train.keep_heap: glibc's malloc keeps freed pages mapped, so the next update's buffers reuse
them instead of faulting fresh ones in."""

import subprocess
import sys

import pytest

# Three 20 MiB blocks written and freed, then how much more memory the process holds than before
# (its resident set, MiB). Under glibc's defaults blocks that large are mmap'd and unmapped on
# free, so nothing stays; with the thresholds fixed they come from the heap and stay mapped.
HELD = """
import sys
import numpy as np
from pixelreach.training import heap

def resident() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 2**20

if sys.argv[1] == "keep":
    assert heap.keep_freed_memory()
before = resident()
blocks = [np.ones(20 * 2**20 // 8) for _ in range(3)]
del blocks
print(resident() - before)
"""


def held_mib(mode: str) -> float:
    out = subprocess.run(
        [sys.executable, "-c", HELD, mode], capture_output=True, text=True, check=True
    )
    return float(out.stdout)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc")
def test_freed_blocks_stay_mapped_only_when_kept():
    assert held_mib("system") < 10  # given back to the OS at once
    assert held_mib("keep") > 50  # 60 MiB kept for the next round
