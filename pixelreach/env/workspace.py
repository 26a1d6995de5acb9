"""Where the arm's tip can go in its x–z plane: the bounds that goal regions are checked against,
and the inverse kinematics of the two links (pure maths, no pybullet), for a robot's ``Reach``.

Positions are polar about the shoulder's pivot (0, pivot_z): a radius rho (m) and a tilt phi
(rad) from the vertical toward +x, the shoulder's own sense, so the tip of the straight arm at
shoulder = q sits at phi = q. With the elbow bent by q2 >= 0 the tip lies at radius
rho(q2) = sqrt(l1^2 + l2^2 + 2 l1 l2 cos q2) and tilt q1 + beta(rho), beta the elbow's offset.
"""

from __future__ import annotations

import math

from pixelreach.sim import Reach

# The probe reaches 0.07 m back from the tip and is 0.01 m thick: a tip within the tolerance of
# a goal this high above the ground threshold cannot ground the probe.
PROBE_CLEARANCE = 0.08  # metres


def radius_of(reach: Reach, q2: float) -> float:
    """Tip distance (m) from the shoulder's pivot with the elbow at ``q2`` rad."""
    l1, l2 = reach.link1, reach.link2
    return math.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * math.cos(q2))


def radius_reach(reach: Reach) -> tuple[float, float]:
    """The tip's radii (m), elbow q2 in [0, the range's top] (the Udacity arm: 0.816, 1.505)."""
    return radius_of(reach, reach.joint_range[1]), reach.link1 + reach.link2


def elbow(reach: Reach, rho: float) -> tuple[float, float]:
    """(q2, beta): the elbow angle (>= 0) that puts the tip at radius ``rho`` and the tilt it adds
    to the shoulder's."""
    l1, l2 = reach.link1, reach.link2
    c = (rho * rho - l1**2 - l2**2) / (2 * l1 * l2)
    q2 = math.acos(min(1.0, max(-1.0, c)))
    return q2, math.atan2(l2 * math.sin(q2), l1 + l2 * math.cos(q2))


def angle_reach(reach: Reach, rho_low: float, rho_high: float) -> tuple[float, float]:
    """The tilts (rad) reachable at every radius of [rho_low, rho_high]: beta shrinks as the arm
    straightens, so the low end is set by the smallest radius and the high end by the largest."""
    low, high = reach.joint_range
    return low + elbow(reach, rho_low)[1], high + elbow(reach, rho_high)[1]


def lowest_z(reach: Reach, radius_range, angle_range) -> float:
    """The lowest height (m) of a polar box of goals."""
    heights = [r * math.cos(a) for r in radius_range for a in angle_range]
    if any(angle_range[0] <= k * math.pi <= angle_range[1] for k in (-1, 1)):
        heights.append(-radius_range[1])  # straight down lies inside
    return reach.pivot_z + min(heights)


def to_xz(reach: Reach, rho: float, phi: float) -> tuple[float, float]:
    """World (x, z) of the polar position (rho, phi)."""
    return rho * math.sin(phi), reach.pivot_z + rho * math.cos(phi)


def inverse_kinematics(reach: Reach, x: float, z: float) -> tuple[float, float]:
    """(shoulder, elbow) in rad, elbow toward +z/+x (q2 >= 0), that put the tip at (x, z)."""
    dx, dz = x, z - reach.pivot_z
    q2, beta = elbow(reach, math.hypot(dx, dz))
    return math.atan2(dx, dz) - beta, q2
