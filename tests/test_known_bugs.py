"""Known bugs, each with its reproduction, marked xfail(strict): the day one is fixed the
test passes, strict xfail turns that into a failure, and the marker comes off."""
from __future__ import annotations

from pathlib import Path

import pytest

HERE = Path(__file__).parent / "known_bugs"


@pytest.mark.xfail(strict=True, reason="found by the differential campaign on 2026-12-16: main's output has an "
                                       "error type but no diagnostic, act6's chain is not built, lower() asserts")
def test_a_circuit_check_accepts_compiles_or_is_reported(capsys):
    from herbertc.cli import main
    src = HERE / "unreported_output_type_error.hb"
    rc_check = main(["check", str(src)])
    rc_compile = main(["compile", str(src), "--backend", "py", "-o", str(Path("/dev/null"))])
    err = capsys.readouterr().err
    assert "internal error" not in err
    assert rc_check == rc_compile  # accepted by both, or reported by both
