"""Hand sensors against §3.2 (figures 3-4, 3-5), force regions against figure 3-7."""
from __future__ import annotations

import numpy as np
import pytest
from arm_helpers import TABLE_H, can_at, table, wall_at

from herbertc.world.gripper import HAND_CLOSE, HAND_NONE, HAND_OPEN, HAND_STAY, LBF, ForceRegions, Gripper
from herbertc.world.hand_sensors import (
    SENSOR_DEVICES, HandGeometry, MotionPredicate, ir_region, position_predicates,
)
from herbertc.world.arm import ArmGeometry
from herbertc.world.solids import INCH
from herbertc.world.workspace import HandWorld

LF, LB, RF, RB = 1, 2, 4, 8


def settle(solids, start, cmd="down", seconds=4.0, hand=HAND_STAY, seed=0):
    hw = HandWorld(solids, (0.0, 0.0, 0.0), seed=seed)
    hw.place_hand(start)
    trace = []
    for _ in range(int(round(seconds / 0.1))):
        hw.step(0.1, cmd, hand)
        trace.append(hw.sensors())
    return hw, trace


def test_sensors_report_every_documented_device_as_small_integers():
    hw, tr = settle([table()], (20 * INCH, 31 * INCH), cmd="stop", seconds=0.3)
    s = tr[-1]
    assert set(SENSOR_DEVICES) == set(s)
    for name, (bits, _, _) in SENSOR_DEVICES.items():
        v = s[name]
        assert isinstance(v, int)
        if name == "hand.force":
            assert -(1 << (bits - 1)) <= v < (1 << (bits - 1))
        else:
            assert 0 <= v < (1 << bits), name
    assert s["arm.x"] == round(20 / 0.25) and s["arm.y"] == round(31 / 0.25)
    assert s["hand.sep"] == 68  # 4.25" in 1/16"


# -- finger beam ---------------------------------------------------------------------------
def test_beam_broken_by_a_can_between_the_fingers():
    _, tr = settle([table(), can_at(20 * INCH)], (20 * INCH, TABLE_H + 2.5 * INCH), cmd="stop", seconds=0.3)
    assert tr[-1]["hand.beam"] == 1


def test_beam_clear_when_hand_above_the_can_top():
    # beam 1" above the tips; tips 4.5" up puts the beam above the 4.83" can
    _, tr = settle([table(), can_at(20 * INCH)], (20 * INCH, TABLE_H + 4.5 * INCH), cmd="stop", seconds=0.3)
    assert tr[-1]["hand.beam"] == 0


def test_beam_clear_when_can_is_ahead_of_the_fingers():
    _, tr = settle([table(), can_at(24 * INCH)], (20 * INCH, TABLE_H + 2.5 * INCH), cmd="stop", seconds=0.3)
    assert tr[-1]["hand.beam"] == 0


# -- tip switches and wrist ------------------------------------------------------------------
def test_all_four_tips_on_a_flat_table():
    _, tr = settle([table()], (20 * INCH, TABLE_H + 2 * INCH))
    assert tr[-1]["hand.tips"] == LF | LB | RF | RB and tr[-1]["hand.tip"] == 1
    assert tr[0]["hand.tips"] == 0


def test_only_front_tips_over_the_near_table_edge():
    _, tr = settle([table(near_u=20 * INCH)], (20 * INCH, TABLE_H + 2 * INCH))
    assert tr[-1]["hand.tips"] == LF | RF


def test_only_back_tips_over_the_far_table_edge():
    _, tr = settle([table(near_u=5 * INCH, far_u=20 * INCH)], (20 * INCH, TABLE_H + 2 * INCH))
    assert tr[-1]["hand.tips"] == LB | RB


@pytest.mark.parametrize("w,bits", [(1.9 * INCH, LF | LB), (-1.9 * INCH, RF | RB)])
def test_can_top_under_one_finger_presses_only_that_fingers_switches(w, bits):
    _, tr = settle([table(), can_at(20 * INCH, w)], (20 * INCH, TABLE_H + 6 * INCH))
    assert tr[-1]["hand.tips"] == bits


def test_can_between_the_fingers_touches_no_tip():
    _, tr = settle([table(), can_at(20 * INCH, 0.0)], (20 * INCH, TABLE_H + 6 * INCH))
    assert tr[-1]["hand.tips"] == 0 and tr[-1]["hand.beam"] == 1


