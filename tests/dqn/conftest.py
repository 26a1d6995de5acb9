import pytest
import torch


@pytest.fixture(autouse=True)
def one_torch_thread():
    """Small-batch convs gain little from threads, and oversubscribed cores (parallel test
    runs, a busy CI box) make torch's OpenMP threads spin for many times the work."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)
