"""The behaviour guard: a seeded rollout against the committed reference, within tolerances that
rounding stays far inside on every machine and a change of behaviour does not.

Measured on one machine under seven kernel sets (four OpenBLAS core types, torch's scalar
kernels, oneDNN limited to SSE4.1, MKL's compatible mode), the rollouts' largest differences
were: rewards and distances 6e-14 relative, torque-arm angles 3e-8, state observations 1.2e-7,
frames none; the agent's actions none, the first update's loss none, the second and third
updates' loss and mean Q 2.5e-4. A learning rate 1 % higher moves those by 6e-3 or more and
changes the actions; a discount 0.1 % higher moves the first loss by 9e-5 to 3e-4."""

from __future__ import annotations

import numpy as np

from .trajectories import FLOATS, env_arrays

ENV_RTOL = 1e-6  # positions, distances, speeds, rewards: |x - ref| <= 1e-6 max(|ref|, 1)
OBS_LEVELS = 1  # frames: within one intensity level of 255
STATE_RTOL = 1e-5  # state observations (float32): |x - ref| <= 1e-5 max(|ref|, 1)
# the agent: actions exact; the first update's loss and mean Q to 5 significant digits, the
# next two to 3 (relative to max(|ref|, 0.01))
AGENT_RTOL = (1e-5, 1e-3, 1e-3)
AGENT_FLOOR = 0.01


def _close(x: np.ndarray, ref: np.ndarray, rtol: float, floor: float = 1.0) -> np.ndarray:
    """|x - ref| <= rtol max(|ref|, floor): relative, and absolute near zero."""
    return np.abs(x - ref) <= rtol * np.maximum(np.abs(ref), floor)


def env_mismatches(records: list[dict], ref: dict[str, np.ndarray]) -> list[str]:
    """What differs between a rollout and the reference beyond the tolerances; [] if nothing."""
    got = env_arrays(records)
    if len(got["step"]) != len(ref["step"]):
        return [f"{len(got['step'])} observations, the reference has {len(ref['step'])}"]
    problems = []
    for key in ("outcome", "step", "terminated", "truncated"):
        bad = np.flatnonzero(got[key] != ref[key])
        if bad.size:
            i = bad[0]
            problems.append(f"{key} at record {i}: {got[key][i]!r}, reference {ref[key][i]!r}")
    for key in FLOATS:
        both_nan = np.isnan(got[key]) & np.isnan(ref[key])
        ok = both_nan | _close(got[key], ref[key], ENV_RTOL)
        if not ok.all():
            i = np.flatnonzero(~ok.reshape(len(ok), -1).all(axis=1))[0]
            problems.append(f"{key} at record {i}: {got[key][i]}, reference {ref[key][i]}")
    obs, ref_obs = got["obs"], ref["obs"]
    if obs.dtype == np.uint8:
        worst = int(np.abs(obs.astype(np.int16) - ref_obs.astype(np.int16)).max())
        if worst > OBS_LEVELS:
            problems.append(f"frames differ by up to {worst} intensity levels")
    elif not _close(obs, ref_obs, STATE_RTOL).all():
        problems.append(f"state observations differ by up to {np.abs(obs - ref_obs).max():.3g}")
    return problems


def agent_mismatches(traj: dict, ref: dict[str, np.ndarray]) -> list[str]:
    problems = []
    if list(ref["actions"]) != traj["actions"]:
        problems.append(f"actions {traj['actions']}, reference {list(ref['actions'])}")
    for key in ("loss", "q_mean"):
        got = np.asarray(traj[key][: len(AGENT_RTOL)])
        want = ref[key][: len(AGENT_RTOL)]
        ok = [
            _close(g, w, rtol, AGENT_FLOOR)
            for g, w, rtol in zip(got, want, AGENT_RTOL, strict=True)
        ]
        if len(got) != len(want) or not all(ok):
            problems.append(f"{key} of the first updates {got.tolist()}, reference {want.tolist()}")
    return problems
