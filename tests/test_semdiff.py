"""`herbertc diff`: one pair per kind of change, formatting-only changes (exit 0),
REV:path with imports, the diff diagram, and the git textconv in a scratch repository."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from herbertc.cli import main
from herbertc.diagram import have_dot
from herbertc.semdiff import TEXTCONV_HEADER

ROOT = Path(__file__).resolve().parent.parent
HAND = (ROOT / "tests" / "golden" / "samples" / "hand_fig36.hb").read_text()  # frozen: circuits/hand.hb gets tuned
KINDS = (ROOT / "tests" / "golden" / "samples" / "kinds.hb").read_text()
MISC = (ROOT / "tests" / "golden" / "samples" / "misc.hb").read_text()


def _diff(tmp_path: Path, old: str, new: str, capsys, *extra: str) -> tuple[int, str]:
    a, b = tmp_path / "old.hb", tmp_path / "new.hb"
    a.write_text(old)
    b.write_text(new)
    capsys.readouterr()
    rc = main(["diff", str(a), str(b), *extra])
    return rc, capsys.readouterr().out


def _edit(text: str, *pairs: tuple[str, str]) -> str:
    for old, new in pairs:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


CASES = {  # name: (base, edits, lines expected in the summary)
    "param": (HAND, [("param hold = 1 s", "param hold = 1.5 s")], ["~ module deposit: param hold 1 s → 1.5 s"]),
    "applicability": (HAND, [("when wrist or tip or mode", "when (wrist or mode)")],
                      ["~ module deposit: when wrist or tip or mode → wrist or mode"]),
    "transfer": (HAND, [("output if beam then close else open", "output if beam and not wrist then close else open")],
                 ["~ module grab: output if beam then close else open → if beam and not wrist then close else open"]),
    "mode": (HAND, [("mode retrig for hold set when abs_force_hi", "mode pulse for hold set when abs_force_hi")],
             ["~ module excess: mode retrig for hold set when abs_force_hi → pulse for hold set when abs_force_hi"]),
    "module-added": (HAND, [("level Cradle {", "level Cradle {\n  module calm -> hand.close {\n    when beam\n    output 1\n  }"),
                            ("> spread >", "> spread > calm >")],
                     ["+ module calm (level Cradle -> hand.close)", "+ node hand.P_calm",
                      "~ actuator hand: priority changed: excess > crush > spread > deposit > grab > claw → "
                      "excess > crush > spread > calm > deposit > grab > claw"]),
    "module-removed": (HAND, [("  module claw -> hand {\n    output stay\n  }\n", ""), (" > claw hold", " hold")],
                       ["- module claw (level Grip -> hand)", "- node hand.S_grab", "~ level Grip: modules"]),
    "priority": (HAND, [("> deposit > grab >", "> grab > deposit >")],
                 ["~ actuator hand: priority changed: excess > crush > spread > deposit > grab > claw → "
                  "excess > crush > spread > grab > deposit > claw"]),
    "node-kind": (KINDS, [("flag <- inhibit(hi, lo, hold 50 ms)", "flag <- suppress(hi, lo, hold 50 ms)")],
                  ["- node flag.I_hi (inhibit of dominant hi, inferior lo)",
                   "+ node flag.S_hi (suppress of dominant hi, inferior lo)",
                   "~ actuator flag: arbitration I(hi, lo; hold 5) → S(hi, lo; hold 5)"]),
    "node-hold": (HAND, [("claw hold 120 ms", "claw hold 200 ms")], ["~ node hand.S_grab: hold 120 ms → 200 ms"]),
    "signal-changed": (HAND, [("signal force_hi = force > LO", "signal force_hi = force >= LO")],
                       ["~ signal force_hi: = force > LO → force >= LO"]),
    "signal-added": (HAND, [("signal tip = any(tips)", "signal tip = any(tips)\nsignal twist = wrist and beam")],
                     ["+ signal twist (bit)"]),
    "sensor-changed": (HAND, [("sensor force : s8 @ 14.3 Hz", "sensor force : s8 @ 20 Hz")],
                       ["~ sensor force: rate 14.3 Hz → 20 Hz"]),
    "sensor-added": (HAND, [("sensor force :", "sensor torque : bit\nsensor force :")], ["+ sensor torque (bit)"]),
    "const": (HAND, [("const HI = 96", "const HI = 100")], ["~ const HI: value 96 → 100"]),
    "level-added": (HAND, [("level Cradle {", "level Guard {\n  module calm -> hand.close {\n    output 1\n  }\n}\n\nlevel Cradle {"),
                           ("> spread >", "> spread > calm >")],
                    ["+ level Guard (calm; inserted into hand (spread > calm > deposit))"]),
    "level-removed": (KINDS, [("level Top {", ""), ("  module lo -> flag {\n    output 0\n  }\n}", "  module lo -> flag {\n    output 0\n  }")],
                      ["- level Top (flash, block, shut, pinch, hold, hi, lo)", "~ module hi: level Top → (none)"]),
    "actuator": (HAND, [("expire 150 ms", "expire 200 ms")], ["~ actuator hand: expire 150 ms → 200 ms"]),
    "clock": (HAND, [("clock 100 Hz", "clock 50 Hz")], ["~ circuit: clock 100 Hz → 50 Hz"]),
    "monostable": (KINDS, [("refractory 1 s", "refractory 2 s")],
                   ["~ monostable startle: spec retrig for gate set when a and b clear when not a refractory 1 s → "
                    "retrig for gate set when a and b clear when not a refractory 2 s"]),
    "global-param": (KINDS, [("param gate = 200 ms", "param gate = 250 ms")], ["~ param gate: value 200 ms → 250 ms"]),
    "let": (MISC, [("let side : bit = pose.y > 0", "let side : bit = pose.y >= 0")],
            ["~ module avoid: let side pose.y > 0 → pose.y >= 0"]),
    "one-of-two-outputs": (MISC, [("output horn = 1", "output horn = 0")], ["~ module avoid: output horn 1 → 0"]),
    "packets": (KINDS, [("packets every 100 ms phase 10 ms", "packets every 200 ms phase 10 ms")],
                ["~ module veer[0]: packets every 100 ms phase 10 ms → every 200 ms phase 10 ms"]),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_each_kind_of_change(name: str, tmp_path: Path, capsys) -> None:
    base, edits, want = CASES[name]
    rc, out = _diff(tmp_path, base, _edit(base, *edits), capsys)
    assert rc == 1, out
    for line in want:
        assert any(ln.strip().startswith(line) for ln in out.splitlines()), f"{line!r} not in\n{out}"


def test_a_reorder_is_one_change_not_one_per_rewired_node(tmp_path: Path, capsys) -> None:
    rc, out = _diff(tmp_path, HAND, _edit(HAND, ("> deposit > grab >", "> grab > deposit >")), capsys)
    assert rc == 1 and "1 semantic change\n" in out, out
    assert "nodes re-wired)" in out and "~ node " not in out, out
    # a node change the order does not explain is still listed
    rc, out = _diff(tmp_path, HAND, _edit(HAND, ("> deposit > grab >", "> grab > deposit >"),
                                          ("claw hold 120 ms", "claw hold 200 ms")), capsys)
    assert "~ node hand.S_grab: hold 120 ms → 200 ms" in out, out


SAME = {
    "layout": [("module grab -> hand {\n    output if beam then close else open\n  }",
                "module   grab->hand{output if(beam)then close else open}"),
               ("const LO = 24", "const LO=24\n\n\n")],
    "comments": [("# CLAW: stay", "# claw, the default: stay"), ("const HI = 96", "const HI = 96  # new comment")],
    "units": [("param hold = 1 s", "param hold = 1000 ms"), ("held(force_hi, 500 ms)", "held(force_hi, 0.5 s)")],
    "parentheses": [("signal abs_force_hi = force > HI or force < -HI", "signal abs_force_hi = (force > HI) or (force < (-HI))")],
    "declaration-order": [("const LO = 24\nconst HI = 96", "const HI = 96\nconst LO = 24")],
}


@pytest.mark.parametrize("name", sorted(SAME))
def test_meaning_preserving_change_exits_0(name: str, tmp_path: Path, capsys) -> None:
    rc, out = _diff(tmp_path, HAND, _edit(HAND, *SAME[name]), capsys)
    assert rc == 0, out
    assert "no semantic change" in out


def test_formatter_output_means_the_same(tmp_path: Path, capsys) -> None:
    from herbertc.fmt import format_text
    messy = HAND.replace("  ", "\t").replace(" = ", "=")
    rc, out = _diff(tmp_path, messy, format_text(messy), capsys)
    assert rc == 0, out


def test_usage_errors(tmp_path: Path, capsys) -> None:
    hand = str(ROOT / "tests" / "golden" / "samples" / "hand_fig36.hb")
    assert main(["diff", hand]) == 2
    assert main(["diff", hand, hand, hand]) == 2
    assert main(["diff", "--textconv", hand, hand]) == 2
    assert main(["diff", hand, hand, "-o", str(tmp_path / "x.txt")]) == 2


def test_circuit_that_does_not_compile_exits_2(tmp_path: Path, capsys) -> None:
    rc, _ = _diff(tmp_path, HAND, HAND.replace("output stay", "output stai"), capsys)
    assert rc == 2


def test_diff_diagram_colours(tmp_path: Path, capsys) -> None:
    new = _edit(HAND, *CASES["module-added"][1], ("param hold = 1 s", "param hold = 1.5 s"),
                ("  module claw -> hand {\n    output stay\n  }\n", ""), (" > claw hold", " hold"))
    rc, _ = _diff(tmp_path, HAND, new, capsys, "-o", str(tmp_path / "d.dot"))
    assert rc == 1
    lines = {ln.strip().split(" ", 1)[0]: ln for ln in (tmp_path / "d.dot").read_text().splitlines() if " -> " not in ln}
    assert "#1e8449" in lines['"module:calm"']  # added: green
    assert "#c0392b" in lines['"module:claw"'] and "dashed" in lines['"module:claw"']  # removed: red, ghosted
    assert "#b9770e" in lines['"module:deposit"']  # changed: amber
    assert "#" not in lines['"module:grab"']  # untouched


@pytest.mark.skipif(not have_dot(), reason="graphviz `dot` is not installed")
def test_diff_diagram_svg(tmp_path: Path, capsys) -> None:
    rc, _ = _diff(tmp_path, HAND, _edit(HAND, *CASES["priority"][1]), capsys, "-o", str(tmp_path / "d.svg"))
    assert rc == 1 and b"<svg" in (tmp_path / "d.svg").read_bytes()


# ------------------------------------------------------------------ git
def _git(repo: Path, *argv: str) -> str:
    env = dict(os.environ, GIT_AUTHOR_NAME="t", GIT_AUTHOR_EMAIL="t@t", GIT_COMMITTER_NAME="t",
               GIT_COMMITTER_EMAIL="t@t", GIT_CONFIG_NOSYSTEM="1", HOME=str(repo.parent))
    out = subprocess.run(["git", *argv], cwd=repo, capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    return out.stdout


needs_git = pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")


@pytest.fixture
def repo(tmp_path: Path) -> Path:
    r = tmp_path / "repo"
    (r / "c" / "lib").mkdir(parents=True)
    _git(r, "init", "-q")
    (r / "c" / "lib" / "thresholds.hb").write_text("const LO = 24\nconst HI = 96\n")
    (r / "c" / "hand.hb").write_text(HAND.replace("const LO = 24\nconst HI = 96\n", 'import "lib/thresholds.hb"\n'))
    _git(r, "add", ".")
    _git(r, "commit", "-qm", "hand")
    return r


@needs_git
def test_rev_path_materialises_imports(repo: Path, monkeypatch, capsys) -> None:
    (repo / "c" / "lib" / "thresholds.hb").write_text("const LO = 30\nconst HI = 96\n")
    monkeypatch.chdir(repo / "c")
    assert main(["diff", "HEAD:c/hand.hb", "hand.hb"]) == 1
    out = capsys.readouterr().out
    assert "~ const LO: value 24 → 30" in out and out.count("\n  ") == 1
    assert main(["diff", "HEAD:./hand.hb", "HEAD:c/hand.hb"]) == 0  # cwd-relative REV:./path
    assert main(["diff", "HEAD:c/nope.hb", "hand.hb"]) == 2


def _textconv_repo(repo: Path) -> None:
    (repo / ".gitattributes").write_text("*.hb diff=hb\n")
    _git(repo, "config", "diff.hb.textconv", f"{sys.executable} -m herbertc.cli diff --textconv")


@needs_git
def test_git_textconv_shows_semantic_lines(repo: Path) -> None:
    _textconv_repo(repo)
    hand = repo / "c" / "hand.hb"
    hand.write_text(hand.read_text().replace("param hold = 1 s", "param hold = 1.5 s"))
    out = _git(repo, "diff")
    minus = [ln for ln in out.splitlines() if ln.startswith("-") and not ln.startswith("---")]
    plus = [ln for ln in out.splitlines() if ln.startswith("+") and not ln.startswith("+++")]
    assert minus == ["-module deposit: param hold = 1 s"] and plus == ["+module deposit: param hold = 1.5 s"], out


@needs_git
def test_git_textconv_hides_layout_and_comment_changes(repo: Path) -> None:
    _textconv_repo(repo)
    hand = repo / "c" / "hand.hb"
    hand.write_text("# a new comment\n" + hand.read_text().replace("  output stay", "\toutput   stay # here"))
    assert _git(repo, "diff", "--stat").strip()  # the text did change...
    assert "@@" not in _git(repo, "diff")  # ...but not its meaning
    assert "@@" in _git(repo, "diff", "--no-textconv")


@needs_git
def test_textconv_of_a_broken_file_shows_its_text(tmp_path: Path, capsys) -> None:
    bad = tmp_path / "bad.hb"
    bad.write_text("module {\n")
    assert main(["diff", "--textconv", str(bad)]) == 0
    assert "module {" in capsys.readouterr().out


def test_textconv_outline(capsys) -> None:
    assert main(["diff", "--textconv", str(ROOT / "tests" / "golden" / "samples" / "hand_fig36.hb")]) == 0
    out = capsys.readouterr().out
    assert out.startswith(TEXTCONV_HEADER)
    for line in ("module deposit: param hold = 1 s", "module crush -> hand.open  (level Cradle)",
                 "hand <- excess > crush > spread > deposit > grab > claw hold 120 ms", "level Grip: claw, deposit, grab"):
        assert line + "\n" in out, line
