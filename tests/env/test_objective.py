"""Which touches win: the two objectives of the original project."""

from pixelreach.env.objective import OBJECTIVES, classify, win_links
from pixelreach.sim.robots.udacity import ARM_LINKS, Udacity


def test_objectives_and_their_links():
    assert OBJECTIVES == ("arm", "gripper")
    assert set(win_links("arm", Udacity)) == set(ARM_LINKS)
    assert tuple(win_links("gripper", Udacity)) == ("gripperbase",)


def test_classify():
    arm, gripper = frozenset(ARM_LINKS), frozenset({"gripperbase"})
    assert classify(frozenset(), arm) is None
    assert classify(frozenset({"link2"}), arm) == "win"
    assert classify(frozenset({"link2", "gripper_middle"}), arm) == "win"
    assert classify(frozenset({"gripperbase"}), gripper) == "win"
    assert classify(frozenset({"gripper_middle"}), gripper) == "wrong_contact"
    # any other part touching at the same time spoils a gripper-base touch
    assert classify(frozenset({"gripperbase", "link2"}), gripper) == "wrong_contact"
