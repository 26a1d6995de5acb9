"""The control laws: the original's two discrete ones and the course page's torques;
pure joint-space arithmetic.

``gain`` and ``bias`` are the sim gap's actuation error on each commanded increment: the joint
gets ``gain * increment + bias * |increment|`` (bias is a fraction of one full increment), and
``action=None`` (an action still in flight, with latency) commands nothing.
"""

from __future__ import annotations

import numpy as np


def decode_action(action: int, n_joints: int) -> tuple[int, float]:
    """Action a moves joint a // 2: even actions push it +, odd actions -."""
    if not 0 <= action < 2 * n_joints:
        raise ValueError(f"action must be in [0, {2 * n_joints}), got {action}")
    return action // 2, (1.0 if action % 2 == 0 else -1.0)


def position_targets(
    targets, action, lower, upper, delta: float, gain: float = 1.0, bias: float = 0.0
) -> np.ndarray:
    """Absolute joint targets, the chosen one nudged by ±delta rad and clamped to its limits."""
    new = np.array(targets, dtype=np.float64)
    if action is None:
        return new
    joint, sign = decode_action(action, len(targets))
    # min/max rather than np.clip, which costs microseconds on a scalar
    new[joint] = min(max(new[joint] + (sign * gain + bias) * delta, lower[joint]), upper[joint])
    return new


def velocity_targets(
    angles,
    velocities,
    action,
    lower,
    upper,
    delta: float,
    vmax: float,
    gain: float = 1.0,
    bias: float = 0.0,
):
    """Velocities in rad per step: nudge one by ±delta (clamped to ±vmax), then every joint moves
    by its velocity; a joint that reaches a limit stops there. Returns (targets, velocities)."""
    vel = np.array(velocities, dtype=np.float64)
    if action is not None:
        joint, sign = decode_action(action, len(angles))
        vel[joint] = np.clip(vel[joint] + (sign * gain + bias) * delta, -vmax, vmax)
    raw = np.asarray(angles, dtype=np.float64) + vel
    targets = np.clip(raw, lower, upper)
    vel[raw != targets] = 0.0
    return targets, vel


def joint_torques(
    action, max_torque: float, n_joints: int, gain: float = 1.0, bias: float = 0.0
) -> np.ndarray:
    """Torques (N·m) from an action in [-1, 1] per joint (a fraction of ``max_torque``; clipped),
    with the actuation error applied."""
    if action is None:
        return np.zeros(n_joints)
    fraction = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
    return (fraction * gain + bias) * max_torque