def test_wrist_but_no_tips_when_running_into_a_wall():
    """The UNCRASH pattern (§3.4): a backward force on the fingers trips the wrist only."""
    _, tr = settle([table(), wall_at(24 * INCH)], (18 * INCH, TABLE_H + 2 * INCH), cmd="out", seconds=6.0)
    assert tr[0]["hand.wrist"] == 0
    assert tr[-1]["hand.wrist"] == 1 and tr[-1]["hand.tips"] == 0


def test_wrist_threshold_is_three_ounce_inches():
    hg = HandGeometry()
    assert hg.wrist_torque == pytest.approx(3 * LBF / 16 * INCH)
    assert hg.tip_switch_force == pytest.approx(5 * LBF / 16)


# -- crossed IRs (figure 3-5) -----------------------------------------------------------------
FWD = np.arange(-1.0, 8.01, 0.25) * INCH
LAT = np.arange(-5.0, 5.01, 0.25) * INCH
GRAB = 0.75 * INCH


def _only(a, b):
    return a & ~b


def test_ir_regions_are_crossed_when_the_hand_is_high():
    left, right = ir_region(HandGeometry(), 2.0 * INCH, FWD, LAT)
    lonly, ronly = _only(left, right), _only(right, left)
    # left sensor alone means the can is to the right, and vice versa (§3.6)
    assert lonly[LAT < -GRAB].sum() > 10 and lonly[LAT > GRAB].sum() == 0
    assert ronly[LAT > GRAB].sum() > 10 and ronly[LAT < -GRAB].sum() == 0


def test_ir_regions_cross_over_the_centreline_near_the_table():
    hi_l, hi_r = ir_region(HandGeometry(), 2.0 * INCH, FWD, LAT)
    lo_l, lo_r = ir_region(HandGeometry(), 0.5 * INCH, FWD, LAT)
    wrong_side_low = _only(lo_l, lo_r)[LAT > GRAB].sum()
    right_side_low = _only(lo_l, lo_r)[LAT < -GRAB].sum()
    assert wrong_side_low > right_side_low      # control inversion near the table
    assert _only(hi_l, hi_r)[LAT > GRAB].sum() == 0


def test_ir_field_is_about_three_grab_zones_wide():
    left, right = ir_region(HandGeometry(), 2.0 * INCH, FWD, LAT)
    seen = LAT[(left | right).any(axis=1)]
    width = seen.max() - seen.min()
    assert 2.2 * (2 * GRAB) <= width <= 3.5 * (2 * GRAB)


def test_both_irs_see_a_centred_can_ahead():
    left, right = ir_region(HandGeometry(), 1.5 * INCH, FWD, LAT)
    i = int(np.argmin(np.abs(LAT)))
    j = int(np.argmin(np.abs(FWD - 4.0 * INCH)))
    assert left[i, j] and right[i, j]


def test_ir_range_is_a_few_inches():
    left, right = ir_region(HandGeometry(), 1.0 * INCH, FWD, LAT)
    fwd_seen = FWD[(left | right).any(axis=0)]
    assert fwd_seen.max() < 6.5 * INCH


def test_hand_world_ir_sees_an_offset_can_with_one_sensor():
    _, tr = settle([table(), can_at(24.0 * INCH, -1.5 * INCH)], (20 * INCH, TABLE_H + 2.0 * INCH), cmd="stop",
                   seconds=0.3)
    assert (tr[-1]["hand.ir_left"], tr[-1]["hand.ir_right"]) == (1, 0)


# -- force regions (figure 3-7) and the two-wire gripper ------------------------------------------
def test_force_regions_partition_the_force_axis():
    r = ForceRegions()
    assert r.classify(0.0) == (False, False, False)
    assert r.classify(3 * LBF) == (False, True, False)
    assert r.classify(-3 * LBF) == (True, False, False)
    assert r.classify(7 * LBF) == (False, True, True)
    assert r.classify(-7 * LBF) == (True, False, True)


def test_gripper_starts_on_its_outer_stops_with_an_opening_force():
    g = Gripper(rng=np.random.default_rng(1), force_noise=0.0)
    g.step(0.01, HAND_STAY)
    assert g.separation == pytest.approx(4.25 * INCH)
    assert g.force < 0


