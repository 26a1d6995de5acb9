"""Golden digests are kept per CPU family: numpy's BLAS and SIMD kernels, and torch's, round
small products differently on different instruction sets, so the same code gives other bits."""

import pytest

try:  # numpy 2
    from numpy._core._multiarray_umath import __cpu_features__
except ImportError:  # numpy 1 (the project allows >= 1.24)
    from numpy.core._multiarray_umath import __cpu_features__


def cpu_family() -> str:
    """ "avx512" or "avx2", as numpy dispatches its kernels; skips the test on other CPUs."""
    if __cpu_features__.get("AVX512F"):
        return "avx512"
    if __cpu_features__.get("AVX2"):
        return "avx2"
    pytest.skip("no golden digests recorded for a CPU without AVX2")
