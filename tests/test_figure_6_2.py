"""Figure 6-2 / §6.4: a two-wire command is valid only if at least one wire is high, and
a suppressor disables its inferior only while the dominant input is valid.  The node
`turn <- l2 > l1` must equal, wire by wire and tick by tick, TR 1151's gate network
`augment(l2.x, andnot(l1.x, l2.y))` for each wire x (y the other wire), over all 16
pairs of commands, on every backend."""
from __future__ import annotations

import itertools

import pytest

from helpers import c_backend_available, compile_text, run

BACKENDS = ["ref", "py", pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                                    reason=str(c_backend_available())))]
CODES = ["none", "right", "left", "stay"]  # 00, 01, 10, 11 (first-declared wire high)

SRC = """
circuit fig62
type Turn = twowire { left, right }
sensor c1 : u8
sensor c2 : u8
actuator turn : Turn idle none
actuator gate : Turn idle none
module l1 -> turn, gate {
  output turn = if c1 == 0 then none else if c1 == 1 then right else if c1 == 2 then left else stay
  output gate = if c1 == 0 then none else if c1 == 1 then right else if c1 == 2 then left else stay
}
module l2 -> turn, gate {
  output turn = if c2 == 0 then none else if c2 == 1 then right else if c2 == 2 then left else stay
  output gate = if c2 == 0 then none else if c2 == 1 then right else if c2 == 2 then left else stay
}
turn <- l2 > l1
gate.left <- augment(l2.left, andnot(l1.left, l2.right))
gate.right <- augment(l2.right, andnot(l1.right, l2.left))
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_suppressor_equals_the_gate_network_on_all_16_pairs(backend):
    c = compile_text(SRC, "fig62")
    pairs = list(itertools.product(range(4), range(4)))
    # each pair on its own, then every ordered pair of pairs back to back (the hold timers)
    seq = pairs + [p for a, b in itertools.product(pairs, pairs) for p in (a, b)]
    r = run(c, [{"c1": a, "c2": b} for a, b in seq], backend)
    for t, (a, b) in enumerate(seq):
        want = CODES[b] if b != 0 else CODES[a]  # the dominant's command when valid, else the inferior's
        assert r.at("gate", t) == want, (t, CODES[a], CODES[b])
        assert r.at("turn", t) == want, (t, CODES[a], CODES[b])
    assert r.at("turn", pairs.index((1, 0))) == "right"  # l2 none, l1 right: right (was none before the fix)


@pytest.mark.parametrize("backend", BACKENDS)
def test_an_invalid_dominant_packet_ends_the_suppression_at_once(backend):
    """With a hold, the dominant stays active after a valid packet, but a `none` packet
    (received, not valid) lets the inferior through on the tick it arrives."""
    src = SRC.replace("turn <- l2 > l1", "turn <- l2 > l1 hold 50 ms").replace(
        "module l2 -> turn, gate {", "module l2 -> turn, gate {\n  when c2 != 9")
    c = compile_text(src, "fig62h")
    seq = [(1, 2)] * 3 + [(1, 9)] * 2 + [(1, 2)] + [(1, 0)] * 2
    r = run(c, [{"c1": a, "c2": b} for a, b in seq], backend)
    assert [r.at("turn", t) for t in range(len(seq))] == [
        "left", "left", "left",  # l2's left
        "none", "none",          # l2 silent but active (hold 5 ticks): l1 suppressed, the actuator idles
        "left", "right", "right"]  # l2 sends none: not valid, l1's right passes at once
    assert r.at("turn.S_l2", 3) is None and r.at("turn.S_l2", 6) == "right"
