"""The Seek and Lock levels of circuits/vision.hb (TR 1151 §4.3, figures 4-13..4-15), tick
by tick on every backend, following the seed's narrative; and the striper calibration
(§4.3) that its space tables are built from."""
from __future__ import annotations

import re
from functools import lru_cache

import pytest

from helpers import CIRCUITS, compile_path, piecewise, run

TABLE = CIRCUITS / "devices" / "striper-calibration.hb"
HZ = 20
PARKED = {"at_home": 1, "sep": 68}  # hand at home, fingers open (4.25")
NAV_OFF = ("Stall", "Avoid", "Thigmo")  # chapter 4's robot: navigation's levels switched off


def go(circuit, inputs, backend):
    return run(circuit, inputs, backend, disabled=NAV_OFF)


@lru_cache(maxsize=None)
def vision(**params):
    return compile_path(CIRCUITS / "vision.hb", params or None)


@lru_cache(maxsize=None)
def table() -> dict:
    text = TABLE.read_text()
    out: dict = {}
    for name, val in re.findall(r"^const (\w+) : u8 = (\d+)", text, re.M):
        out[name] = int(val)
    for name, body in re.findall(r"^const (\w+) : u8 = \[(.*?)\]", text, re.M | re.S):
        out[name] = [int(v) for v in re.findall(r"\b\d+\b", re.sub(r"#.*", "", body))]
    return out


def report(x: int, y: int, d: int, seen: int = 1) -> dict:
    return {"can.seen": seen, "can.x": x, "can.y": y, "can.disparity": d}


def agent_pixel(row: int, b: int) -> tuple[int, int, int]:
    """A scan line inside APPROACH agent (row, b)'s bin and its two thresholds."""
    t = table()
    x = t["APPROACH_X0"] + t["APPROACH_BIN"] * b + t["APPROACH_BIN"] // 2
    return x, t["NEAR"][row * 8 + b], t["FAR"][row * 8 + b]


def scans(r) -> list[int]:
    return [k for k, v in enumerate(r.series("scan")) if v == "1"]


# ------------------------------------------------------------------ ALIGN
@pytest.mark.parametrize("side,x", [("left", 40), ("right", 200)])
def test_align_emits_one_brief_rotation_pulse_per_scan(backend, side, x):
    """"On each scan of the light striper, ALIGN then activates the operator whose region
    includes the object ... This in turn emits a brief rotation pulse"; its length is the
    module's monostable (200 ms), then nothing until the next scan."""
    n = 5 * HZ
    r = go(vision(), piecewise(n, {0: {**PARKED, **report(x, 15, 150)}}), backend)
    turning = [k for k in range(n) if r.at("rotate", k) == side]
    s = scans(r)
    assert len(s) >= 4
    for a, b in zip(s, s[1:]):  # one 4-tick pulse (200 ms at 20 Hz) after every scan
        assert [k for k in turning if a <= k < b] == [a + 1, a + 2, a + 3, a + 4]
    assert r.at("rotate", s[0] + 6) == "hold"  # between pulses STARE holds the base still


def test_align_is_quiet_inside_the_workspace_slice(backend):
    """"If the selected object appears inside the workspace, no motion is necessary."""
    t = table()
    mid = (t["WS_LEFT"] + t["WS_RIGHT"]) // 2
    x, near, far = agent_pixel(20, 4)
    inside = (near + far) // 2
    r = go(vision(), piecewise(4 * HZ, {0: {**PARKED, **report(mid, 20, inside)}}), backend)
    assert all(v == "hold" for v in r.series("rotate"))
    assert all(v == "hold" for v in r.series("translate"))
    assert r.present("align[0]") == [] and r.present("align[1]") == []