def test_gripper_closes_at_about_three_inches_per_second_after_a_lag():
    g = Gripper(rng=np.random.default_rng(1), force_noise=0.0)
    seps = []
    for _ in range(200):
        g.step(0.01, HAND_CLOSE)
        seps.append(g.separation)
    seps = np.array(seps)
    moved = np.nonzero(seps < 4.25 * INCH - 1e-4)[0][0]
    assert moved >= 3           # the residual opening error must be unwound first
    v = (seps[60] - seps[100]) / 0.4 / INCH
    assert 2.5 < v < 3.5


def test_two_wire_semantics():
    g = Gripper(rng=np.random.default_rng(1), force_noise=0.0)
    for _ in range(50):
        g.step(0.01, HAND_CLOSE)
    for _ in range(40):   # the servo lag lets the fingers coast onto the setpoint
        g.step(0.01, HAND_STAY)
    s0 = g.separation
    for _ in range(100):
        g.step(0.01, HAND_STAY)
    assert g.separation == pytest.approx(s0, abs=0.01 * INCH)    # 11: stay put
    s1 = g.separation
    for _ in range(30):
        g.step(0.01, HAND_OPEN)
    s2 = g.separation
    assert s2 > s1 + 0.5 * INCH                                   # 10: draw apart
    for _ in range(30):
        g.step(0.01, HAND_NONE)
    assert g.separation > s2 + 0.5 * INCH                         # 00: keep the last valid (open)


def test_squeezing_an_object_raises_force_through_force_hi_to_abs_force_hi():
    g = Gripper(rng=np.random.default_rng(1), force_noise=0.0)
    g.obstacle = 2.6 * INCH
    hi_t = abs_t = None
    for k in range(300):
        g.step(0.01, HAND_CLOSE)
        if g.force_hi and hi_t is None:
            hi_t = k
        if g.abs_force_hi and abs_t is None:
            abs_t = k
    assert hi_t is not None and abs_t is not None and abs_t > hi_t
    assert g.separation == pytest.approx(2.6 * INCH)
    assert 9 * LBF < g.force < 11 * LBF   # "nearly 10 pounds"


# -- position and motion predicates (figure 3-11, §3.5) -------------------------------------------
def test_position_predicates():
    g = ArmGeometry()
    home = position_predicates(g, g.home)
    assert home["at_home"] and home["in_yard"] and not home["in_space"] and home["behind_space"]
    mid = position_predicates(g, (20 * INCH, 20 * INCH))
    assert not mid["at_home"] and not mid["in_yard"] and mid["in_space"] and not mid["behind_space"]
    assert mid["beyond_home"] and not mid["above_home"] and not mid["beyond_space"]
    assert position_predicates(g, (27 * INCH, 10 * INCH))["beyond_space"]
    assert position_predicates(g, (20 * INCH, 39.5 * INCH))["above_space"]
    # IN-SPACE lies beyond BEHIND-SPACE: a band between them is neither
    band = position_predicates(g, (g.ws_u[0] + 1.0 * INCH, 20 * INCH))
    assert not band["in_space"] and not band["behind_space"]
    yard_only = position_predicates(g, (g.home[0] + 4 * INCH, g.home[1]))
    assert yard_only["in_yard"] and not yard_only["at_home"]


def test_motion_predicate():
    m = MotionPredicate()
    for k in range(120):  # 12 s still
        m.update(k * 0.1, np.array([0.5, 0.5]))
    assert m.stopped
    for k in range(120, 240):  # moving at 1.3"/s
        m.update(k * 0.1, np.array([0.5 + (k - 120) * 0.13 * INCH, 0.5]))
    assert not m.stopped
    # oscillating between nearby positions also counts as stopped
    m2 = MotionPredicate()
    for k in range(200):
        m2.update(k * 0.1, np.array([0.5 + (2 * INCH if (k // 25) % 2 else 0.0), 0.5]))
    assert m2.stopped


def test_hand_world_motion_predicate_goes_true_when_the_hand_stalls():
    hw, tr = settle([table()], (20 * INCH, TABLE_H + 3 * INCH), cmd="down", seconds=12.0)
    assert tr[20]["arm.stopped"] == 0
    assert tr[-1]["arm.stopped"] == 1   # pressed on the table, not moving
