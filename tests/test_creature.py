"""The whole creature (TR 1151): circuits/herbert.hb's behaviours counted against the
seed's list, and the Strategic level (circuits/strategic.hb, §5.3) tick by tick on every
backend: the door detector, inbound mode, ORIENT, BALK, LOST and where they sit."""
from __future__ import annotations

import json
from functools import lru_cache

import pytest

from helpers import CIRCUITS, compile_path, piecewise, run

# The seed's 41 behaviours by level: chapter 3 (hand figure 3-6, arm figure 3-8, Swivel
# figure 3-13), chapter 4 (figure 4-15), chapter 5 (figure 5-5).
SEED = {
    "Grip": ["claw", "grab", "deposit"],
    "Cradle": ["excess", "crush", "spread"],
    "Local": ["egypt", "over", "extend", "back", "stop"],
    "Skim": ["descend", "diagonal", "bounce", "surface", "uncrash"],
    "Park": ["engarde", "home"],
    "Path": ["hoist", "edge"],
    "Swivel": ["freeze", "limp", "twist", "quench"],
    "Seek": ["align", "approach", "stare", "tail"],
    "Lock": ["tuck", "point"],
    "Stall": ["trek", "stuck", "twist"],
    "Avoid": ["block", "veer"],
    "Thigmo": ["limbo", "retrace", "hug"],
    "Strategic": ["orient", "balk", "lost"],
}
# navigation.hb's additions, each marked "not in TR 1151" there (docs/navigation.md), and
# herbert.hb's YARD (docs/creature.md)
NOT_IN_SEED = {"Stall": ["unstick", "twist_more"], "Avoid": ["persist_left", "persist_right", "unwedge", "brake", "shy", "shy_point"],
               "Thigmo": ["seek_stop", "seek_left", "seek_right"], "Interlock": ["yard", "sight"]}


def test_the_seed_has_41_behaviours():
    assert sum(len(v) for v in SEED.values()) == 41


