"""The hand behaviours of §3.3 (Grip + Cradle) driving the real gripper model.

The controller is tests/world_arm/hand_behaviours.py; the coupling is the single
function `run_hand_loop`, where the compiled circuits/hand.hb will be swapped in."""
from __future__ import annotations

from arm_helpers import CAN_R, TABLE_H, can_at, table
from hand_behaviours import CLOSE, OPEN, STAY, HandBehaviours

from herbertc.world.solids import INCH
from herbertc.world.workspace import HandWorld, run_hand_loop

CAN_SEP = round(2 * CAN_R / (INCH / 16))  # 2.6" in 1/16" counts


def grasp_world(seed: int = 1, w: float = 0.3 * INCH) -> HandWorld:
    hw = HandWorld([table(), can_at(20 * INCH, w)], (0.0, 0.0, 0.0), seed=seed)
    hw.place_hand((20 * INCH, TABLE_H + 2.5 * INCH))
    return hw


def test_a_can_between_the_fingers_is_grasped_and_held_without_persistent_abs_force():
    for seed in (1, 2, 3):
        hw = grasp_world(seed)
        tr: list[dict[str, int]] = []
        run_hand_loop(hw, HandBehaviours(), 10.0, trace=tr)
        assert hw.cans[0].grasped
        late = tr[len(tr) // 2:]
        assert all(abs(r["hand.sep"] - CAN_SEP) <= 2 for r in late)
        assert not any(r["hand.abs_force_hi"] for r in late)     # EXCESS + CRUSH regulate it
        assert any(r["hand.abs_force_hi"] for r in tr)           # ... after it was reached once
        assert sum(r["hand.force_hi"] for r in late) > 0.8 * len(late)  # still squeezing
        assert all(r["cmd"] == STAY for r in late[-10:])         # CRUSH holds: open|close


def test_without_the_cradle_level_the_force_stays_dangerously_high():
    class GripOnly(HandBehaviours):
        def __call__(self, s):
            return CLOSE if s["hand.beam"] else OPEN

    hw = grasp_world()
    tr: list[dict[str, int]] = []
    run_hand_loop(hw, GripOnly(), 10.0, trace=tr)
    late = tr[len(tr) // 2:]
    assert all(r["hand.abs_force_hi"] for r in late)


def test_the_held_can_is_carried_up():
    hw = grasp_world()
    ctl = HandBehaviours()
    run_hand_loop(hw, ctl, 4.0)
    z0 = hw.cans[0].body.position.y
    run_hand_loop(hw, ctl, 4.0, arm_command="up")
    assert hw.cans[0].grasped
    assert hw.cans[0].body.position.y - z0 > 4.0 * INCH


def test_pressing_the_can_down_on_the_table_opens_the_hand():
    hw = grasp_world()
    ctl = HandBehaviours()
    run_hand_loop(hw, ctl, 4.0)
    run_hand_loop(hw, ctl, 3.0, arm_command="up")
    tr: list[dict[str, int]] = []
    # DIAGONAL/DESCEND bring the held can down onto the table
    run_hand_loop(hw, ctl, 4.0, arm_command=lambda s: "stop" if s["hand.wrist"] or not s["hand.beam"] else "down",
                  trace=tr)
    wrist_at = next(i for i, r in enumerate(tr) if r["hand.wrist"])
    assert tr[wrist_at]["hand.tip"] == 0          # the fingertips cannot reach the table
    assert tr[wrist_at + 1]["cmd"] == OPEN       # DEPOSIT
    # within DEPOSIT's monostable the hand opens fully and lets go of the can
    run_hand_loop(hw, ctl, 1.0, trace=tr)
    assert not hw.cans[0].grasped
    assert tr[-1]["hand.sep"] >= 64
    c = hw.cans[0]
    assert c.upright and abs(c.body.position.y - c.height / 2 - TABLE_H) < 0.2 * INCH  # set down
    # the opening continued after the wrist relaxed, although the beam is still broken
    relaxed = next(i for i in range(wrist_at, len(tr)) if not tr[i]["hand.wrist"])
    assert tr[relaxed]["hand.beam"] == 1
    assert all(r["cmd"] & OPEN for r in tr[relaxed:relaxed + 8])


def test_an_empty_hand_pressed_on_the_table_opens():
    hw = HandWorld([table()], (0.0, 0.0, 0.0), seed=4)
    hw.place_hand((20 * INCH, TABLE_H + 1.5 * INCH))
    ctl = HandBehaviours()
    # start closed, as after an empty grab
    for _ in range(30):
        hw.step(0.1, "stop", CLOSE)
    sep_closed = hw.sensors()["hand.sep"]
    tr: list[dict[str, int]] = []
    run_hand_loop(hw, ctl, 4.0, arm_command="down", trace=tr)
    touch = next(i for i, r in enumerate(tr) if r["hand.tip"])
    assert tr[touch + 1]["cmd"] == OPEN
    assert tr[-1]["hand.sep"] > sep_closed + 20
