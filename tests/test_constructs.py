"""New constructs of issue 10 on every backend: prev(x) of every type, bits[N] params, updated(sensor), constant tables."""
from __future__ import annotations

import pytest

from helpers import c_backend_available, compile_text, run

BACKENDS = ["ref", "py", pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                                    reason=str(c_backend_available())))]

SRC = """
circuit prevs
type Turn = enum { left, right, hold }
sensor f : s8
sensor v : bits[4]
sensor w : u32
actuator rotate : Turn idle hold
actuator big : u32 idle 0
signal pf = prev(f)
signal pv = prev(v)
signal pw = prev(w)
signal turned = prev(rotate) != rotate
module steer -> rotate { output if f < 0 then left else if f > 0 then right else hold }
module copy -> big { output pw }
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_prev_of_every_type(backend):
    c = compile_text(SRC, "prevs")
    fs = [-128, 5, 0, 127, -1]
    vs = [0b1010, 0b0001, 0b1111, 0, 0b1000]
    ws = [4294967295, 7, 0, 123456789, 1]
    r = run(c, [{"f": a, "v": b, "w": x} for a, b, x in zip(fs, vs, ws)], backend)
    assert r.series("pf") == ["0", "-128", "5", "0", "127"]
    assert r.series("pv") == ["0000", "1010", "0001", "1111", "0000"]
    assert r.series("pw") == ["0", "4294967295", "7", "0", "123456789"]
    assert r.series("rotate") == ["left", "right", "hold", "right", "left"]
    assert r.series("turned") == ["0", "1", "1", "1", "1"]  # prev(rotate) is 0 (left) at reset


@pytest.mark.parametrize("backend", BACKENDS)
def test_bits_params(backend):
    from helpers import compile_path  # noqa: F401  (compile_text with params below)
    src = """
circuit bp
sensor ring : bits[16]
param front : bits[16] = 0xe007
actuator lamp : bit idle 0
module m -> lamp { output (ring & front) != 0 }
"""
    c = compile_text(src, "bp")
    assert c.params["front"].default == 0xE007
    ins = [{"ring": 1 << 3}, {"ring": 1 << 1}, {"ring": 1 << 14}]
    assert run(c, ins, backend).series("lamp") == ["0", "1", "1"]
    c2 = compile_text(src, "bp", params={"front": "0x0008"})
    assert run(c2, ins, backend, params=c2.param_values).series("lamp") == ["1", "0", "0"]


@pytest.mark.parametrize("backend", BACKENDS)
def test_updated_is_true_on_the_ticks_a_sample_arrives(backend):
    src = """
circuit upd
clock 10 Hz
sensor scan : bits[4] @ 2.5 Hz
sensor now : bit
actuator lamp : bit idle 0
actuator other : bit idle 0
module align -> lamp { when updated(scan) output scan[0] }
module always -> other { output updated(now) }
"""
    c = compile_text(src, "upd")
    r = run(c, [{"scan": t % 2, "now": 0} for t in range(9)], backend)
    assert r.present("align") == [0, 4, 8]  # 2.5 Hz at 10 Hz: every fourth tick, tick 0 first
    assert r.series("other") == ["1"] * 9  # a sensor without a rate is sampled every tick


@pytest.mark.parametrize("backend", BACKENDS)
def test_constant_tables_indexed_by_an_array_index(backend):
    src = """
circuit tab
sensor ring : bits[4]
sensor range : u8
const NEAR = [3, 5, 8, 13]
const GAIN : s8 = [-2, -1, 1, 2]
type Turn = enum { left, right, hold }
actuator rotate : Turn idle hold
actuator speed : s8 idle 0
module veer[i in 0..3] -> rotate {
  when ring[i] and range < NEAR[i]
  output if i < 2 then right else left
}
module pace -> speed { output GAIN[0] * 3 }
rotate <- veer[0..3]
"""
    c = compile_text(src, "tab")
    assert c.consts["NEAR"].value == (3, 5, 8, 13)
    ins = [{"ring": 0b0001, "range": 2}, {"ring": 0b0100, "range": 9}, {"ring": 0b0100, "range": 7},
           {"ring": 0b1000, "range": 12}, {"ring": 0b1000, "range": 13}]
    r = run(c, ins, backend)
    assert r.series("rotate") == ["right", "hold", "left", "left", "hold"]
    assert r.series("speed") == ["-6"] * 5


@pytest.mark.parametrize("backend", BACKENDS)
def test_arrays_of_signals_and_monostables(backend):
    src = """
circuit arr
sensor ir : bits[4]
sensor k : u8
signal near[i in 0..3] = ir[i] and k < 10
monostable recent[i in 0..3] for 30 ms set when near[i]   # QUENCH's memories, one per sensor
type Turn = enum { left, right, hold }
actuator rotate : Turn idle hold
module quench[i in 0..3] -> rotate {
  when recent[i] and not near[i]
  output if i < 2 then right else left
}
rotate <- quench[0..3]
"""
    c = compile_text(src, "arr")
    assert [s for s in c.signals] == ["near[0]", "near[1]", "near[2]", "near[3]"]
    assert sorted(c.monostables) == ["recent[0]", "recent[1]", "recent[2]", "recent[3]"]
    ir = [0b0001] * 2 + [0] * 4 + [0b1000] + [0] * 5
    r = run(c, [{"ir": v, "k": 3} for v in ir], backend)
    assert r.series("recent[0]")[:6] == ["0", "1", "1", "1", "1", "0"]
    assert r.series("rotate") == ["hold"] * 2 + ["right"] * 3 + ["hold"] * 2 + ["left"] * 3 + ["hold"] * 2


@pytest.mark.parametrize("backend", BACKENDS)
def test_2d_module_arrays_arbitrated_as_a_whole(backend):
    src = """
circuit grid
sensor pix : bits[6]
type Turn = enum { left, right, hold }
actuator rotate : Turn idle hold
module approach[i in 0..2, j in 0..1] -> rotate {   # figure 4-13: one agent per pixel
  when pix[j * 3 + i]
  output if i == 0 then left else if i == 2 then right else hold
}
rotate <- approach   # all six, row-major: approach[0][0] > approach[0][1] > approach[1][0] > ...
"""
    c = compile_text(src, "grid")
    assert list(c.modules) == [f"approach[{i}][{j}]" for i in range(3) for j in range(2)]
    from herbertc.semdiff import priority
    assert priority(c.actuators["rotate"].driver) == list(c.modules)
    ins = [{"pix": 0b000001}, {"pix": 0b000100}, {"pix": 0b100000}, {"pix": 0b100001}, {"pix": 0}]
    r = run(c, ins, backend)
    assert r.series("rotate") == ["left", "right", "right", "left", "hold"]
    assert r.present("approach[2][1]") == [2, 3]
