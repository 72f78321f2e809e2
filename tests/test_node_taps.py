"""Node taps (`rotate@flip`, issue 10 item 4): a predicate reads the packet leaving an
arbitration node, tick by tick, on every backend (docs/semantics.md, "Node taps")."""
from __future__ import annotations

import pytest

from helpers import c_backend_available, compile_text, run

from herbertc.diagram.model import build
from herbertc.fmt import format_text

BACKENDS = ["ref", "py", pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                                    reason=str(c_backend_available())))]

SRC = """
circuit taps
clock 10 Hz
type Dir = enum { stay, left, right }
sensor a : bit
sensor b : bit
actuator rotate : Dir idle stay
actuator seen : Dir idle stay
actuator busy : bit idle 0
actuator calm : bit idle 0
level Low {
  module low -> rotate { output left }
  module flip -> rotate { when a  output right }
}
module top -> rotate { when b and prev(rotate@top) != stay  output stay }
rotate <- top > flip > low hold 300 ms
module mirror -> seen { output rotate@flip }
module watch -> busy { output held(rotate@flip == right, 200 ms) }
module quiet -> calm { output rotate@Low == stay }
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_node_tap_reads_the_packet_leaving_the_node(backend):
    c = compile_text(SRC, "taps")
    a = [0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0]
    b = [0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0]
    r = run(c, [{"a": x, "b": y} for x, y in zip(a, b)], backend)
    # flip's node (hold 3 ticks): flip's packet while a; for 2 ticks after a falls it
    # suppresses low and sends nothing (the tap reads 0 = stay); then low's packet.
    flip_node = ["left", "right", "right", "stay", "stay", "left", "left", "right", "right", "stay", "stay", "left"]
    assert r.series("seen") == flip_node  # mirror copies rotate@flip this tick
    assert r.series("calm") == [str(int(v == "stay")) for v in flip_node]  # rotate@Low: Low's highest node, flip's
    assert r.series("busy") == ["0", "0", "1", "0", "0", "0", "0", "0", "1", "0", "0", "0"]  # held 2 ticks
    # top reads its own node through prev(): last tick's packet leaving top's node (0 at reset, and on a
    # tick without one); tick 7: last tick's was left -> top fires; tick 8: last tick's was top's stay ->
    # top is silent but its node holds (no packet leaves: the tap reads stay); tick 9: stay again
    assert r.series("top") == [None] * 7 + ["stay"] + [None] * 4
    assert r.series("rotate.S_top") == ["left", "right", "right", None, None, "left", "left", "stay", None, None, None, "left"]


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_tap_on_one_wire_chain(backend):
    src = """
circuit wires
type Turn = twowire { left, right }
sensor a : bit
sensor b : bit
actuator turn : Turn idle none
actuator lamp : bit idle 0
module l1 -> turn { when a output left }
module l2 -> turn { when b output right }
turn.left <- suppress(l2.left, l1.left)
turn.right <- suppress(l2.right, l1.right)
module watch -> lamp { output turn.left@l2 }
"""
    c = compile_text(src, "wires")
    ins = [{"a": 0, "b": 0}, {"a": 1, "b": 0}, {"a": 1, "b": 1}, {"a": 0, "b": 1}, {"a": 1, "b": 0}]
    # the left wire leaving l2's node: l2's left wire (0: it turns right) while b, else l1's (1 while a)
    assert run(c, ins, backend).series("lamp") == ["0", "1", "0", "0", "1"]


def test_fmt_writes_a_tap_without_spaces():
    out = format_text(SRC.replace("sensor a : bit", "sensor a : bit @ 10 Hz").replace("rotate@flip }", "rotate @ flip }"))
    assert "output rotate@flip" in out and "sensor a : bit @ 10 Hz" in out


def test_the_diagram_draws_a_tap_edge_labelled_as_written():
    c = compile_text(SRC, "taps")
    m = build(c)
    taps = {(e.src, e.dst): e.attrs for e in m.edges.values() if e.attrs.get("style") == "dashed"}
    assert taps[("node:rotate.S_flip", "module:mirror")]["label"] == "rotate@flip"
    assert taps[("node:rotate.S_flip", "module:quiet")]["label"] == "rotate@Low"
    assert taps[("node:rotate.S_top", "module:top")]["constraint"] == "false"


def test_semdiff_reports_a_moved_tap(tmp_path, capsys):
    from herbertc.cli import main
    old, new = tmp_path / "old.hb", tmp_path / "new.hb"
    old.write_text(SRC)
    new.write_text(SRC.replace("output rotate@flip }", "output rotate@top }"))
    assert main(["diff", str(old), str(new)]) == 1
    assert "~ module mirror: output rotate@flip → rotate@top" in capsys.readouterr().out
