"""The side-view workspace: pose coupling, pushing and knocking cans, barriers, determinism."""
from __future__ import annotations

import math

import numpy as np
from arm_helpers import TABLE_H, can_at, table, wall_at

from herbertc.world.solids import INCH, LIGHT, Solid
from herbertc.world.workspace import BODY_RADIUS, HandWorld, arm_to_world, world_to_arm


def test_arm_frame_round_trip():
    pose = (1.0, -2.0, 0.7)
    for p in [(1.5, -2.0), (0.3, 0.4), (-1.0, 2.0)]:
        assert np.allclose(arm_to_world(pose, world_to_arm(pose, p)), p)


def test_base_rotation_moves_the_can_sideways_by_the_arc():
    hw = HandWorld([table(), can_at(20 * INCH, 0.0)], (0.0, 0.0, 0.0), seed=0)
    c = hw.cans[0]
    assert abs(c.w) < 1e-9
    hw.set_pose((0.0, 0.0, math.radians(3.0)))   # turn left 3 degrees
    r = BODY_RADIUS + 20 * INCH
    assert math.isclose(c.w, -r * math.sin(math.radians(3.0)), rel_tol=1e-6)  # can now to the right
    assert abs(c.w) > 0.75 * INCH                  # out of the grab zone (+-0.75")
    x, y, _ = hw.can_world_position(c)
    assert math.isclose(x, r, abs_tol=1e-6) and abs(y) < 1e-6   # the can itself did not move


def _sweep_out(tip_height: float, w: float):
    hw = HandWorld([table(), can_at(24 * INCH, w)], (0.0, 0.0, 0.0), seed=0)
    hw.place_hand((19 * INCH, TABLE_H + tip_height))
    x0 = hw.cans[0].body.position.x
    for _ in range(60):
        hw.step(0.1, "out", 0b11)
    return hw.cans[0], x0


def test_a_finger_sweeping_low_pushes_an_offset_can_along_the_table():
    c, x0 = _sweep_out(1.0 * INCH, 1.8 * INCH)
    assert c.upright and c.body.position.x > x0 + 3.0 * INCH


def test_a_finger_hitting_an_offset_can_high_knocks_it_over():
    """§3.7: when the hand did not rise high enough the can was knocked over."""
    c, _ = _sweep_out(4.0 * INCH, 1.8 * INCH)
    assert not c.upright
    assert abs(abs(c.body.angle) - math.pi / 2) < math.radians(10)   # lying on its side


def test_a_centred_can_passes_between_the_open_fingers():
    hw = HandWorld([table(), can_at(22 * INCH, 0.0)], (0.0, 0.0, 0.0), seed=0)
    hw.place_hand((18 * INCH, TABLE_H + 2.0 * INCH))
    x0 = hw.cans[0].body.position.x
    broke = False
    for _ in range(45):
        hw.step(0.1, "out", 0b11)
        broke |= bool(hw.sensors()["hand.beam"])
    assert broke
    assert abs(hw.cans[0].body.position.x - x0) < 0.3 * INCH


def test_barrier_book_stops_the_fingers_and_trips_the_wrist():
    """Figure 3-16: a book on the table in the hand's path."""
    x = BODY_RADIUS + 22 * INCH
    book = Solid("book", "book", TABLE_H, TABLE_H + 2.0 * INCH, LIGHT,
                 footprint=((x, -0.15), (x + 0.2, -0.15), (x + 0.2, 0.15), (x, 0.15)))
    hw = HandWorld([table(), book], (0.0, 0.0, 0.0), seed=0)
    hw.place_hand((18 * INCH, TABLE_H + 0.5 * INCH))
    wrist = False
    for _ in range(60):
        hw.step(0.1, "out", 0b11)
        wrist |= bool(hw.sensors()["hand.wrist"])
    assert wrist
    assert hw.hand_body.position.x < 22 * INCH


def test_residual_servo_force_after_stopping_against_the_table():
    hw = HandWorld([table()], (0.0, 0.0, 0.0), seed=0)
    hw.place_hand((20 * INCH, TABLE_H + 1.0 * INCH))
    for _ in range(40):
        hw.step(0.1, "down", 0b11)
    for _ in range(30):
        hw.step(0.1, "stop", 0b11)
    assert np.hypot(*hw.arm.servo_error) > 0.3 * INCH
    assert hw.sensors()["hand.tip"] == 1     # still pressing after the command stopped


def _trace(seed: int) -> list[dict[str, int]]:
    hw = HandWorld([table(), can_at(21 * INCH, 0.4 * INCH)], (0.0, 0.0, 0.0), seed=seed)
    hw.place_hand((17 * INCH, TABLE_H + 2.0 * INCH))
    out = []
    for k in range(60):
        hw.step(0.1, "out" if k < 40 else "up", 0b01 if k > 30 else 0b10)
        out.append(hw.sensors())
    return out


def test_same_seed_same_trace():
    assert _trace(7) == _trace(7)
    assert _trace(7) != _trace(8)   # the force noise is seeded


