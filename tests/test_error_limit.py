"""The error limit (issue 16 item 2): `check` shows the first --max-errors errors by
position (default diagnostics.DEFAULT_MAX_ERRORS), says how many it left out, and stops
checking at the pass boundary where the limit is reached, so a huge broken file answers
after the pass that found its errors instead of rendering every one."""
from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

from herbertc.cli import main
from herbertc.diagnostics import DEFAULT_MAX_ERRORS, Diagnostics
from herbertc.errors import Exit
from herbertc.source import Span

HEAD = "circuit big\nclock 10 Hz\nsensor s0 : u8\ntype Cmd = enum { a, b, c }\nactuator act0 : Cmd idle a\n"


def broken(n: int) -> str:
    """n modules, each reading a sensor nobody declared (E0101 from resolve-names)."""
    mods = "".join(f"module m{i} -> act0 {{\n  when zz{i} > {i}\n  output b\n}}\n" for i in range(n))
    return HEAD + mods + "act0 <- " + " > ".join(f"m{i}" for i in range(n)) + "\n"


def check(path: Path, *flags: str) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main(["check", *flags, str(path)])
    return rc, err.getvalue()


def errors_in(text: str) -> list[str]:
    return re.findall(r"^\S+:(\d+):\d+: error\[(E\d+)\]", text, re.M)


def test_huge_broken_file_shows_the_first_errors_and_counts_the_rest(tmp_path):
    p = tmp_path / "broken.hb"
    p.write_text(broken(1000))
    rc, err = check(p)
    assert rc == Exit.INPUT
    shown = errors_in(err)
    assert len(shown) == DEFAULT_MAX_ERRORS
    lines = [int(line) for line, _ in shown]
    assert lines == sorted(lines) and lines[0] == 7  # the first ones by position
    assert f"herbertc: {1000 - DEFAULT_MAX_ERRORS} more errors not shown" in err
    assert "--max-errors" in err and "Traceback" not in err


@pytest.mark.parametrize("limit, shown", [("3", 3), ("0", 40), ("40", 40)])
def test_max_errors_flag(tmp_path, limit, shown):
    p = tmp_path / "broken.hb"
    p.write_text(broken(40))
    rc, err = check(p, "--max-errors", limit)
    assert rc == Exit.INPUT
    assert len(errors_in(err)) == shown
    assert ("more error" in err) == (shown < 40)


def test_checking_stops_at_the_pass_that_reached_the_limit(tmp_path):
    # expand-arrays finds the empty ranges; declare (the next pass, which runs after
    # expand-arrays' errors when there is no limit) the duplicate sensor.
    ranges = "".join(f"signal q{i}[i in 5..1] = 0\n" for i in range(3))
    p = tmp_path / "two.hb"
    p.write_text(HEAD + "sensor s0 : u8\n" + ranges + broken(1)[len(HEAD):])
    _, unlimited = check(p, "--max-errors", "0")
    assert sorted({code for _, code in errors_in(unlimited)}) == ["E0102", "E0108"]
    _, limited = check(p, "--max-errors", "2")
    assert [code for _, code in errors_in(limited)] == ["E0108"] * 2
    assert "1 more error not shown" in limited


def test_a_negative_limit_is_a_usage_error(tmp_path, capsys):
    p = tmp_path / "ok.hb"
    p.write_text(broken(1))
    assert main(["check", "--max-errors", "-2", str(p)]) == Exit.USAGE
    assert "--max-errors: -2 is negative" in capsys.readouterr().err


def test_warnings_are_not_counted_against_the_limit():
    d = Diagnostics(max_errors=1)
    span = Span("f.hb", 1, 1, 1, 2)
    d.warning("W0001", "unused", span)
    d.error("E0101", "one", span)
    d.error("E0101", "two", Span("f.hb", 2, 1, 2, 2))
    shown, left_out = d.shown()
    assert [x.message for x in shown] == ["one", "unused"] and left_out == 1
    assert d.limit_reached
