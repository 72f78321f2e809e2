"""Every mistake in tests/bad/ prints its golden diagnostic (and the right exit code).

Regenerate the goldens (then review the diff like code):
    HERBERTC_REGEN=1 python -m pytest tests/test_bad.py
"""
from __future__ import annotations

import contextlib
import io
import os
from pathlib import Path

import pytest

from herbertc.cli import main
from herbertc.diagnostics import CODES

ROOT = Path(__file__).resolve().parents[1]
BAD = sorted((ROOT / "tests" / "bad").glob("*.hb"))


def check_output(rel: str) -> str:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main(["check", rel])
    return f"exit {rc}\n{err.getvalue()}"


def test_at_least_25_distinct_mistakes():
    assert len(BAD) >= 25


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_golden_diagnostic(path: Path, monkeypatch):
    monkeypatch.chdir(ROOT)
    got = check_output(str(path.relative_to(ROOT)))
    golden = path.with_suffix(".out")
    if os.environ.get("HERBERTC_REGEN"):
        golden.write_text(got)
    assert golden.exists(), f"no golden for {path.name}; run HERBERTC_REGEN=1 pytest {__file__}"
    assert got == golden.read_text()
    assert "Traceback" not in got
    first = got.splitlines()[1]
    assert ": error[" in first or ": warning[" in first  # file:line:col: severity[CODE]


def test_codes_documented():
    doc = (ROOT / "docs" / "diagnostics.md").read_text()
    for code in CODES:
        assert f"`{code}`" in doc, f"{code} missing from docs/diagnostics.md"


def test_goldens_cover_many_codes():
    seen = set()
    for p in BAD:
        out = p.with_suffix(".out")
        if out.exists():
            seen |= {line.split("[", 1)[1].split("]", 1)[0] for line in out.read_text().splitlines() if "error[" in line or "warning[" in line}
    assert len(seen) >= 25, sorted(seen)
