"""Where the arm's tip can go in its x–z plane: the bounds that goal regions are checked against,
and the inverse kinematics of the two links (pure maths, no pybullet).

Positions are polar about joint1's pivot (0, PIVOT_Z): a radius rho (m) and a tilt phi (rad) from
the vertical toward +x, joint1's own sense, so the tip of the straight arm at joint1 = q sits at
phi = q. With the elbow bent by q2 >= 0 the tip lies at radius
rho(q2) = sqrt(l1^2 + l2^2 + 2 l1 l2 cos q2) and tilt q1 + beta(rho), beta the elbow's offset.
"""

from __future__ import annotations

import math

from pixelreach.sim import JOINT_RANGE, LINK1, LINK2, PIVOT_Z

# The probe reaches 0.07 m back from the tip and is 0.01 m thick: a tip within the tolerance of
# a goal this high above the ground threshold cannot ground the probe.
PROBE_CLEARANCE = 0.08  # metres


def radius_of(q2: float) -> float:
    """Tip distance (m) from joint1's pivot with the elbow at ``q2`` rad."""
    return math.sqrt(LINK1**2 + LINK2**2 + 2 * LINK1 * LINK2 * math.cos(q2))


RADIUS_REACH = (radius_of(JOINT_RANGE[1]), LINK1 + LINK2)  # (0.816, 1.505) m, elbow q2 in [0, 2]


def elbow(rho: float) -> tuple[float, float]:
    """(q2, beta): the elbow angle (>= 0) that puts the tip at radius ``rho`` and the tilt it adds
    to joint1's."""
    c = (rho * rho - LINK1**2 - LINK2**2) / (2 * LINK1 * LINK2)
    q2 = math.acos(min(1.0, max(-1.0, c)))
    return q2, math.atan2(LINK2 * math.sin(q2), LINK1 + LINK2 * math.cos(q2))


def angle_reach(rho_low: float, rho_high: float) -> tuple[float, float]:
    """The tilts (rad) reachable at every radius of [rho_low, rho_high]: beta shrinks as the arm
    straightens, so the low end is set by the smallest radius and the high end by the largest."""
    return JOINT_RANGE[0] + elbow(rho_low)[1], JOINT_RANGE[1] + elbow(rho_high)[1]


def lowest_z(radius_range, angle_range) -> float:
    """The lowest height (m) of a polar box of goals."""
    heights = [r * math.cos(a) for r in radius_range for a in angle_range]
    if any(angle_range[0] <= k * math.pi <= angle_range[1] for k in (-1, 1)):
        heights.append(-radius_range[1])  # straight down lies inside
    return PIVOT_Z + min(heights)


def to_xz(rho: float, phi: float) -> tuple[float, float]:
    """World (x, z) of the polar position (rho, phi)."""
    return rho * math.sin(phi), PIVOT_Z + rho * math.cos(phi)


def inverse_kinematics(x: float, z: float) -> tuple[float, float]:
    """(joint1, joint2) in rad, elbow toward +z/+x (q2 >= 0), that put the tip at (x, z)."""
    dx, dz = x, z - PIVOT_Z
    q2, beta = elbow(math.hypot(dx, dz))
    return math.atan2(dx, dz) - beta, q2
