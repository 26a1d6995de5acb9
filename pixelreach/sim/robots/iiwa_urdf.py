"""The iiwa robot's asset (robots/iiwa.py). ``python -m pixelreach.sim.robots.iiwa_urdf`` writes
assets/iiwa.urdf from pybullet_data's kuka_iiwa/model.urdf: every joint (origin, axis, limits,
damping) and every link's inertial are copied as they are, so the kinematics and the dynamics
are the model's. Only the geometry changes: each link's meshes become one cylinder from its joint
to the next, drawn as an octagonal prism (a 64 x 64 TinyRenderer frame of the meshes costs
several times the Udacity arm's), and a gripper stand-in is bolted to the flange, so that
objective=gripper means what it means for the Udacity arm: a base box (``gripperbase``, the
part that must touch) and a thin middle box beyond it (``gripper_middle``, the probe). The robot
stands on a ``world`` link at the origin. In the arm's plane (joints 1, 3, 5, 7 at 0) joints 2
and 6 > 0 lean the arm toward +x, where the tube is, and joint 4 > 0 away from it.
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from importlib import resources
from pathlib import Path

import numpy as np

URDF = resources.files("pixelreach.sim") / "assets" / "iiwa.urdf"
JOINTS = tuple(f"lbr_iiwa_joint_{i}" for i in range(1, 8))
LINKS = tuple(f"lbr_iiwa_link_{i}" for i in range(8))
# m: each link's cylinder radius, about its meshes' half width
RADII = (0.12, 0.085, 0.085, 0.07, 0.07, 0.07, 0.065, 0.055)
BASE_HEIGHT = 0.16  # m: link 0's cylinder (the meshes' top, below joint 1 at 0.1575)
FLANGE = 0.045  # m: link 7's flange beyond joint 7's frame
# The stand-in, in link 7's frame (m): the base box on the flange, the middle box beyond it.
GRIPPER_BASE = ((0.0, 0.0, FLANGE + 0.02), (0.1, 0.1, 0.04))  # centre, size
MIDDLE_OFFSET = np.array([0.0, 0.0, FLANGE + 0.04 + 0.035])  # probe centre
MIDDLE_HALF = np.array([0.01, 0.01, 0.035])
TIP_OFFSET = np.array([0.0, 0.0, FLANGE + 0.04 + 0.07])  # far end of the middle box
COLOURS = {"grey": "0.55 0.55 0.58 1", "orange": "0.95 0.45 0.08 1", "blue": "0.15 0.3 0.9 1"}
COLOURS["red"] = "0.9 0.1 0.1 1"
LINK_COLOUR = ("grey", "orange", "grey", "orange", "grey", "orange", "grey", "grey")
SOURCE = "kuka_iiwa/model.urdf"  # within pybullet_data
# A unit octagonal prism beside the asset, scaled to each link's cylinder: 28 triangles where
# pybullet draws a cylinder with many more, which TinyRenderer pays for in every frame.
PRISM = "iiwa_link.obj"


def _cylinder_along(vec) -> tuple[str, str, float]:
    """(xyz, rpy, length) of a URDF cylinder (axis z) spanning the origin to ``vec``."""
    v = np.asarray(vec, dtype=float)
    length = float(np.linalg.norm(v))
    d = v / length
    pitch = float(np.arccos(np.clip(d[2], -1.0, 1.0)))
    yaw = float(np.arctan2(d[1], d[0]))
    return " ".join(f"{c:.6g}" for c in v / 2), f"0 {pitch:.9g} {yaw:.9g}", length


def _shape(parent: ET.Element, tag: str, xyz: str, rpy: str, geometry: ET.Element, colour=None):
    el = ET.SubElement(parent, tag)
    ET.SubElement(el, "origin", xyz=xyz, rpy=rpy)
    ET.SubElement(el, "geometry").append(geometry)
    if colour is not None:
        ET.SubElement(el, "material", name=colour)


def _link(robot: ET.Element, name: str, inertial, xyz, rpy, geometry, colour, drawn=None) -> None:
    """A link whose collision shape is ``geometry``, drawn as ``drawn`` (None: the same)."""
    link = ET.SubElement(robot, "link", name=name)
    if inertial is not None:
        link.append(inertial)
    _shape(link, "visual", xyz, rpy, geometry if drawn is None else drawn, colour)
    _shape(link, "collision", xyz, rpy, geometry)


def _fixed(robot: ET.Element, name: str, parent: str, child: str) -> None:
    joint = ET.SubElement(robot, "joint", name=name, type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz="0 0 0", rpy="0 0 0")


def build(source: str) -> str:
    """The text of assets/iiwa.urdf, from the model at ``source``."""
    model = ET.parse(source).getroot()
    joints = {j.get("name"): j for j in model.iter("joint")}
    links = {li.get("name"): li for li in model.iter("link")}
    robot = ET.Element("robot", name="lbr_iiwa_primitives")
    for name, rgba in COLOURS.items():
        ET.SubElement(ET.SubElement(robot, "material", name=name), "color", rgba=rgba)
    ET.SubElement(robot, "link", name="world")
    _fixed(robot, "mount", "world", LINKS[0])
    for i, name in enumerate(LINKS):
        inertial = links[name].find("inertial")
        if i == 0:
            xyz, rpy, length = f"0 0 {BASE_HEIGHT / 2}", "0 0 0", BASE_HEIGHT
        elif i < 7:
            offset = joints[JOINTS[i]].find("origin").get("xyz").split()
            xyz, rpy, length = _cylinder_along([float(c) for c in offset])
        else:
            xyz, rpy, length = f"0 0 {FLANGE / 2}", "0 0 0", FLANGE
        shape = ET.Element("cylinder", radius=f"{RADII[i]}", length=f"{length:.6g}")
        scale = f"{RADII[i]} {RADII[i]} {length:.6g}"
        drawn = ET.Element("mesh", filename=PRISM, scale=scale)
        _link(robot, name, inertial, xyz, rpy, shape, LINK_COLOUR[i], drawn)
        if i < 7:
            robot.append(joints[JOINTS[i]])
    light = ET.fromstring(
        '<inertial><origin xyz="0 0 0"/><mass value="0.05"/>'
        '<inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>'
    )
    centre, size = GRIPPER_BASE
    box = ET.Element("box", size=" ".join(map(str, size)))
    _link(robot, "gripperbase", light, " ".join(map(str, centre)), "0 0 0", box, "blue")
    _fixed(robot, "flange", LINKS[7], "gripperbase")
    box = ET.Element("box", size=" ".join(f"{2 * h:g}" for h in MIDDLE_HALF))
    middle = " ".join(f"{c:g}" for c in MIDDLE_OFFSET)
    _link(robot, "gripper_middle", light, middle, "0 0 0", box, "red")
    _fixed(robot, "middle", "gripperbase", "gripper_middle")
    ET.indent(robot)
    note = (
        "\n  Generated by `python -m pixelreach.sim.robots.iiwa_urdf` from pybullet_data's "
        f"{SOURCE}:\n  its joints and inertials as they are, its meshes replaced by cylinders "
        "(drawn as\n  octagonal prisms), and a gripper stand-in on the flange. "
        "Do not edit: regenerate.\n"
    )
    return f'<?xml version="1.0"?>\n<!--{note}-->\n' + ET.tostring(robot, encoding="unicode") + "\n"


if __name__ == "__main__":  # regenerate the asset
    import pybullet_data

    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(str(URDF))
    out.write_text(build(str(Path(pybullet_data.getDataPath()) / SOURCE)))
