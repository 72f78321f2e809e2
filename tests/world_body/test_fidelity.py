"""Fidelity gaps of issue 20, measured: on a landing the tip switches fire before the
wrist (no transient UNCRASH pattern)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "world_arm"))

from arm_helpers import TABLE_H, table  # noqa: E402

from herbertc.world.solids import INCH  # noqa: E402
from herbertc.world.workspace import HandWorld  # noqa: E402


def first_wrist_and_tips(command: str, tips_before_wrist: bool = True) -> tuple[float, float]:
    hw = HandWorld([table()], (0.0, 0.0, 0.0), seed=1, tips_before_wrist=tips_before_wrist)
    hw.place_hand((16 * INCH, TABLE_H + 0.4 * INCH))
    t_wrist = t_tips = None
    t = 0.0
    while t < 6.0 and (t_wrist is None or t_tips is None):
        hw.step(0.005, command, 0b11)
        t += 0.005
        if t_wrist is None and hw._wrist:
            t_wrist = t
        if t_tips is None and any(hw._tips):
            t_tips = t
    assert t_wrist is not None and t_tips is not None, command
    return t_wrist, t_tips


@pytest.mark.parametrize("command", ["down", "diagonal", "skim"])
def test_tips_fire_before_the_wrist_on_landing(command):
    wrist, tips = first_wrist_and_tips(command)
    assert tips <= wrist


def test_without_the_tip_switch_share_the_wrist_fires_first():
    """The earlier model: the wrist led the tips by 0.07 s straight down."""
    wrist, tips = first_wrist_and_tips("down", tips_before_wrist=False)
    assert tips - wrist > 0.05
