"""The hand controller of figure 3-6 (§3.3), tick by tick, on every backend."""
from __future__ import annotations

from helpers import CIRCUITS, compile_path, piecewise, run, run_stimulus


def hand():
    return compile_path(CIRCUITS / "hand.hb")


def test_two_wire_table():
    """open/close wires: 01 squeeze (+1), 10 draw apart (-1), 11 stay (0), 00 don't care."""
    c = hand()
    t = c.actuators["hand"].type
    assert t.wires == ("open", "close")
    assert (t.code("close"), t.code("open"), t.code("stay"), t.code("none")) == (0b01, 0b10, 0b11, 0b00)
    velocity = {0b01: +1, 0b10: -1, 0b11: 0}
    # partial suppression is "a weak form of subtraction" (§3.3): CRUSH adds `open` to
    # whatever passes, so close (+1) becomes stay (0) and open (-1) stays open (-1)
    assert velocity[t.code("close") | 0b10] == 0
    assert velocity[t.code("open") | 0b10] == -1


def test_grab_closes_on_the_beam_and_opens_without_it(backend):
    r, _ = run_stimulus(hand(), CIRCUITS / "stimuli" / "hand-grasp.toml", backend)
    assert r.at("hand", 80) == "open"      # empty: GRAB prepares for the next object
    assert r.at("hand", 150) == "close"    # the beam is broken: GRAB squeezes


def test_crush_turns_close_into_stay_after_200_ms(backend):
    r, s = run_stimulus(hand(), CIRCUITS / "stimuli" / "hand-grasp.toml", backend)
    start = next(p.start for p in s.phases if p.name == "squeeze")
    first_force = start + next(i for i in range(20) if r.at("force", start + i) == "40")
    assert r.at("hand", first_force + 18) == "close"  # not yet held for 200 ms
    assert r.at("hand", first_force + 20) == "stay"   # CRUSH holds the force
    assert r.raw("crush", first_force + 20) == 1
    assert r.at("grab", first_force + 20) == "close"  # GRAB still asks to close ...
    assert r.at("hand.P_crush", first_force + 20) == "stay"  # ... and the open wire is added


def test_excess_opens_and_keeps_opening_past_the_threshold(backend):
    r, s = run_stimulus(hand(), CIRCUITS / "stimuli" / "hand-grasp.toml", backend)
    ex = next(p for p in s.phases if p.name == "excess")
    rel = next(p for p in s.phases if p.name == "relieved")
    assert r.at("hand", ex.start + 20) == "open"
    drop = rel.start + next(i for i in range(20) if r.at("force", rel.start + i) == "10")
    assert r.at("hand", drop + 8) == "open"  # 80 ms after the force fell: the monostable holds
    assert r.at("hand", drop + 12) == "close"  # 120 ms after: EXCESS has let go, GRAB closes


def test_deposit_keeps_opening_after_the_wrist_clears(backend):
    r, s = run_stimulus(hand(), CIRCUITS / "stimuli" / "hand-deposit.toml", backend)
    wrist = next(p for p in s.phases if p.name == "wrist")
    released = next(p for p in s.phases if p.name == "released")
    assert r.at("hand", wrist.start - 5) == "close"  # holding the can
    assert r.at("hand", wrist.start + 20) == "open"
    cleared = released.start + next(i for i in range(20) if r.at("wrist", released.start + i) == "0")
    # the beam still sees the can, yet the hand keeps opening for DEPOSIT's 1 s ...
    assert r.at("beam", cleared + 50) == "1"
    assert all(r.at("hand", t) == "open" for t in range(cleared, cleared + 95))
    # ... and then GRAB regrasps
    assert r.at("hand", cleared + 115) == "close"


def test_crush_lets_an_open_command_through(backend):
    """CRUSH only sets `open`: when DEPOSIT opens, the command passes unaltered (§3.3)."""
    r, _ = run_stimulus(hand(), CIRCUITS / "stimuli" / "hand-crush.csv", backend)
    assert r.at("hand", 120) == "stay"        # squeezing held for > 500 ms: CRUSH
    assert r.raw("crush", 170) == 1           # CRUSH still active while the wrist trips
    assert r.at("hand", 170) == "open"        # DEPOSIT's open passes through CRUSH


def test_killing_grab_leaves_claw_in_charge(backend):
    """The default behaviour takes over when its dominant's board is switched off (§2.3)."""
    c = hand()
    r = run(c, piecewise(100, {0: {"beam": 1}}), backend, disabled={"grab"})
    assert r.at("hand", 50) == "stay"


def test_disabling_cradle_lets_the_grip_squeeze(backend):
    r, s = run_stimulus(hand(), CIRCUITS / "stimuli" / "hand-grasp.toml", backend, disabled={"Cradle"})
    sq = next(p for p in s.phases if p.name == "squeeze")
    assert r.at("hand", sq.start + 100) == "close"


def test_parameter_override_lengthens_deposit(backend):
    c = compile_path(CIRCUITS / "hand.hb", params={"deposit.hold": "2s"})
    r, s = run_stimulus(c, CIRCUITS / "stimuli" / "hand-deposit.toml", backend)
    released = next(p for p in s.phases if p.name == "released")
    assert r.at("hand", released.start + 150) == "open"  # still opening 1.5 s later
