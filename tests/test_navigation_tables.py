"""navigation.hb tick by tick on scripted IR patterns (circuits/stimuli/navigation-space.toml),
on every backend: the IR clean-up, VEER's and HUG's space tables (figure 5-6), BLOCK, LIMBO,
RETRACE (and its 4 s without a second backing), SEEK, BRAKE, SHY, STUCK, TWIST and
TWIST_MORE.

Ring numbering: bit i is the sensor at (i + 0.5) * 22.5 deg counter-clockwise from ahead
(0..7 left, 8..15 right).  Figure 5-6 numbers its ring differently; its agents 2 and 14
are the two nearest free pixels either side of the nose, and the right-hand one wins.
Here those are agents 2 (56 deg left) and 13 (56 deg right).
"""
from __future__ import annotations

import pytest

from helpers import CIRCUITS, compile_path, run_stimulus

STIM = CIRCUITS / "stimuli" / "navigation-space.toml"


@pytest.fixture(scope="module")
def nav():
    return compile_path(CIRCUITS / "navigation.hb")


@pytest.fixture
def bench(nav, backend):
    r, stim = run_stimulus(nav, STIM, backend)
    phases = {p.name: p for p in stim.phases}
    return r, phases


def mid(phases, name, into=5):
    return phases[name].start + into


def active(r, t, table, n=16):
    return sorted(i for i in range(n) if r.raw(f"{table}[{i}]", t) is not None)


def bits(r, name, t):
    return {i for i, ch in enumerate(reversed(r.at(name, t))) if ch == "1"}


def test_clean_up_prunes_a_lone_reading_grows_obstacles_and_drops_lone_free_pixels(bench):
    r, ph = bench
    t = mid(ph, "fig5-6")
    assert bits(r, "raw", t) == {0, 7, 8, 11, 15}
    assert bits(r, "seen", t) == {0, 7, 8, 15}          # 11 has no corroborating neighbour
    assert bits(r, "grown", t) == {14, 15, 0, 1, 6, 7, 8, 9}  # two forbidden regions
    assert bits(r, "free", t) == {2, 3, 4, 5, 10, 11, 12, 13}
    t = mid(ph, "narrow-gap")
    # a 3-reading gap (sensors 0..2) shrinks to the lone free pixel 1, which is removed
    assert 1 in bits(r, "gaps", t) and 1 not in bits(r, "free", t)


def test_figure_5_6_both_nearest_agents_active_the_right_one_wins(bench):
    r, ph = bench
    t = mid(ph, "fig5-6")
    assert {2, 13} <= set(active(r, t, "veer"))
    assert r.at("rotate", t) == "right"                 # agent 13's "go right"
    assert r.at("veer[13]", t) == "right" and r.at("veer[2]", t) == "left"
    assert r.at("translate", t) == "hold"               # BLOCK: a forward sensor is blocked


@pytest.mark.parametrize("phase, winner, turn", [
    ("left-front", 14, "right"),    # obstacle at 0,1: nearest free 14
    ("right-front", 1, "left"),     # obstacle at 14,15: nearest free 1
    ("narrow-gap", 12, "right"),    # the too-narrow gap at 1 is not chosen
])
def test_veer_turns_toward_the_nearest_free_space(bench, phase, winner, turn):
    r, ph = bench
    t = mid(ph, phase)
    agents = active(r, t, "veer")
    assert winner in agents
    assert r.at("rotate", t) == turn
    assert r.at(f"veer[{winner}]", t) == turn


def test_veer_keeps_its_vote_for_a_while_after_the_pattern_goes(bench):
    r, ph = bench
    after = ph["clear-3"].start
    assert r.at("rotate", after + 5) == "right"    # 250 ms later, still turning
    assert r.raw("veer[14]", after + 5) is not None
    assert r.raw("veer[14]", after + 25) is None   # 1.25 s later, done: SEEK now turns
    assert r.at("rotate", after + 25) == "left"    # toward where the obstacle was (left)


def test_block(bench):
    r, ph = bench
    assert r.raw("block", mid(ph, "left-front")) is not None     # forward sensor 0
    assert r.raw("block", mid(ph, "right-front")) is not None    # forward sensor 15
    assert r.raw("block", mid(ph, "hug-left")) is None


@pytest.mark.parametrize("phase, agent, turn", [
    ("hug-left", 5, "left"),
    ("hug-right", 9, "right"),
    ("hug-tie", 10, "right"),
])
def test_limbo_stops_and_hug_turns_toward_what_is_behind(bench, phase, agent, turn):
    r, ph = bench
    t = mid(ph, phase)
    assert r.at("translate", t) == "hold"
    assert r.raw("limbo", t) is not None
    assert r.at("rotate", t) == turn
    assert r.at(f"hug[{agent}]", t) == turn


