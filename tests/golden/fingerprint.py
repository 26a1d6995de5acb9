"""A short fingerprint of what this machine's numeric kernels compute.

The golden digests are exact bits, and bits follow the kernels that run, not the CPU's name:
OpenBLAS picks its kernels by CPU or by ``OPENBLAS_CORETYPE``, numpy dispatches its SIMD loops,
torch picks its convolution and GEMM kernels. So each golden set is keyed by the digest of a few
fixed computations of the kinds a rollout or an update does. Inputs are built from integers, so
they are the same bits everywhere; only the kernels can make the outputs differ."""

from __future__ import annotations

import hashlib
import math

import numpy as np

SEED = 20261220


def _inputs(shape: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
    """Uniform doubles in [-1, 1): rng.random() is exact integer arithmetic on every machine."""
    return rng.random(shape) * 2.0 - 1.0


def numpy_fingerprint() -> str:
    """The kinds the env does, in float64: small dense products (view matrices, rotations,
    AABBs), dots and norms of 3-vectors, square roots and clips in numpy; libm's scalar
    functions (the rewards and the placements call math.exp, cos, sin, atan2)."""
    rng = np.random.default_rng(SEED)
    h = hashlib.sha256()
    for n in (3, 4, 6, 8):
        a, b, v = _inputs((n, n), rng), _inputs((n, n), rng), _inputs((n,), rng)
        outs = (
            a @ b,
            a @ v,
            v @ v,
            np.dot(v, a[0]),
            np.abs(a) @ v,
            (a @ b @ a.T).T,
            np.linalg.norm(v),
            np.sqrt(np.abs(v)),
            np.cross(v[:3], a[1, :3]),
            np.clip(v * 3.0, -1.0, 1.0),
        )
        for out in outs:
            h.update(np.ascontiguousarray(out).tobytes())
        scalars = [
            f(x)
            for x in v.tolist()
            for f in (math.exp, math.cos, math.sin, lambda x: math.sqrt(abs(x)))
        ]
        h.update(np.array(scalars + [math.atan2(v[0], v[1])]).tobytes())
    return h.hexdigest()[:12]


def torch_fingerprint() -> str:
    """The kinds the DQN's update does, on one thread as the agent tests run: 5x5 stride-2
    convolutions, batch norm, a linear head, an LSTM cell, the Huber loss and its backward pass,
    an RMSprop and an Adam step, and torch's own random initialisers."""
    import torch
    import torch.nn.functional as F

    rng = np.random.default_rng(SEED + 1)

    def t(*shape: int) -> torch.Tensor:
        return torch.from_numpy(_inputs(shape, rng).astype(np.float32))

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    h = hashlib.sha256()
    try:
        with torch.random.fork_rng():
            torch.manual_seed(SEED)
            init = torch.empty(16, 3, 5, 5)
            torch.nn.init.kaiming_uniform_(init, a=5**0.5)
            for out in (init, torch.randn(37), torch.rand(37), torch.randint(0, 9, (37,))):
                h.update(out.numpy().tobytes())
        for side in (32, 64):
            x = t(8, 3, side, side)
            w1 = t(16, 3, 5, 5).mul_(0.2).requires_grad_()
            w2 = t(32, 16, 5, 5).mul_(0.1).requires_grad_()
            gamma, beta = torch.ones(32, requires_grad=True), torch.zeros(32, requires_grad=True)
            y = F.relu(F.conv2d(x, w1, t(16), stride=2))
            y = F.conv2d(y, w2, t(32), stride=2)
            y = F.relu(F.batch_norm(y, torch.zeros(32), torch.ones(32), gamma, beta, True))
            flat = y.flatten(1)
            head = t(4, flat.shape[1]).mul_(0.05).requires_grad_()
            cell = torch.nn.LSTMCell(flat.shape[1], 8)
            with torch.no_grad():
                for p in cell.parameters():
                    p.copy_(t(*p.shape).mul_(0.05))
            hx, cx = cell(flat)
            q = flat @ head.T + hx.sum(1, keepdim=True)
            loss = F.smooth_l1_loss(q.max(1).values, t(8))
            params = [w1, w2, gamma, beta, head, *cell.parameters()]
            loss.backward()
            for p in params:
                h.update(p.grad.numpy().tobytes())
            for opt in (
                torch.optim.RMSprop(params, lr=0.01),
                torch.optim.Adam(params, lr=0.001),
            ):
                opt.step()
            for m, k, n in ((4, 800, 2), (8, 800, 4), (8, 72, 8), (32, 64, 8)):
                h.update((t(m, k) @ t(k, n)).numpy().tobytes())
                h.update(torch.addmm(t(n), t(m, k), t(k, n)).numpy().tobytes())
            for out in (loss, q, cx, *params):
                h.update(out.detach().numpy().tobytes())
    finally:
        torch.set_num_threads(threads)
    return h.hexdigest()[:12]


def fingerprint(kinds: tuple[str, ...]) -> str:
    """ "numpy" for the env's rollouts, "numpy+torch" for the agent's: one key per kernel set."""
    parts = {"numpy": numpy_fingerprint, "torch": torch_fingerprint}
    return "-".join(parts[kind]() for kind in kinds)