def test_a_knocked_over_can_is_not_graspable():
    """§3.7's swivel failures: a can knocked over is lost, even between closing fingers."""
    c, _ = _sweep_out(4.0 * INCH, 1.8 * INCH)
    assert not c.upright
    hw = HandWorld([table(), can_at(22 * INCH, 0.0)], (0.0, 0.0, 0.0), seed=0)
    can = hw.cans[0]
    can.body.angle = math.pi / 2  # lying on the table, across the fingers' path
    can.body.position = (22 * INCH, TABLE_H + can.radius)
    hw.place_hand((22 * INCH, TABLE_H + 0.2 * INCH))
    hw.step(2.0, "stop", 0b01)
    assert not can.grasped
    upright = HandWorld([table(), can_at(22 * INCH, 0.0)], (0.0, 0.0, 0.0), seed=0)
    upright.place_hand((22.4 * INCH, TABLE_H + 1.0 * INCH))
    upright.step(2.0, "stop", 0b01)
    assert upright.cans[0].grasped  # the same closing grasps it standing


def test_the_hand_settles_after_a_change_of_direction():
    """The servo damps motion across its error as well as along it: after up-out then out
    then stop the hand comes to rest (a zero-length pymunk spring alone left it orbiting
    its target 0.07" away)."""
    hw = HandWorld([], (0.0, 0.0, 0.0), seed=0)
    hw.place_hand((4 * INCH, 30 * INCH))
    hw.step(3.0, "up_out", 0b11)
    hw.step(2.0, "out", 0b11)
    hw.step(1.0, "stop", 0b11)
    errs = []
    for _ in range(20):
        hw.step(0.05, "stop", 0b11)
        errs.append(float(np.hypot(*(hw.arm.target - np.array(hw.hand_body.position)))))
    assert max(errs) < 0.005 * INCH


def _come_down_on_a_can_top(palm_rocks_wrist: bool) -> tuple[bool, bool, bool]:
    """The hand descending with the can 1.9" ahead of the hand point: the open fingers
    straddle it, the beam at their back misses it and the palm comes down on its top."""
    hw = HandWorld([table(), can_at(22 * INCH, 0.0)], (0.0, 0.0, 0.0), seed=0, palm_rocks_wrist=palm_rocks_wrist)
    hw.place_hand((20.1 * INCH, TABLE_H + 6.0 * INCH))
    wrist = beam = tips = False
    for _ in range(40):
        hw.step(0.1, "down", 0b11)
        s = hw.sensors()
        wrist |= bool(s["hand.wrist"])
        beam |= bool(s["hand.beam"])
        tips |= bool(s["hand.tip"])
    return wrist, beam, tips


def test_a_can_top_under_the_palm_rocks_the_wrist():
    """Not in TR 1151 as a mechanism (docs/arm.md): the palm is part of the finger assembly
    pivoted at its front edge, so the can's top pushing up under it trips the wrist switch
    (UNCRASH).  With the earlier model (palm_rocks_wrist=False) nothing feels it."""
    assert _come_down_on_a_can_top(True) == (True, False, False)
    assert _come_down_on_a_can_top(False) == (False, False, False)


def test_a_wall_swept_in_by_a_turn_does_not_trap_the_parked_hand():
    """In a doorway (the robot's side 0.2" from the jamb), TAIL's turn swings the arm's
    plane across the wall beyond the jamb.  The wall must not appear between the body and
    the parked hand: built there, pymunk pushed the hand out beyond it, and retracting
    only pressed it further out (a collect run lost its last 170 s so; docs/creature.md)."""
    jamb = Solid("wall", "wall", 0.0, 2.44, LIGHT,
                 footprint=((0.227, -0.123), (2.84, -0.123), (2.84, -0.022), (0.227, -0.022)))
    hw = HandWorld([jamb], (0.0, 0.0, math.radians(300)), seed=0)
    park = tuple(hw.hand_body.position)
    for k in range(43):  # 300 -> 342 degrees, about TAIL's rate at 25 Hz
        hw.set_pose((0.0, 0.0, math.radians(300 + k)))
        hw.step(0.04, "stop", 0)
    assert "wall" in hw.swept
    assert math.dist(tuple(hw.hand_body.position), park) < 0.2 * INCH
    for _ in range(100):
        hw.step(0.04, "up_in", 0)
    assert hw.hand_body.position.x < park[0]  # retracting brings it in
    hw.set_pose((0.0, 0.0, math.radians(250)))  # turned away: the wall is out of the slab again
    assert not hw.swept


def test_a_solid_beyond_the_hand_stays_in_the_side_view():
    """The rule is only for solids nearer than the hand: a barrier ahead is built."""
    hw = HandWorld([wall_at(20 * INCH)], (0.0, 0.0, 0.0), seed=0)
    hw.set_pose((0.0, 0.0, math.radians(1.0)))
    assert not hw.swept and len(hw._statics) == 3  # the floor, the body's front, the wall