@pytest.mark.parametrize("phase, rotate, driver", [
    ("gray", "hold", None),          # the wall's edge where it should be: straight on
    ("hug-moving", "left", "hug[3]"),  # too far: spiral in while driving (figure 5-10 left)
    ("shy-left", "right", "shy[3]"),   # too close on the left: shy away (figure 5-10 right)
    ("shy-right", "left", "shy[3]"),   # too close on the right
])
def test_wall_following_gray_sector_hug_and_shy(bench, phase, rotate, driver):
    r, ph = bench
    t = mid(ph, phase)
    assert r.at("translate", t) == "forward"        # none of these stops the robot
    assert r.at("rotate", t) == rotate
    if driver:
        assert r.raw(driver, t) is not None
    assert r.raw("veer[0]", t) is None and r.raw("veer[15]", t) is None


def test_brake_stops_for_a_close_face_on_one_flank_but_not_in_a_doorway(bench):
    r, ph = bench
    t = mid(ph, "brake-left")
    assert r.at("translate", t) == "hold" and r.raw("brake", t) is not None
    assert r.at("rotate", t) == "right"              # SHY turns it away, on the spot
    t = mid(ph, "doorway")
    assert r.raw("brake", t) is None and r.at("translate", t) == "forward"


def test_retrace_backs_up_once_on_entering_an_open_zone_then_seek_turns_toward_the_last_side(bench):
    r, ph = bench
    t = ph["clear-2"].start
    assert r.at("translate", t + 5) == "back" and r.raw("retrace", t + 5) is not None
    assert r.at("translate", t + 30) == "hold"          # after RETRACE's 1 s, SEEK waits ...
    assert r.raw("seek_stop", t + 30) is not None
    assert r.at("rotate", t + 30) == "right"            # ... turning toward the last side seen
    assert r.at("translate", t + 50) == "forward"       # 2 s after the last reading, TREK


def test_stuck_backs_up_and_twist_jogs_right_once_the_backing_starts(bench):
    r, ph = bench
    stall, back = ph["stall"].start, ph["backing"].start
    assert r.at("translate", stall + 5) == "back"       # STUCK, while still stalled
    assert r.at("rotate", stall + 5) == "hold"          # TWIST waits for the backing to start
    assert r.at("rotate", back + 5) == "right"          # the stall cleared: TWIST
    assert r.at("translate", back + 5) == "back"
    assert r.at("rotate", back + 20) == "hold"          # 0.8 s jog only
    assert r.at("translate", back + 40) == "forward"    # 1.5 s after the stall, TREK again


def test_twist_more_jogs_three_times_as_long_after_a_quick_second_stall(bench):
    r, ph = bench
    back = ph["backing-again"].start
    assert r.at("translate", back + 5) == "back"        # STUCK
    assert r.raw("twist_more", back + 5) is not None    # a stall 3 s after the last one ended
    assert r.at("rotate", back + 30) == "right"         # past TWIST's 0.8 s, within 2.4 s
    assert r.at("rotate", back + 55) == "hold"          # 2.4 s
    first = ph["backing"].start
    assert r.raw("twist_more", first + 5) is None       # the first stall: TWIST only


def test_retrace_does_not_back_up_again_within_4_s(bench):
    r, ph = bench
    a, b = ph["lost-a"].start, ph["lost-b"].start
    assert r.at("translate", a + 5) == "back" and r.raw("retrace", a + 5) is not None
    assert r.at("translate", b + 5) == "hold"           # not RETRACE again: SEEK stands still ...
    assert r.raw("retrace", b + 5) is None
    assert r.at("rotate", b + 5) == "left"              # ... and turns toward the left, where it was


def test_a_lone_reading_is_hugs_by_default(bench):
    r, ph = bench
    t = mid(ph, "lone-front")                                # figure 5-9: HUG turns toward it
    assert r.at("rotate", t) == "left" and r.raw("shy_point[3]", t) is None
    t = mid(ph, "lone-abeam")
    assert r.at("rotate", t) == "left" and r.at("translate", t) == "hold"     # LIMBO


@pytest.fixture
def circling(backend):
    nav = compile_path(CIRCUITS / "navigation.hb", {"circle_points": "1"})
    r, stim = run_stimulus(nav, STIM, backend)
    return r, {p.name: p for p in stim.phases}


def test_shy_point_keeps_a_small_thing_abeam(circling):
    r, ph = circling
    t = mid(ph, "lone-front")
    assert r.raw("shy_point[3]", t) is not None
    assert r.at("rotate", t) == "right" and r.at("translate", t) == "forward"
    t = mid(ph, "lone-abeam")
    assert r.at("rotate", t) == "left" and r.at("translate", t) == "forward"  # circling it
    t = mid(ph, "wall-abeam")
    assert r.at("rotate", t) == "left" and r.at("translate", t) == "hold"     # LIMBO, as the seed
