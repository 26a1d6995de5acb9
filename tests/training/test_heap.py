"""train.keep_heap: glibc's malloc keeps freed pages mapped, so a loop that frees and
allocates tens of MiB, as an update does, stops faulting its pages in afresh."""

import subprocess
import sys

import pytest

# Three 20 MiB blocks freed together, twenty times over, counting the minor page faults of the
# rounds after the first: under glibc's defaults the heap's free top is given back to the OS
# from time to time and faulted in again (how often depends on the kernel's huge pages).
CHURN = """
import resource, sys
import numpy as np
from pixelreach.training import heap
if sys.argv[1] == "keep":
    assert heap.keep_freed_memory()
def rounds(n):
    for _ in range(n):
        blocks = [np.ones(20 * 2**20 // 8) for _ in range(3)]
        del blocks
rounds(1)
before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
rounds(20)
print(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
"""


def faults(mode: str) -> int:
    out = subprocess.run(
        [sys.executable, "-c", CHURN, mode], capture_output=True, text=True, check=True
    )
    return int(out.stdout)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc")
def test_kept_pages_are_not_faulted_in_again():
    system, kept = faults("system"), faults("keep")
    assert system > 1000  # the defaults fault pages in again (about 20,000 on the EPYC)
    assert kept * 10 < system  # kept: none, or hardly any
