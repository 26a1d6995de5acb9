"""The robots: one class per file, each decorated with ``@ROBOTS.register("<name>")`` (robot.py
says what a robot declares). ``env.robot`` chooses one; nothing outside its file names it."""

from pixelreach.sim.robots import iiwa, udacity, udacity4  # noqa: F401  (they register)
from pixelreach.sim.robots.robot import ROBOTS, Reach, Robot

DEFAULT = "udacity"  # env.robot's default: the original's arm

__all__ = ["DEFAULT", "ROBOTS", "Reach", "Robot"]
