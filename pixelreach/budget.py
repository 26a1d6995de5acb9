"""What a run will ask of the machine, estimated from its config before anything is built.

Each agent states its footprint (``Agent.footprint``): the bytes its replay, networks and update
batches hold, and the floating-point operations one agent step's updates cost, each part named
by the config key that sizes it. ``check`` refuses, in one line, a run whose memory exceeds what
the machine has available, or whose agent step would take longer than ``MAX_STEP_SECONDS``:
its floating-point operations at the machine's measured matrix-multiply speed, plus its network
updates at the measured cost of one small network's update. The second is what a small network
costs: an update of a 32-wide MLP spends a fraction of a millisecond in PyTorch's dispatch and
the optimizer's bookkeeping, whatever few operations it holds, and counted as operations alone
its estimate would be 10-100 times low. Networks are built on PyTorch's meta device (shapes
only, so a network of a terabyte costs nothing to size) and their operations counted from their
layers' shapes, without running them.
"""

from __future__ import annotations

import functools
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import torch
from torch import nn

from pixelreach import checks

MAX_STEP_SECONDS = 60.0  # one agent step's updates: a run of even 1,000 steps takes 17 hours


@dataclass(frozen=True)
class Part:
    """One part of a footprint: the key that sizes it, that key's value, and the amount."""

    key: str
    value: Any
    what: str
    amount: float  # bytes in Footprint.memory, floating-point operations in Footprint.flops


@dataclass
class Footprint:
    memory: list[Part] = field(default_factory=list)
    """Bytes held while training (replay, networks with their optimizer state, batches)."""
    flops: list[Part] = field(default_factory=list)
    """Floating-point operations of one agent step's updates."""
    updates: list[Part] = field(default_factory=list)
    """Network updates of one agent step (each a forward, a backward and an optimizer step of
    one network): their fixed cost, which a small network's operations do not show."""


def available_memory_bytes() -> int | None:
    """MemAvailable from /proc/meminfo, else sysconf's available pages, else None."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, OSError, ValueError):
        return None


@functools.cache
def machine_flops() -> float:
    """Floating-point operations per CPU second of a 256 x 256 float32 matrix product on one
    torch thread, as a run trains (train.torch_threads): measured once, over about 20 ms, best
    of three rounds. One thread and CPU time, because on a busy machine neither the wait for a
    core nor threads spinning for a descheduled sibling is what a step costs: with three runs on
    two cores, two threads timed by the wall clock read 1-2 GFLOP/s, one thread's CPU time 88."""
    a = torch.ones(256, 256)
    best, threads = 0.0, torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        for _ in range(3):
            start, cpu, n = time.perf_counter(), time.process_time(), 0
            while time.perf_counter() - start < 0.007 or time.process_time() - cpu < 0.002:
                a @ a
                n += 1
            best = max(best, n * 2 * 256**3 / (time.process_time() - cpu))
    finally:
        torch.set_num_threads(threads)
    return best


@functools.cache
def update_seconds() -> float:
    """CPU seconds of one small network's update, the fixed cost each network update carries:
    the forward, backward and Adam step of an MLP of two 32-wide layers on a batch of 16, as a
    run trains (one torch thread), measured once over about 20 ms, best of three rounds. An
    agent's own update costs more than this (SAC's, of its critics and actor, about 2.5 times:
    a replay sample, targets, losses), so an estimate of its updates from it is a lower bound."""
    with torch.random.fork_rng(devices=[]):  # its initial weights leave a run's draws alone
        net = nn.Sequential(
            nn.Linear(8, 32), nn.ReLU(), nn.Linear(32, 32), nn.ReLU(), nn.Linear(32, 1)
        )
    optimizer = torch.optim.Adam(net.parameters(), lr=1e-3)
    x, y = torch.ones(16, 8), torch.zeros(16, 1)

    def update() -> None:
        loss = ((net(x) - y) ** 2).mean()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()

    best, threads = float("inf"), torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        update()  # the first builds Adam's state
        for _ in range(3):
            start, cpu, n = time.perf_counter(), time.process_time(), 0
            while time.perf_counter() - start < 0.007 or time.process_time() - cpu < 0.002:
                update()
                n += 1
            best = min(best, (time.process_time() - cpu) / n)
    finally:
        torch.set_num_threads(threads)
    return best