# ------------------------------------------------------------------ APPROACH
@pytest.mark.parametrize("row,b", [(20, 3), (12, 6)])
def test_approach_agent_compares_raw_disparity_with_its_pixels_thresholds(backend, row, b):
    """Figure 4-13: the agent at the can's pixel drives the base forward when the raw
    disparity is below its far-plane threshold, back when above its near-plane one, and
    falls quiet between them; no other agent fires."""
    x, near, far = agent_pixel(row, b)
    n = 3 * HZ
    seq = {0: {**PARKED, **report(x, row, far - 3)}, n: report(x, row, near + 3), 2 * n: report(x, row, (near + far) // 2)}
    r = go(vision(), piecewise(3 * n + HZ, seq), backend)
    s = scans(r)
    k1 = next(k for k in s if k >= 0) + 2
    k2 = next(k for k in s if k >= n) + 2
    k3 = next(k for k in s if k >= 2 * n) + 2
    me = f"approach[{row}][{b}]"
    assert r.at("translate", k1) == "forward" and r.raw(me, k1) is not None
    assert r.at("translate", k2) == "back" and r.raw(me, k2) is not None
    assert r.at("translate", k3) == "hold" and r.raw(me, k3) is None  # in the window: STARE's hold
    others = [m for m in r.cols if m.startswith("approach[") and "." not in m and m != me]
    assert all(not r.present(m) for m in others)


def test_approach_responds_only_around_the_workspace(backend):
    """Figure 4-14: "APPROACH, however, only responds to cans in a small area around the
    workspace" -- a can far off to the side is turned towards, not driven at."""
    t = table()
    x = t["APPROACH_X0"] - 10
    r = go(vision(), piecewise(2 * HZ, {0: {**PARKED, **report(x, 20, 10)}}), backend)
    assert "forward" not in r.series("translate")
    assert "left" in r.series("rotate")


# ------------------------------------------------------------------ STARE
def test_stare_holds_the_base_for_two_scans_after_a_sighting(backend):
    """"If a can has been spotted recently (within the last two scans), this module grabs
    control of the base's motors to keep it in the same place.\""""
    t = table()
    mid = (t["WS_LEFT"] + t["WS_RIGHT"]) // 2
    x, near, far = agent_pixel(20, 4)
    n = 6 * HZ
    r = go(vision(), piecewise(n, {0: {**PARKED, **report(mid, 20, (near + far) // 2)}, 10: report(0, 0, 0, 0)}),
            backend)
    held = r.present("stare>translate")
    assert held[0] <= 1
    last = held[-1]
    gone = scans(r)[1]  # the first scan without the can (the report is held until then)
    assert 2.1 * HZ <= last - gone <= 2.3 * HZ  # 2200 ms: two sweeps of 32/30 s
    assert r.at("translate", last + 2) == "hold"  # the actuators' idle: nothing drives


def test_stare_gets_bored_and_disregards_sightings_for_a_while(backend):
    """"If the robot has continually observed something for long time, STARE gets bored
    and, for a while, disregards all objects sighted."  (-P observe=5s for the test.)"""
    t = table()
    mid = (t["WS_LEFT"] + t["WS_RIGHT"]) // 2
    x, near, far = agent_pixel(20, 4)
    c = vision(observe="5 s")
    n = 45 * HZ
    r = go(c, piecewise(n, {0: {**PARKED, **report(mid, 20, (near + far) // 2)}}), backend)
    on = [r.raw("stare>translate", k) is not None for k in range(n)]
    first_off = on.index(False, 2)
    assert 7 * HZ <= first_off <= 8 * HZ     # 5 s of observation, then the 2.2 s memory runs out
    back_on = on.index(True, first_off)
    assert 35 * HZ <= back_on <= 38 * HZ     # bored for 30 s, then it looks again


def test_stare_is_bored_by_a_sighting_that_comes_and_goes(backend):
    """A can seen on one sweep in two, with three-sweep gaps now and then, is still
    "continually observed": sightings no more than 6 s apart count (`watching`), so STARE
    gets bored after `observe` though `recent` (two sweeps) lapsed in the gaps.
    (-P observe=8s for the test.)"""
    t = table()
    mid = (t["WS_LEFT"] + t["WS_RIGHT"]) // 2
    x, near, far = agent_pixel(20, 4)
    c = vision(observe="8 s")
    sweep = HZ * 32 // 30  # ticks per sweep, rounded down
    n = 20 * HZ
    seq = {}
    for k, t0 in enumerate(range(0, n, sweep)):
        seen = 1 if (k % 2 == 0 and k % 7 != 6) else 0   # every other sweep; a 3-sweep gap each 7
        seq[t0] = {**PARKED, **report(mid, 20, (near + far) // 2, seen)}
    r = go(c, piecewise(n, seq), backend)
    recent = [r.at("recent", k) == "1" for k in range(n)]
    assert False in recent[2 * HZ:8 * HZ]     # the two-sweep memory lapsed in a gap
    bored = [r.at("bored", k) == "1" for k in range(n)]
    assert bored.index(True) <= 10 * HZ       # yet bored within ~8 s of the first sighting


# ------------------------------------------------------------------ TAIL
def test_tail_turns_round_ballistically_when_the_hand_parks_closed(backend):
    """"this module watches for the hand to be in the parked position with the fingers
    closed.  When this first occurs, TAIL directs the robot to ballistically turn around"
    -- 7.2 s at 25 deg/s, once: it does not turn again while the hand stays so."""
    n = 20 * HZ
    seq = {0: {"at_home": 0, "sep": 42, **report(0, 0, 0, 0)}, 2 * HZ: {"at_home": 1}}
    r = go(vision(), piecewise(n, seq), backend)
    turning = [k for k in range(n) if r.raw("tail", k) is not None]
    assert turning and r.at("rotate", turning[0]) == "left"
    assert len(turning) == 144  # 7.2 s
    assert turning[0] <= 2 * HZ + 2
    assert r.at("rotate", turning[-1] + 5) == "hold"


def test_tail_ignores_an_open_hand_coming_home(backend):
    r = go(vision(), piecewise(10 * HZ, {0: {"at_home": 0, "sep": 68, **report(0, 0, 0, 0)}, 20: {"at_home": 1}}),
            backend)
    assert not r.present("tail")


# ------------------------------------------------------------------ Lock
def test_tuck_freezes_the_arm_while_the_base_advances_and_a_while_after(backend):
    """TUCK "freezes the arm if the base has advanced or retreated recently"; when
    APPROACH falls quiet it relinquishes the arm (2 s later)."""
    x, near, far = agent_pixel(20, 4)
    n = 8 * HZ
    seq = {0: {**PARKED, **report(x, 20, far - 5)}, 2 * HZ: report(x, 20, (near + far) // 2)}
    r = go(vision(), piecewise(n, seq), backend)
    fwd = [k for k in range(n) if r.at("translate", k) == "forward"]
    assert fwd
    assert all(r.raw("tuck", k) is not None and r.at("arm", k) == "stop" for k in fwd[1:])
    last = fwd[-1]
    assert r.raw("tuck", last + 2 * HZ - 2) is not None
    assert r.raw("tuck", last + 2 * HZ + 2) is None


def test_point_holds_the_base_while_the_hand_is_out(backend):
    """POINT "prohibits any movement of the base unless the robot's hand is at its home
    location": APPROACH and ALIGN are overridden."""
    x, near, far = agent_pixel(20, 4)
    n = 4 * HZ
    r = go(vision(), piecewise(n, {0: {"at_home": 0, "sep": 68, **report(40, 20, 10)}}), backend)
    assert r.present("align[0]")  # ALIGN still asks to turn ...
    assert all(r.at("rotate", k) == "hold" and r.at("translate", k) == "hold" for k in range(n))  # ... POINT wins
    assert len(r.present("point>translate")) == n


# ------------------------------------------------------------------ calibration (§4.3)
def test_recalibration_reproduces_the_committed_table(tmp_path):
    """The table vision.hb imports is what `herbertc striper --calibrate` writes."""
    from herbertc.cli import main
    out = tmp_path / "cal.hb"
    assert main(["striper", "--calibrate", "-o", str(out)]) == 0
    assert out.read_text() == TABLE.read_text()


def test_calibrated_thresholds_are_ordered_and_the_slice_holds_the_workspace():
    """Within a row a nearer plane has the larger disparity, so NEAR > FAR wherever the
    camera saw both planes; the slice of ALIGN lies inside APPROACH's region (figure 4-14)."""
    t = table()
    both = [(n, f) for n, f in zip(t["NEAR"], t["FAR"]) if n not in (0, 255) and f != 0]
    assert len(both) >= 8 * 20
    assert all(n > f for n, f in both)
    x0, x1 = t["APPROACH_X0"], t["APPROACH_X0"] + 8 * t["APPROACH_BIN"]
    assert x0 < t["WS_LEFT"] < t["WS_RIGHT"] < x1


def test_calibrate_flag_errors_are_usage_errors(tmp_path, capsys):
    from herbertc.cli import main
    assert main(["striper", "--calibrate", "-o", str(tmp_path / "x.png")]) == 2
    assert "writes a .hb table" in capsys.readouterr().err
    assert main(["striper", "world/scenarios/bench.toml", "-o", str(tmp_path / "x.png")]) == 2
    assert "--pose" in capsys.readouterr().err


# ------------------------------------------------------------------ experiments (§4.4)
def test_one_visual_centring_trial_centres_its_can():
    """A trial of the registered `visual-centring` experiment: the can starts off to the
    side and far, ends in the grab zone with the base still (trial 1 of base seed 1,
    centred in docs/creature.md's run)."""
    from herbertc.experiment import registry
    from herbertc.experiment.registry import Variant
    from herbertc.experiment.seeding import trial_seed
    from herbertc.experiment.trial import TrialSpec, execute
    assert {"visual-centring", "phantom", "phantom-bench"} <= set(registry.names())
    seed = trial_seed(1, "visual-centring", 1)
    row = execute(TrialSpec("visual-centring", 1, 1, seed, Variant.make(), "py", None))
    m = row["measures"]
    assert abs(m["start_w_in"]) > 1.5 and m["align_pulses"] >= 1  # ALIGN had to turn
    assert row["success"] and m["in_zone"] and abs(m["w_in"]) <= 1.5


def test_phantom_window_matches_the_calibration():
    """A report in ALIGN's slice between its pixel's thresholds is in the grab window;
    one beyond the far plane or off the slice is not."""
    from herbertc.experiment.vision import in_window
    t = table()
    mid = (t["WS_LEFT"] + t["WS_RIGHT"]) // 2
    _, near, far = agent_pixel(20, 4)
    assert in_window(1, mid, 20, (near + far) // 2)
    assert not in_window(1, mid, 20, far - 5)
    assert not in_window(1, t["WS_LEFT"] - 5, 20, (near + far) // 2)
    assert not in_window(0, mid, 20, (near + far) // 2)


def test_seek_disregards_sightings_while_the_fingers_are_closed(backend):
    """Not in TR 1151 (docs/creature.md): on the way home, fingers closed on a can (or
    closed by LOST), a can seen moves neither ALIGN nor STARE."""
    n = 3 * HZ
    r = go(vision(), piecewise(n, {0: {"at_home": 1, "sep": 42, **report(40, 15, 150)}}), backend)
    assert not r.present("stare>translate") and not any(r.present(f"align[{k}]") for k in (0, 1))
    r = go(vision(), piecewise(n, {0: {**PARKED, **report(40, 15, 150)}}), backend)
    assert r.present("stare>translate") and r.present("align[0]")
