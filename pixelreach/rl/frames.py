"""Image pieces every pixel agent shares: the conv block of its trunk and its live fraction, the
uint8-to-float input, frame stacks and DrQ's random shift on uint8 (B, H, W, C) batches."""

from __future__ import annotations

import contextlib
from collections import OrderedDict
from collections.abc import Callable, Iterator

import numpy as np
import torch
from torch import nn

from pixelreach.budget import conv_hw

# The trunk's nonlinearities, by name. "leaky_relu" keeps a slope of 0.01 below zero, so a
# unit whose input is negative for every frame still passes a gradient: a ReLU trunk can die
# (the same output for every frame, no gradient back past its dead units) and never recover.
ACTIVATIONS: dict[str, Callable[[], nn.Module]] = {
    "relu": lambda: nn.ReLU(inplace=True),
    "leaky_relu": lambda: nn.LeakyReLU(0.01, inplace=True),
}


def conv_block(
    c_in: int, c_out: int, i: int, batch_norm: bool, activation: str = "relu"
) -> list[tuple[str, nn.Module]]:
    """One 5x5/stride-2 conv (and BatchNorm), then the activation, named conv{i} / bn{i} /
    relu{i} (the name kept whichever activation, so checkpoints' keys do not depend on it)."""
    conv = [(f"conv{i}", nn.Conv2d(c_in, c_out, kernel_size=5, stride=2))]
    norm = [(f"bn{i}", nn.BatchNorm2d(c_out))] if batch_norm else []
    # In place: BatchNorm's backward (or the conv's, without it) needs its input, not its output,
    # so the output's buffer can be reused (the same values, one allocation less per block).
    # A leaky ReLU's backward reads its output's sign, which is its input's.
    return conv + norm + [(f"relu{i}", ACTIVATIONS[activation]())]


def conv_trunk(channels: int, batch_norm: bool, activation: str = "relu") -> nn.Sequential:
    """The pixel agents' trunk: three conv blocks, channels -> 16 -> 32 -> 32, no padding, then
    a flatten (800 features from 64 x 64). Every pixel agent's convolutions are these."""
    blocks = (
        conv_block(channels, 16, 1, batch_norm, activation)
        + conv_block(16, 32, 2, batch_norm, activation)
        + conv_block(32, 32, 3, batch_norm, activation)
    )
    return nn.Sequential(OrderedDict([*blocks, ("flatten", nn.Flatten())]))


def trunk_features(trunk: nn.Sequential, in_shape: tuple[int, int, int]) -> int:
    """The trunk's output size for (C, H, W) frames, from the convolutions' shapes, not a dummy
    forward: a network built on the meta device (pixelreach.budget sizes them there) has no
    values to run."""
    _, h, w = in_shape
    hw = (h, w)
    convs = [m for m in trunk if isinstance(m, nn.Conv2d)]
    for conv in convs:
        hw = conv_hw(conv, hw)
    if min(hw) < 1:  # a conv kernel larger than its input
        raise ValueError(f"input {h}x{w} is too small for three 5x5/stride-2 convs (min 29x29)")
    return int(convs[-1].out_channels * hw[0] * hw[1])


def live_fraction(hidden: torch.Tensor) -> torch.Tensor:
    """The fraction of a trunk's outputs (N, features) above 0 for at least one frame of the
    batch: 0 once a ReLU trunk has died, when its output is one constant for every frame."""
    return (hidden > 0).any(0).float().mean()


@contextlib.contextmanager
def live_outputs(trunk: nn.Module) -> Iterator[list[torch.Tensor]]:
    """Within it, the live_fraction of each output ``trunk`` gives with autograd on (an update's
    own pass, not its no-grad passes over s'), appended to the list it yields: read from the
    activations the update computes anyway, with no draw and no change to them."""
    seen: list[torch.Tensor] = []

    def record(module: nn.Module, inputs: object, output: torch.Tensor) -> None:
        if torch.is_grad_enabled():
            with torch.no_grad():
                seen.append(live_fraction(output))

    handle = trunk.register_forward_hook(record)
    try:
        yield seen
    finally:
        handle.remove()


def to_input(frames: np.ndarray, device: torch.device, scale: bool) -> torch.Tensor:
    """uint8 (..., H, W, C) → float (..., C, H, W) on the device, converted once; in [0, 1]
    when ``scale`` (the original fed 0-255). A float state (..., D) goes as it is."""
    if frames.dtype != np.uint8:
        return torch.from_numpy(frames).to(device, torch.float32)
    x = torch.from_numpy(frames).to(device).movedim(-1, -3).float()
    return x.div_(255.0) if scale else x


def stack_frames(frames: np.ndarray) -> np.ndarray:
    """(..., k, H, W, C) → (..., H, W, k·C): frames as channel groups, oldest first."""
    *lead, k, h, w, c = frames.shape
    return np.moveaxis(frames, -4, -2).reshape(*lead, h, w, k * c)


def random_shift(frames: np.ndarray, shift: int, rng: np.random.Generator) -> np.ndarray:
    """Pad each image by ``shift`` pixels (edge replication) and crop back at a random offset,
    drawn independently per sample from ``rng``: every output pixel is its source pixel moved
    by at most ±shift rows and columns (clamped at the border). shift 0 returns ``frames``."""
    if shift == 0:
        return frames
    b, h, w, _ = frames.shape
    padded = np.pad(frames, ((0, 0), (shift, shift), (shift, shift), (0, 0)), mode="edge")
    dy = rng.integers(0, 2 * shift + 1, size=b)
    dx = rng.integers(0, 2 * shift + 1, size=b)
    # One slice per sample: a (B, H, W) fancy index gathered pixel by pixel, 7x slower.
    return np.stack([p[y : y + h, x : x + w] for p, y, x in zip(padded, dy, dx, strict=True)])


class FrameStack:
    """The stack an agent acts on: its last k frames, oldest first, as (H, W, k·C) (the
    layout rl/stacks.stacks_at rebuilds from the replay). An episode's first frame fills it.

    It advances on every push: one push per env step, or the stacks acted on differ from the
    replay's.
    """

    def __init__(self, k: int) -> None:
        self.k = int(k)
        self.frames: np.ndarray | None = None  # (k, H, W, C), newest last; None: no episode
        self.current: np.ndarray | None = None  # the last push's stack

    def reset(self) -> None:
        self.frames = self.current = None

    def push(self, frame: np.ndarray) -> np.ndarray:
        """The stack with ``frame`` as its newest frame."""
        frame = np.asarray(frame)[None]
        if self.frames is None:
            self.frames = np.repeat(frame, self.k, axis=0)
        else:
            self.frames = np.concatenate([self.frames[1:], frame])
        self.current = stack_frames(self.frames)
        return self.current

    def load(self, frames: np.ndarray | None) -> None:
        """Continue from ``frames`` (k, H, W, C), as saved from ``frames`` (None: no episode)."""
        self.frames = frames
        self.current = None if frames is None else stack_frames(frames)

    @property
    def newest(self) -> np.ndarray | None:
        return None if self.frames is None else self.frames[-1]
