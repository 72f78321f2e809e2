"""The winner wire of every actuator (docs/semantics.md, "Winners"), on every backend."""
from __future__ import annotations

from helpers import CIRCUITS, ROOT, compile_path, compile_text, piecewise, run, run_stimulus

from herbertc.winners import Tables, canonical, join
from herbertc.wires import trace_columns

KINDS = ROOT / "tests" / "golden" / "samples" / "kinds.hb"


def test_the_winner_column_follows_its_actuator():
    names = [c.name for c in trace_columns(compile_path(CIRCUITS / "hand.hb"))]
    assert names[-2:] == ["hand", "hand.winner"]
    names = [c.name for c in trace_columns(compile_path(CIRCUITS / "navigation.hb"))]
    assert names[-4:] == ["rotate", "rotate.winner", "translate", "translate.winner"]


def test_labels_join_each_module_once_in_order():
    assert join(["crush", "grab"]) == "crush+grab"
    assert join(["a+b", "", "b", "c"]) == "a+b+c"
    assert canonical(("", "x", "x", "y", "x")) == {2: 1, 4: 1}


def test_hand_winners_name_the_module_that_commands(backend):
    r, s = run_stimulus(compile_path(CIRCUITS / "hand.hb"), CIRCUITS / "stimuli" / "hand-grasp.toml", backend)
    phase = {p.name: p for p in s.phases}
    assert r.at("hand.winner", 80) == "grab"  # empty: GRAB opens
    sq = phase["squeeze"]
    assert r.at("hand", sq.start + 100) == "stay"
    assert r.at("hand.winner", sq.start + 100) == "crush+grab"  # CRUSH's open wire on GRAB's close: dominant first
    assert r.at("hand.winner", phase["excess"].start + 20) == "excess"


def test_snail_winners(backend):
    r, _ = run_stimulus(compile_path(CIRCUITS / "snail.hb"), CIRCUITS / "stimuli" / "snail-shore.toml", backend)
    seen = set(r.series("crawl.winner"))
    assert {"up", "dark", "bright", "darker", "stop"} <= seen


def test_every_kind_and_a_split_bundle(backend):
    c = compile_path(KINDS)
    ins = piecewise(40, {0: {"a": 0, "b": 0, "n": 0}, 5: {"b": 1}, 10: {"a": 1}, 20: {"b": 0}, 25: {"a": 0},
                         30: {"n": 25}})
    r = run(c, ins, backend)
    assert r.at("lamp.winner", 0) == "glow"
    assert r.at("lamp.winner", 5) == "glow+dim"  # augment: every active input, in port order
    assert r.at("lamp.winner", 11) == "flash+glow+dim"  # `packets once`: one tick
    assert (r.at("lamp", 20), r.at("lamp.winner", 20)) == ("0", "glow")  # andnot: the input's, blocker cleared it
    assert r.at("grip.winner", 0) == "hold"
    assert r.at("grip.winner", 5) == "hold+pinch"  # split bundle: first wire's driver first
    assert r.at("grip.winner", 10) == "shut+pinch"
    assert r.at("grip.winner", 20) == "shut+hold"
    assert r.at("turn.winner", 0) == ""  # no packet: the idle command, no winner
    assert r.at("turn.winner", 31) == "veer[2]"
    assert r.series("flag.winner") == [""] * 40  # inhibit: LO is always blocked, the latch holds 0


def test_one_module_on_both_wires_is_one_winner(backend):
    c = compile_text("""circuit taps
type F = twowire { open, close }
sensor a : bit
actuator grip : F idle none
module both -> grip {
  when a
  output stay
}
grip.open <- both.open
grip.close <- both.close
""")
    labels = Tables(c).actuators["grip"]
    assert labels.count("both") > 1  # reached at several codes ...
    r = run(c, piecewise(6, {0: {"a": 0}, 2: {"a": 1}}), backend)
    assert r.series("grip.winner") == ["", "", "both", "both", "both", "both"]
    assert {r.raw("grip.winner", t) for t in range(2, 6)} == {labels.index("both")}  # ... computed as the first


def test_winner_expires_with_the_command(backend):
    c = compile_text("""circuit ex
clock 10 Hz
type D = enum { none, go }
sensor a : bit
actuator m : D idle last expire 300 ms
module p -> m {
  when a
  output go
}
""")
    r = run(c, piecewise(8, {0: {"a": 1}, 2: {"a": 0}}), backend)
    assert r.series("m") == ["go"] * 8  # idle last: the latch keeps the command ...
    assert r.series("m.winner") == ["p"] * 4 + [""] * 4  # ... but no module has sent it within 300 ms
