import pytest
import torch


@pytest.fixture(autouse=True)
def one_torch_thread():
    """Small MLP batches gain nothing from threads, and on shared cores torch's OpenMP
    threads spin for many times the work."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)
