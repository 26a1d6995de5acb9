"""Which touches win: the two objectives of the original project."""

from pixelreach.env.objective import OBJECTIVES, WIN_LINKS, classify
from pixelreach.sim import ARM_LINKS


def test_objectives_and_their_links():
    assert OBJECTIVES == ("arm", "gripper")
    assert set(WIN_LINKS["arm"]) == set(ARM_LINKS)
    assert tuple(WIN_LINKS["gripper"]) == ("gripperbase",)


def test_classify():
    arm, gripper = frozenset(ARM_LINKS), frozenset({"gripperbase"})
    assert classify(frozenset(), arm) is None
    assert classify(frozenset({"link2"}), arm) == "win"
    assert classify(frozenset({"link2", "gripper_middle"}), arm) == "win"
    assert classify(frozenset({"gripperbase"}), gripper) == "win"
    assert classify(frozenset({"gripper_middle"}), gripper) == "wrong_contact"
    # any other part touching at the same time spoils a gripper-base touch
    assert classify(frozenset({"gripperbase", "link2"}), gripper) == "wrong_contact"
