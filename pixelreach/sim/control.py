"""The original's two discrete control laws (reference §1.4); pure joint-space arithmetic."""

from __future__ import annotations

import numpy as np

CONTROLS = ("position", "velocity")


def decode_action(action: int, n_joints: int) -> tuple[int, float]:
    """Action a moves joint a // 2: even actions push it +, odd actions -."""
    if not 0 <= action < 2 * n_joints:
        raise ValueError(f"action must be in [0, {2 * n_joints}), got {action}")
    return action // 2, (1.0 if action % 2 == 0 else -1.0)


def position_targets(targets, action, lower, upper, delta: float) -> np.ndarray:
    """Absolute joint targets, the chosen one nudged by ±delta rad and clamped to its limits."""
    joint, sign = decode_action(action, len(targets))
    new = np.array(targets, dtype=np.float64)
    # min/max rather than np.clip, which costs microseconds on a scalar
    new[joint] = min(max(new[joint] + sign * delta, lower[joint]), upper[joint])
    return new


def velocity_targets(angles, velocities, action, lower, upper, delta: float, vmax: float):
    """Velocities in rad per step: nudge one by ±delta (clamped to ±vmax), then every joint moves
    by its velocity; a joint that reaches a limit stops there. Returns (targets, velocities)."""
    joint, sign = decode_action(action, len(angles))
    vel = np.array(velocities, dtype=np.float64)
    vel[joint] = np.clip(vel[joint] + sign * delta, -vmax, vmax)
    raw = np.asarray(angles, dtype=np.float64) + vel
    targets = np.clip(raw, lower, upper)
    vel[raw != targets] = 0.0
    return targets, vel