def on_meta(build: Callable[[], nn.Module]) -> tuple[nn.Module, int]:
    """A network built on the meta device (shapes, no storage) and its parameter count."""
    with torch.device("meta"):
        net = build()
    return net, sum(p.numel() for p in net.parameters())


def conv_hw(conv: nn.Conv2d, hw: tuple[int, int]) -> tuple[int, int]:
    """The (height, width) a 2-D convolution makes of an (height, width) input."""
    return tuple(
        (n + 2 * p - d * (k - 1) - 1) // s + 1
        for n, k, s, p, d in zip(
            hw, conv.kernel_size, conv.stride, conv.padding, conv.dilation, strict=True
        )
    )


def forward_flops(net: nn.Module, hw: tuple[int, int] = (1, 1)) -> float:
    """Multiply-adds (2 operations each) of one sample's forward pass through every Conv2d,
    Linear and LSTMCell of ``net``, convolutions taken in the order they were registered on an
    (height, width) input; normalisations and activations, a few operations an element, are
    left out."""
    total = 0.0
    for m in net.modules():
        if isinstance(m, nn.Conv2d):
            hw = conv_hw(m, hw)
            k = m.kernel_size[0] * m.kernel_size[1]
            total += 2 * m.in_channels // m.groups * m.out_channels * k * hw[0] * hw[1]
        elif isinstance(m, nn.Linear):
            total += 2 * m.in_features * m.out_features
        elif isinstance(m, nn.LSTMCell):
            total += 2 * 4 * m.hidden_size * (m.input_size + m.hidden_size)
    return total


def gib(n: float) -> str:
    return f"{n / 2**30:.1f} GiB"


def check(footprint: Footprint) -> None:
    """Raise ConfigError, naming the key of the largest part, where the run cannot fit in the
    memory available or one agent step would take longer than MAX_STEP_SECONDS."""
    need = sum(p.amount for p in footprint.memory)
    have = available_memory_bytes()
    if footprint.memory and have is not None and need > have:
        big = max(footprint.memory, key=lambda p: p.amount)
        parts = ", ".join(
            f"{p.what} {gib(p.amount)}"
            for p in sorted(footprint.memory, key=lambda p: -p.amount)
            if p.amount >= 2**27 or p is big
        )
        checks.require(
            big.key,
            big.value,
            False,
            f"makes the run need an estimated {gib(need)} ({parts}), more than the "
            f"{gib(have)} this machine has available",
        )
    flops = sum(p.amount for p in footprint.flops)
    updates = sum(p.amount for p in footprint.updates)
    # Under a GFLOP and a thousand updates a step (a second even at a millisecond each): no need
    # to time the machine.
    if flops < 1e9 and updates < 1000:
        return
    speed, each = machine_flops(), update_seconds()
    costs = [(p.amount / speed, p) for p in footprint.flops]
    costs += [(p.amount * each, p) for p in footprint.updates]
    seconds = sum(c for c, _ in costs)
    big = max(costs, key=lambda c: c[0])[1]
    checks.require(
        big.key,
        big.value,
        seconds <= MAX_STEP_SECONDS,
        f"makes one agent step's updates cost an estimated {seconds:,.0f} s: {updates:,.0f} "
        f"network updates at this machine's measured {each * 1e3:.2f} ms each, and "
        f"{flops:.2g} floating-point operations at this machine's measured "
        f"{speed / 1e9:.0f} GFLOP/s (the bound is {MAX_STEP_SECONDS:.0f} s a step)",
    )