def test_herbert_lists_exactly_the_seeds_behaviours_by_level(capsys):
    from herbertc.cli import main
    assert main(["info", str(CIRCUITS / "herbert.hb"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    got = {}
    for lv in info["levels"]:
        names = []
        for m in lv["modules"]:
            n = m["name"].split("::")[-1].split("[")[0]  # a space table is one behaviour
            if n not in names:
                names.append(n)
        got[lv["name"]] = sorted(names)
    want = {k: sorted(SEED.get(k, []) + NOT_IN_SEED.get(k, [])) for k in {**SEED, **NOT_IN_SEED}}
    assert got == want
    assert not info["modules_outside_levels"]


@lru_cache(maxsize=None)
def herbert():
    return compile_path(CIRCUITS / "herbert.hb")


@pytest.mark.parametrize("in_yard,turn", [(0, "left"), (1, "hold")])
def test_swivel_turns_the_base_only_with_the_arm_out(backend, in_yard, turn):
    """The hand out of its yard, the left IR alone sees the can: after TWIST's 600 ms of
    certainty it turns the base for 200 ms (left: the right IR alone, "looks left"), over POINT,
    which holds the base while the hand is away from home.  With the arm in its yard
    YARD inhibits TWIST and QUENCH, and POINT's hold gets through."""
    n = 120
    r = run(herbert(), piecewise(n, {0: {"at_home": 0, "in_yard": in_yard, "ir_right": 1, "sep": OPEN}}), backend)
    assert r.at("rotate", 70) == turn and r.at("rotate", 90) == "hold"  # a 200 ms pulse
    assert 70 in r.present("swivel::twist") and (70 in r.present("yard")) == bool(in_yard)


@pytest.mark.parametrize("can_seen,x,sep,settle,frozen", [(0, 113, 68, None, True), (1, 113, 68, None, False),
                                                          (1, 40, 68, None, True), (0, 113, 42, None, True),
                                                          (0, 113, 42, "1 s", False)])
def test_sight_keeps_the_parked_arm_parked_unless_a_can_was_seen_or_it_is_time_to_deposit(backend, can_seen, x, sep,
                                                                                         settle, frozen):
    """SIGHT (not in TR 1151, §4.3's proposal): the base still for over 2 s (TUCK has let
    go), the arm at home: with no can seen the arm gets `stop` from SIGHT; a can seen (the
    last two scans, inside ALIGN's slice: vision.hb's `centred`) and the arm's own chain
    (ENGARDE) deploys it; the fingers closed (carrying) deploy it once the base has been
    still for `settle` (10 s; 1 s here).  A can seen left of the slice (scan line 40)
    keeps the arm parked while ALIGN turns the base."""
    n = 240
    # scan line 113 is inside ALIGN's slice (99..127); on row 0 a disparity of 252 lies
    # between agent (0, 4)'s far (250) and near (255) thresholds: APPROACH is quiet too
    stim = {"at_home": 1, "in_yard": 1, "sep": sep, "ir_bottom": ring(7, 8), "can.seen": can_seen, "can.x": x,
            "can.y": 0, "can.disparity": 252}  # a wall behind: LIMBO holds the base still
    c = herbert() if settle is None else compile_path(CIRCUITS / "herbert.hb", {"sight.settle": settle})
    r = run(c, piecewise(n, {0: stim}), backend)
    assert r.at("translate", 235) == "hold" and 235 not in r.present("tuck")
    assert (235 in r.present("sight")) == frozen
    assert (r.at("arm", 235) == "stop") == frozen


# ------------------------------------------------------------------ Strategic
HZ = 100
SOUTH = 128  # the home vector (compass counts)
OPEN = 68    # fingers open, 4.25"
CLOSED = 42  # closed on a 2.6" can


@lru_cache(maxsize=None)
def strategic():
    return compile_path(CIRCUITS / "strategic.hb")


def ring(*on: int) -> int:
    return sum(1 << i for i in on)


# A door on the left: jambs at sensors 2 and 6 with the gap (3, 4, 5) between them, and
# the room on the other side open (7..15, 0, 1: eleven readings).  The jambs are lone
# readings, so the cleaned map (Avoid's) is empty: only Thigmo's HUG answers (sensor 6).
DOOR = ring(2, 6)


def scan(bits: int, heading: int, sep: int, at_home: int = 1) -> dict:
    return {"ir_bottom": bits, "ir_top": 0, "compass": heading, "sep": sep, "at_home": at_home}


def go(bits, heading, sep, n=HZ // 2):
    return lambda backend: run(strategic(), piecewise(n, {0: scan(bits, heading, sep)}), backend)


@pytest.mark.parametrize("bits,door", [
    (DOOR, 1),                       # 3-reading aperture and an 11-reading one
    (ring(2, 7), 1),                 # a 4-reading aperture (3..6)
    (ring(2, 8), 1),                 # 5 readings (3..7), the other 9
    (ring(2, 9), 0),                 # 6 readings: not narrow; 8 the other way: not wide
    (ring(1, 5, 9, 13), 0),          # close quarters: 3-reading apertures, none wide
    (ring(3, 4, 11, 12), 0),         # a corridor: two 6-reading apertures
    (ring(2, 3, 4, 5, 6), 0),        # one wall: no narrow aperture
    (0, 0),                          # open space: wide only
])
def test_door_detector_needs_a_narrow_and_a_wide_aperture(backend, bits, door):
    """"If there is both a narrow aperture (3-5 readings) and a wide aperture (> 8
    readings), the robot has discovered a door."""
    r = go(bits, SOUTH, OPEN, n=3)(backend)
    assert r.at("door", 2) == str(door)


def test_orient_turns_toward_home_at_a_door_when_inbound(backend):
    """Inbound (fingers closed on a can) at a door, heading 45 deg east of south (compass
    96): ORIENT turns clockwise (right), toward south -- over Thigmo's HUG, which wants
    left (sensor 6)."""
    r = go(DOOR, 96, CLOSED)(backend)
    assert r.at("rotate", 10) == "right" and r.present("orient")
    r = go(DOOR, 160, CLOSED)(backend)  # 45 deg west of south: anticlockwise
    assert r.at("rotate", 10) == "left"


def test_orient_and_balk_are_quiet_outbound(backend):
    """"Both the ORIENT and BALK modules are only active on the inbound leg": the hand
    open, HUG drives rotation and nothing holds translation."""
    r = go(DOOR, 96, OPEN)(backend)
    assert r.raw("orient", 10) is None and r.raw("balk", 10) is None
    assert r.at("rotate", 10) == "left"  # HUG


@pytest.mark.parametrize("heading,held", [(96, True), (106, True), (107, False), (128, False), (149, False),
                                          (150, True)])
def test_balk_holds_the_base_unless_within_30_degrees_of_home(backend, heading, held):
    """BALK's "fairly loose (e.g. +/- 30 degrees)" threshold: 21 counts of 1.4 deg."""
    r = go(DOOR, heading, CLOSED)(backend)
    assert (r.raw("balk", 10) is not None) == held
    assert r.at("translate", 10) == ("hold" if held else "forward")


def test_orient_defers_to_avoid(backend):
    """Something ahead-left (sensors 0..2 corroborate each other) with the door (3..5
    narrow, 7..15 wide) still detected: ORIENT wants left (heading 45 deg west of south),
    VEER's free pixel 14 says right, and VEER wins."""
    r = go(ring(0, 1, 2, 6), 160, CLOSED)(backend)
    assert r.at("door", 10) == "1" and r.present("orient") and r.present("veer[14]")
    assert r.at("rotate", 10) == "right"


def test_orient_and_balk_sit_under_avoid_and_over_thigmo():
    """The chains as composed: ORIENT under every Avoid module on rotate and over every
    Thigmo one; BALK under Avoid's BLOCK and BRAKE and over SEEK's stop (navigation.hb
    puts RETRACE and LIMBO above Avoid on translation; BALK is not placed over them)."""
    c = strategic()
    order = {a: [m.name for m in _chain(c, a)] for a in ("rotate", "translate")}
    rot, tr = order["rotate"], order["translate"]
    avoid = [m for m in c.levels["Avoid"] if m in rot]
    thigmo = [m for m in c.levels["Thigmo"] if m in rot]
    assert max(rot.index(m) for m in avoid) < rot.index("orient") < min(rot.index(m) for m in thigmo)
    assert tr.index("block") < tr.index("brake") < tr.index("balk") < tr.index("seek_stop") < tr.index("trek")


def _chain(c, actuator):
    """The modules feeding an actuator, dominant first."""
    from herbertc.passes.lint import _modules_under
    return _modules_under(c.actuators[actuator].driver)


def test_orient_holds_a_door_sighting_for_a_moment(backend):
    """The door seen once (the beams sparkle): ORIENT keeps turning for `nearby` (1 s)."""
    n = 2 * HZ
    r = run(strategic(), piecewise(n, {0: scan(DOOR, 96, CLOSED), 5: scan(0, 96, CLOSED)}), backend)
    on = [r.raw("orient", k) is not None for k in range(n)]
    assert on[50] and on[HZ] and not on[HZ + 10]


@pytest.mark.parametrize("heading,lost", [(0, False), (38, False), (218, False), (128, True), (41, True), (215, True),
                                          (196, True)])
def test_lost_closes_the_hand_at_a_door_not_approached_from_home(backend, heading, lost):
    """"every time the robot approaches a door the LOST behavior checks whether the robot
    has come from the direction of home" -- heading within 55 deg (39 counts) of north,
    directly away from home -- and if not "forces the hand to close for a length of
    time" (over GRAB, which would open the empty hand)."""
    n = 3 * HZ
    r = run(strategic(), piecewise(n, {0: scan(0, heading, OPEN), 10: scan(DOOR, heading, OPEN),
                                       20: scan(0, heading, OPEN)}), backend)
    closing = [r.at("hand", k) == "close" for k in range(n)]
    assert closing[-1] == lost and closing[50] == lost
    if lost:
        assert r.present("lost")[0] <= 12  # from the door on


AHEAD = ring(15, 3)  # a 3-reading aperture straight ahead (0, 1, 2) and the rest open


def test_lost_reads_only_a_door_beside_the_robot_with_the_hand_parked(backend):
    """LOST's `door_beside` (not in TR 1151): the narrow aperture must span the sensors
    abeam, as an opening in a followed wall does -- a gap ahead (a corner's diagonal, a
    desk's legs) is a `door` to ORIENT and BALK but not an arrival for LOST; and a robot
    with its arm out (the hand not parked) approaches no door."""
    n = 3 * HZ
    for bits, at_home, fires in ((DOOR, 1, True), (AHEAD, 1, False), (DOOR, 0, False)):
        r = run(strategic(), piecewise(n, {0: scan(0, 128, OPEN, at_home), 10: scan(bits, 128, OPEN, at_home),
                                           20: scan(0, 128, OPEN, at_home)}), backend)
        assert r.at("door", 12) == "1"
        assert bool(r.present("lost")) == fires, (bits, at_home)


def test_lost_is_renewed_at_each_door_and_yields_to_deposit(backend):
    """The seed's LOST (`renew` = 1): "At each door on the way home, the monostable inside
    LOST is reset and the hand remains closed"; at home "DEPOSIT opens the fingers to
    release the can".  A door is one arrival: the second here comes 1.2 s after the first
    sighting ended (past `nearby`, 1 s)."""
    c = compile_path(CIRCUITS / "strategic.hb", {"lost.hold": "1 s", "lost.renew": "1"})
    n = 3 * HZ
    seq = {0: scan(DOOR, 128, CLOSED), 10: scan(0, 128, CLOSED), 130: scan(DOOR, 128, CLOSED),
           140: scan(0, 128, CLOSED)}
    r = run(c, piecewise(n, seq), backend)
    hand = [r.at("hand", k) for k in range(n)]
    assert hand[200] == "close"            # 1 s after the second door, not the first
    assert hand[260] == "open"             # expired: GRAB opens the (empty) hand
    seq[180] = {"wrist": 1}
    r = run(c, piecewise(n, seq), backend)
    assert r.at("hand", 185) == "open" and 185 in r.present("deposit") and 185 in r.present("lost")


def test_lost_acts_only_outbound_by_default(backend):
    """`renew` = 0 (not in TR 1151): with the fingers closed (carrying, or closed by an
    earlier LOST) a door approached from the wrong side does not start LOST; with them
    open it does."""
    c = compile_path(CIRCUITS / "strategic.hb", {"lost.hold": "1 s"})
    n = HZ
    for sep, fires in ((CLOSED, False), (OPEN, True)):
        r = run(c, piecewise(n, {0: scan(0, 128, sep), 10: scan(DOOR, 128, sep), 20: scan(0, 128, sep)}), backend)
        assert bool(r.present("lost")) == fires


def test_lost_counts_a_flickering_door_once(backend):
    """Standing at a door (home, just past it) the detector flickers with the beams: each
    flicker within `nearby` of the last is the same door, so LOST is not renewed by it and
    the empty hand opens when LOST's time is up."""
    c = compile_path(CIRCUITS / "strategic.hb", {"lost.hold": "1 s"})
    n = 3 * HZ
    seq = {}
    for k in range(0, n, 50):  # seen for 0.1 s every 0.5 s
        seq[k], seq[k + 10] = scan(DOOR, 128, OPEN), scan(0, 128, OPEN)
    r = run(c, piecewise(n, seq), backend)
    assert r.at("hand", 50) == "close" and r.at("hand", 250) == "open"
    assert r.at("door", 250) == "1" and r.present("lost")[-1] < 110


# ------------------------------------------------------------------ collect, homing
def _creature_run(rows: list[tuple], home=(0.0, 0.0, 1.0, 1.0)):
    """A CreatureRun from (time, holding, driver_arm, driver_rotate, tip_x, tip_y, can_seen) rows."""
    import numpy as np
    from herbertc.experiment.creature import _COLS, CreatureRun, _columns
    from herbertc.experiment.trial import WorldRun
    head = "time_s,x_m,y_m,heading_deg," + ",".join(_COLS)
    lines = [head] + [f"{t},{x},{y},0,{h},{a},{r},trek,{x},{y},{s}" for t, h, a, r, x, y, s in rows]
    text = "\n".join(lines) + "\n"
    t = np.array([row[0] for row in rows], dtype=float)
    xs = np.array([row[4] for row in rows], dtype=float)
    ys = np.array([row[5] for row in rows], dtype=float)
    w = WorldRun(0, t, xs, ys, np.zeros(len(t)), 0, [], [], [], text)
    return CreatureRun(w, home, _columns(text, _COLS))


def test_collect_counts_a_can_carried_home_and_not_one_dropped_on_the_way():
    from herbertc.experiment.creature import FAILURES, collect_measures
    far, home = (5.0, 5.0), (0.2, 0.1)
    rows = [(0.0, "-", "tuck", "hug", *far, 0), (1.0, "-", "tuck", "align", *far, 1), (2.0, "-", "engarde", "point", *far, 1),
            (3.0, "can1", "home", "point", *far, 1), (4.0, "can1", "tuck", "orient", *home, 0),
            (5.0, "can1", "engarde", "point", *home, 0), (6.0, "-", "home", "point", *home, 0),
            (7.0, "-", "tuck", "hug", *far, 0), (8.0, "can2", "home", "point", *far, 0), (9.0, "-", "tuck", "hug", *far, 0)]
    m = collect_measures(_creature_run(rows))
    assert m["delivered"] == 1 and m["grasps"] == 2 and m["released_away"] == 1
    assert FAILURES[m["failure"]] == "delivered"
    assert m["per_hour"] == pytest.approx(1 / (10 / 3600))
    assert (m["search_s"], m["align_s"], m["grope_s"], m["travel_s"], m["deposit_s"]) == (3.0, 1.0, 2.0, 1.0, 3.0)
    m = collect_measures(_creature_run(rows[:4]))  # still carrying at the end
    assert m["delivered"] == 0 and FAILURES[m["failure"]] == "carried_not_home"


def test_collect_counts_an_arm_held_by_sight_as_parked():
    from herbertc.experiment.creature import _phase
    assert _phase("-", "sight", "hug[3]", "trek") == "search"
    assert _phase("-", "engarde", "point", "point") == "grope"


def test_collect_and_homing_are_registered():
    from herbertc.experiment import registry
    assert {"collect", "homing"} <= set(registry.names())
    assert registry.get("collect").circuit == "circuits/herbert.hb" and registry.get("homing").indexed


def test_a_diagram_dot_cannot_lay_out_is_a_clear_error_not_a_traceback(tmp_path, capsys):
    """graphviz 2.43 fails on the whole of herbert.hb; the command says so and exits 2."""
    import shutil
    from herbertc.cli import main
    if shutil.which("dot") is None:
        pytest.skip("graphviz's dot is not installed")
    rc = main(["diagram", str(CIRCUITS / "herbert.hb"), "-o", str(tmp_path / "h.svg")])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err
    assert rc == 0 or (rc == 2 and "-o FILE.dot works" in err)


def test_collect_starts_on_free_floor_in_home_or_lab_w_and_the_seed_fixes_it():
    from herbertc.experiment.creature import FOOT, ROOM_RECTS, START_ROOMS, collect_start
    from herbertc.world.scenario import load_scenario, start_problem
    sc = load_scenario(CIRCUITS.parent / "world" / "scenarios" / "office.toml")
    poses = [collect_start(sc, s) for s in range(40)]
    assert poses[3] == collect_start(sc, 3)
    for p in poses:
        assert start_problem(sc, p) is None
        assert any(x0 <= p.x / FOOT <= x1 and y0 <= p.y / FOOT <= y1
                   for x0, y0, x1, y1 in (ROOM_RECTS[n] for n in START_ROOMS))
    assert len({(round(p.x, 3), round(p.y, 3)) for p in poses}) == 40
