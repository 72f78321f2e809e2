"""Circuits the checker once accepted and the compiler then crashed on."""
from __future__ import annotations

from pathlib import Path

from helpers import compile_text, piecewise, run

HERE = Path(__file__).parent / "typecheck"

# `-x` checks its operand twice (to fold a negative constant first); an actuator read
# (`prev(act6)`) was resolved on the first visit and came back as an error type with no
# diagnostic on the second, so act6's driver was never built and lower() asserted.
NEG_OF_ACTUATOR = """circuit neg
clock 10 Hz
sensor P : bit @ 10 Hz
const K1 : u1 = 0
actuator act6 : u12 idle 4095 expire 500 ms
module main -> act6 {
  when P
  output (-(if P then K1 else prev(act6)))
}
"""


def test_a_negated_actuator_read_checks_and_runs(backend):
    c = compile_text(NEG_OF_ACTUATOR, "neg.hb")
    r = run(c, piecewise(6, {0: {"P": 1}, 3: {"P": 0}}), backend)
    assert r.rows == run(c, piecewise(6, {0: {"P": 1}, 3: {"P": 0}}), "ref").rows
    assert r.at("act6", 0) == "0"  # -(K1) = 0 on the first tick


def test_the_campaigns_circuit_compiles(capsys, tmp_path):
    """The random circuit the differential campaign found (2026-12-16)."""
    from herbertc.cli import main
    src = HERE / "actuator_read_checked_twice.hb"
    assert main(["check", str(src)]) == 0
    assert main(["compile", str(src), "--backend", "py", "-o", str(tmp_path / "rnd.py")]) == 0
    assert "internal error" not in capsys.readouterr().err
