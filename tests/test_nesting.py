"""Expression nesting: `check` rejects what the backends cannot compile (E0005, passes/check_nesting.py),
and every backend compiles and runs the deepest nesting it accepts, for the operators that print
the most parentheses."""
from __future__ import annotations

import pytest
from helpers import compile_text, piecewise, run

from herbertc.driver import compile_file
from herbertc.passes.check_nesting import MAX_DEPTH

HEAD = """circuit deep
sensor x : s8
sensor k : bit
sensor v : bits[8]
actuator a : s8 idle last
actuator b : bit idle last
actuator c : u8 idle last
"""

# form: (actuator, innermost expression, one application around {}, AST levels it adds, the
# outermost wrapper and its levels)
FORMS = {
    "add": ("a", "x", "({} + 1)", 1, "{}", 0),
    "neg": ("a", "x", "-({})", 1, "{}", 0),
    "if": ("a", "x", "(if k then {} else x)", 1, "{}", 0),
    "div": ("a", "x", "({} / 3)", 1, "{}", 0),
    "shift": ("a", "x", "(({} << 1) >> 1)", 2, "{}", 0),
    "abs": ("a", "x", "s8(abs({}))", 2, "{}", 0),
    "min": ("a", "x", "min({}, x)", 1, "{}", 0),
    "not": ("b", "x > 0", "not ({})", 1, "{}", 0),
    "grow": ("c", "v", "grow({})", 1, "count({})", 1),
    "rot": ("c", "v", "rotl({}, 1)", 1, "count({})", 1),
}


def nested(form: str, depth: int) -> str:
    """A circuit whose form-expression nests exactly `depth` levels (rounded down to whole applications)."""
    act, e, wrap, per, outer, outer_levels = FORMS[form]
    if form == "not":
        depth -= 1  # the innermost `x > 0` is a level
    for _ in range((depth - outer_levels) // per):
        e = wrap.format(e)
    e = outer.format(e)
    others = {"a": "0", "b": "0", "c": "0"}
    return HEAD + "".join(f"module m_{t} -> {t} {{\n  output {e if t == act else others[t]}\n}}\n" for t in "abc")


@pytest.mark.parametrize("form", sorted(FORMS))
def test_the_deepest_accepted_nesting_runs_everywhere(form, backend):
    c = compile_text(nested(form, MAX_DEPTH))
    r = run(c, piecewise(4, {0: {"x": 3, "v": 5, "k": 1}, 2: {"x": -7, "v": 129, "k": 0}}), backend)
    assert len(r) == 4


@pytest.mark.parametrize("form", ["add", "not"])
def test_one_level_more_is_E0005(form, tmp_path):
    p = tmp_path / "deep.hb"
    p.write_text(nested(form, MAX_DEPTH + 1))
    res = compile_file(str(p))
    assert not res.ok
    assert [d.code for d in res.diags.items if d.severity == "error"] == ["E0005"]


@pytest.mark.parametrize("n", [2000, 30000])
def test_absurd_nesting_is_a_clean_error(n, tmp_path):
    """2000 nested `not` / `(x + 1)` once gave RecursionError on every backend; the parser
    itself must survive far deeper input."""
    for text in ("not " * n + "x > 0", "(" * n + "x" + " + 1)" * n):
        p = tmp_path / "deep.hb"
        p.write_text(HEAD.replace("actuator c : bits[8] idle last\n", "")
                     + f"module m -> b {{\n  output {text}\n}}\nmodule n -> a {{\n  output 0\n}}\n")
        res = compile_file(str(p))
        assert [d.code for d in res.diags.items if d.severity == "error"] == ["E0005"], res.diags.render()
