"""Reading wires (TR 1151's taps, TUCK §3.5, POINT): a predicate reads the command on an
actuator's wire, or one wire of a two-wire bundle, with rise/fall/held over it; on
every backend.  Reading, without a delay, a wire the module drives is E0501
(tests/bad/84-reads-its-own-wire.hb)."""
from __future__ import annotations

import pytest

from helpers import c_backend_available, compile_text, run

BACKENDS = ["ref", "py", pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                                    reason=str(c_backend_available())))]

TUCK = """
circuit tap
type Drive = enum { forward, back, hold }
type Dir = enum { up, down, stop }
type Fingers = twowire { open, close }
sensor go : bit
sensor beam : bit
actuator translate : Drive idle hold
actuator arm : Dir idle stop
actuator hand : Fingers idle none
actuator lamp : bit idle 0
module trek -> translate { when go output forward }
# TUCK: the base has been moving for a while: raise the arm
module tuck -> arm { when held(translate != Drive.hold, 50 ms) output up }
module grab -> hand { output if beam then close else open }
# one wire of another level's bundle, and an edge of it
module show -> lamp { output hand.open and not rise(hand == close) }
# a module may read its own wire through a delay: the mode memory is a register
module echo -> translate {
  mode retrig for 30 ms set when translate == forward
  when mode and not go
  output back
}
translate <- echo > trek
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_predicates_read_actuator_wires(backend):
    c = compile_text(TUCK, "tap")
    go = [0] * 3 + [1] * 9 + [0] * 8
    beam = [0] * 5 + [1] * 5 + [0] * 10
    r = run(c, [{"go": g, "beam": b} for g, b in zip(go, beam)], backend)
    assert r.series("translate")[:12] == ["hold"] * 3 + ["forward"] * 9
    assert r.series("translate")[12:16] == ["back", "back", "back", "hold"]  # echo: 3 ticks after the last forward
    assert r.present("tuck") == list(range(7, 15))  # not hold on 5 ticks running (3..7), until echo ends
    assert r.series("echo.mode")[3:5] == ["0", "1"]  # set the tick after translate read forward
    assert r.present("show") == list(range(20))
    assert r.series("show") == ["1"] * 5 + ["0"] * 5 + ["1"] * 10  # hand.open: the open wire of hand


PREV = """
circuit prevtap
sensor x : u8
actuator a : u8 idle 0
signal cnt : u8 = prev(cnt) + 1
# prev() of the module's own wire is a register read, not a cycle
module m -> a { when prev(a) == 0  output x + prev(prev(a)) }
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_prev_of_a_modules_own_wire_is_a_register(backend):
    c = compile_text(PREV, "prevtap")
    xs = [5, 5, 5, 7, 7, 7, 0, 0]
    r = run(c, [{"x": v} for v in xs], backend)
    assert r.series("cnt") == [str(k) for k in range(1, 9)]  # a signal counting through its own prev
    # m fires when a was 0 last tick: on even ticks, sending x + a of two ticks before
    assert r.series("a") == ["5", "0", "10", "0", "17", "0", "17", "0"]


def test_reading_own_wire_without_prev_is_still_a_cycle():
    with pytest.raises(AssertionError, match="E0501"):
        compile_text(PREV.replace("when prev(a) == 0", "when a == 0"), "prevtap")
