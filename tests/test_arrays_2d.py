"""Array bounds from named constants (`m[i in 0..W-1, j in 0..H-1]`, figure 4-13), reading
elements of 2-D arrays of signals and monostables, and constants defined from constants;
on every backend.  Bad bounds: tests/bad/89-array-bound-not-constant.hb."""
from __future__ import annotations

import pytest

from helpers import c_backend_available, compile_text, run

BACKENDS = ["ref", "py", pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                                    reason=str(c_backend_available())))]

GRID = """
circuit grid
clock 10 Hz
const W = 3
const H = W - 1
sensor pix : bits[8]
type Dir = enum { none, left, right }
actuator rotate : Dir idle none
signal s[i in 0..W-1, j in 0..H-1] = pix[j * 3 + i]
monostable seen[i in 0..W-1, j in 0..H-1] for 300 ms set when s[i][j]
module m[i in 0..W-1, j in 0..H-1] -> rotate { when seen[i][j] and not s[i][j]  output if i == 0 then left else right }
module n -> rotate { when s[2][1] output none }
rotate <- n > m
"""


def test_bounds_from_constants_expand_to_the_grid():
    c = compile_text(GRID, "grid")
    assert sorted(n for n in c.modules if n.startswith("m[")) == [f"m[{i}][{j}]" for i in range(3) for j in range(2)]
    assert "s[2][1]" in c.signals and "seen[0][1]" in c.monostables


@pytest.mark.parametrize("backend", BACKENDS)
def test_elements_of_2d_signal_and_monostable_arrays_are_read(backend):
    c = compile_text(GRID, "grid")
    pix = [0b1] * 3 + [0b100000] * 2 + [0] * 4 + [0b10] * 3
    r = run(c, [{"pix": p} for p in pix], backend)
    assert r.series("s[0][0]")[:4] == ["1", "1", "1", "0"]  # pix bit 0
    assert r.series("s[2][1]")[3:6] == ["1", "1", "0"]  # pix bit j * 3 + i = 5
    assert r.series("seen[2][1]")[3:9] == ["0", "1", "1", "1", "1", "0"]  # the tick after, 3 ticks past the last
    assert r.series("rotate.winner")[3:9] == ["n", "n", "m[0][0]", "m[2][1]", "m[2][1]", ""]
    assert r.series("rotate")[5:8] == ["left", "right", "right"]


@pytest.mark.parametrize("src, message", [
    (GRID.replace("0..W-1, j in 0..H-1] -> rotate", "0..Q, j in 0..H-1] -> rotate"), "array bound 'Q' is not a constant"),
    (GRID.replace("const H = W - 1", "const H = H + 1"), "array bound 'H' is defined in terms of itself"),
    (GRID.replace("when s[2][1] output", "when s[pix[0]][1] output"), "'s' is an array; its elements are named by a constant index"),
])
def test_bad_bounds_and_indices_are_diagnosed(src, message):
    with pytest.raises(AssertionError) as err:
        compile_text(src, "grid")
    assert "error[E0204]" in str(err.value) and message in str(err.value)


def test_a_constant_defined_from_another():
    c = compile_text("circuit k\nconst W = 3\nconst H = W * 2 - 1\nsensor x : u8\nactuator a : u8 idle 0\n"
                     "module m -> a { output x + H }\n", "k")
    assert c.consts["H"].value == 5
