"""Language features end to end, on every backend: imports, arrays (space tables),
integer semantics, bit-vector builtins, edges and held(), packet rates."""
from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings, strategies as st

from herbertc.driver import compile_file
from helpers import compile_text, piecewise, run

HEAD = "circuit t\nclock 100 Hz\ntype Turn = enum { left, right, hold }\nactuator rotate : Turn idle hold\n"


def test_imports_are_flat_transitive_and_read_once(tmp_path: Path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "sensors.hb").write_text("sensor beam : bit\n")
    (tmp_path / "lib" / "a.hb").write_text('import "sensors.hb"\nsignal a = beam\n')
    (tmp_path / "lib" / "b.hb").write_text('import "sensors.hb"\nsignal b = not beam\n')
    (tmp_path / "top.hb").write_text('import "lib/a.hb"\nimport "lib/b.hb"\n' + HEAD +
                                     "module m -> rotate { when a and not b output left }\n")
    res = compile_file(str(tmp_path / "top.hb"))
    assert res.ok, res.diags.render()
    assert set(res.circuit.sensors) == {"beam"}  # the diamond import is read once
    assert res.circuit.name == "t"


def test_array_of_modules_is_a_circuit(backend):
    src = HEAD + """sensor free : bits[8]
module agent[i in 0..7] -> rotate {
  when free[i]
  output if i < 4 then left else right
}
rotate <- agent[3, 4, 2, 5, 1, 6, 0, 7]
"""
    c = compile_text(src)
    assert len(c.modules) == 8 and "agent[5]" in c.modules
    r = run(c, [{"free": v} for v in (0b0000_0001, 0b1000_0000, 0b1000_0001, 0b0010_0100, 0)], backend)
    assert [r.at("rotate", t) for t in range(5)] == ["left", "right", "left", "left", "hold"]
    assert r.raw("agent[2]", 3) is not None and r.raw("agent[5]", 3) is not None  # both active, 2 wins


def _rot(v: int, n: int, w: int = 16) -> int:
    n %= w
    return ((v << n) | (v >> (w - n))) & ((1 << w) - 1)


BITS = HEAD + """sensor v : bits[16]
sensor n : u4
signal g = grow(v)
signal e = erode(v)
signal rl = rotl(v, n)
signal rr = rotr(v, n)
signal sl = shl(v, n)
signal sr = shr(v, n)
signal c = count(v)
signal f = first(v)
signal an = any(v)
signal al = all(v)
signal x = v[n]
module m -> rotate { when an or al or x output left }
"""


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 0xFFFF), st.integers(0, 15)), min_size=1, max_size=8))
def test_bit_vector_builtins(vals):
    c = compile_text(BITS)
    for b in ("ref", "py"):
        r = run(c, [{"v": v, "n": n} for v, n in vals], b)
        for t, (v, n) in enumerate(vals):
            assert r.raw("g", t) == v | _rot(v, 1) | _rot(v, 15)
            assert r.raw("e", t) == v & _rot(v, 1) & _rot(v, 15)
            assert r.raw("rl", t) == _rot(v, n) and r.raw("rr", t) == _rot(v, -n)
            assert r.raw("sl", t) == (v << n) & 0xFFFF and r.raw("sr", t) == v >> n
            assert r.raw("c", t) == bin(v).count("1")
            assert r.raw("f", t) == (next(i for i in range(16) if v >> i & 1) if v else 16)
            assert r.raw("an", t) == int(v != 0) and r.raw("al", t) == int(v == 0xFFFF)
            assert r.raw("x", t) == (v >> n) & 1


ARITH = HEAD + """sensor a : s8
sensor b : s8
sensor u : u8
signal sum = a + b
signal prod = a * b
signal quo = a / b
signal rem = a % b
signal mixed = a + u
signal sh = a >> 2
signal wide : s16 = s16(a) * s16(b)
module m -> rotate { when sum > 0 and prod != 0 and mixed > 0 and quo + rem + sh + wide > 0 output left }
"""


def _wrap(x: int, w: int, signed: bool) -> int:
    x &= (1 << w) - 1
    return x - (1 << w) if signed and x >> (w - 1) else x


def _tdiv(a: int, b: int) -> int:
    if b == 0:
        return 0
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(-128, 127), st.integers(-128, 127), st.integers(0, 255)), min_size=1, max_size=8))
def test_integer_arithmetic_wraps_as_documented(vals):
    c = compile_text(ARITH)
    for backend in ("ref", "py"):
        r = run(c, [{"a": a, "b": b, "u": u} for a, b, u in vals], backend)
        for t, (a, b, u) in enumerate(vals):
            assert r.raw("sum", t) == _wrap(a + b, 8, True)
            assert r.raw("prod", t) == _wrap(a * b, 8, True)
            assert r.raw("quo", t) == _wrap(_tdiv(a, b), 8, True)
            assert r.raw("rem", t) == _wrap(a - b * _tdiv(a, b) if b else 0, 8, True)
            assert r.raw("mixed", t) == _wrap(a + u, 9, True)  # s8 + u8 -> s9
            assert r.raw("sh", t) == a >> 2
            assert r.raw("wide", t) == a * b


EDGES = HEAD + """sensor x : bit
signal up = rise(x)
signal down = fall(x)
signal steady = held(x, 50 ms)
monostable twist for 30 ms set when rise(x)
module m -> rotate {
  mode pulse for 40 ms set when x
  when mode
  output right
  packets every 20 ms phase 10 ms
}
"""


def test_edges_held_pulse_and_packet_phase(backend):
    c = compile_text(EDGES)
    r = run(c, piecewise(40, {0: {"x": 0}, 3: {"x": 1}, 20: {"x": 0}}), backend)
    assert [t for t in range(40) if r.raw("up", t)] == [3]
    assert [t for t in range(40) if r.raw("down", t)] == [20]
    assert [t for t in range(40) if r.raw("steady", t)] == list(range(7, 20))
    assert [t for t in range(40) if r.raw("twist", t)] == [4, 5, 6]
    # a pulse is not retriggerable: 4 ticks, then (x still high) it fires again
    assert [t for t in range(20) if r.raw("m.mode", t)] == [4, 5, 6, 7, 9, 10, 11, 12, 14, 15, 16, 17, 19]
    assert r.present("m") == [t for t in range(40) if r.raw("m.mode", t) and t % 2 == 1]


def test_negative_constants_fit_their_type(backend):
    src = HEAD + """sensor x : s8
const K : s8 = -5
signal lowest = x == -128
signal below = x < K
module m -> rotate { when lowest or below output left }
"""
    c = compile_text(src)
    r = run(c, [{"x": -128}, {"x": -6}, {"x": -5}, {"x": 127}], backend)
    assert [r.raw("lowest", t) for t in range(4)] == [1, 0, 0, 0]
    assert [r.raw("below", t) for t in range(4)] == [1, 1, 0, 0]
