"""`herbertc fmt`: circuits/ is formatted, idempotence, every comment kept, and (with
hypothesis) random re-layouts of real circuits and random small circuits format to the
same canonical text and compile to the same IR."""
from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from herbertc.cli import main
from herbertc.driver import compile_file
from herbertc.dump import dump_ir
from herbertc.fmt import FormatError, format_text, parse_with_comments
from helpers import campaign

ROOT = Path(__file__).resolve().parent.parent
CIRCUITS = sorted((ROOT / "circuits").glob("*.hb"))
SAMPLES = sorted((ROOT / "tests" / "golden" / "samples").glob("*.hb"))
ALL = CIRCUITS + SAMPLES
_HEALTH = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture, HealthCheck.large_base_example,
           HealthCheck.data_too_large]
HYP = settings(max_examples=25, deadline=None, suppress_health_check=_HEALTH)
# the shipped circuits are big (herbert.hb compiles every subsystem: ~1 s a layout): fewer
# layouts each in the regular run, more under --long
HYP_BIG = settings(max_examples=campaign(6, 40), deadline=None, suppress_health_check=_HEALTH)


def _comments(text: str) -> list[str]:
    """Comments, found without the formatter's lexer (strings masked first)."""
    text = re.sub(r'"[^"\n]*"', '""', text)
    return [m.group(0).rstrip() for m in re.finditer(r"#[^\n]*", text)]


_IR_OF: dict[str, str] = {}  # a shipped circuit's IR, compiled once (not per layout)


def _ir(text: str, tmp: Path, name: str = "c.hb") -> str:
    # a circuit's imports (its neighbours in circuits/, circuits/devices/) beside the copy
    shutil.copytree(ROOT / "circuits" / "devices", tmp / "devices", dirs_exist_ok=True)
    for other in (ROOT / "circuits").glob("*.hb"):
        if not (tmp / other.name).exists():
            shutil.copy(other, tmp / other.name)
    p = tmp / name
    p.write_text(text)
    res = compile_file(str(p))
    assert res.ok, res.diags.render() + text
    return dump_ir(res.circuit)


@pytest.mark.parametrize("src", ALL, ids=lambda p: p.stem)
def test_tree_is_formatted(src: Path) -> None:
    text = src.read_text()
    assert format_text(text) == text, f"run: herbertc fmt {src.relative_to(ROOT)}"


@pytest.mark.parametrize("src", ALL, ids=lambda p: p.stem)
def test_keeps_every_comment_in_order(src: Path) -> None:
    text = src.read_text()
    squashed = "\n".join(re.sub(r"^[ \t]+|(?<=\S)[ \t]{2,}(?=#)", "\t", ln) for ln in text.split("\n"))  # re-indent
    out = format_text(squashed)
    assert _comments(out) == _comments(text) and _comments(text)
    assert format_text(out) == out


def test_canonical_layout() -> None:
    messy = ("circuit  x   # trailing\nclock 10Hz\nsensor a:bit\nsensor b : bit@ 2 Hz\nactuator m : u8 idle 0\n"
             "module  k->m{when a  and(b or  not a)# c1\noutput 1}\nmodule e -> m {}\n"
             "m <- k >   # first\n  # second\n e hold 10ms\n\n\n\nsignal q = -( 1+2 )* 3\n")
    assert format_text(messy) == (
        "circuit x  # trailing\nclock 10 Hz\nsensor a : bit\nsensor b : bit @ 2 Hz\nactuator m : u8 idle 0\n"
        "module k -> m {\n  when a and (b or not a)  # c1\n  output 1\n}\nmodule e -> m {}\n"
        "m <- k >  # first\n    # second\n    e hold 10 ms\n\nsignal q = -(1 + 2) * 3\n")


def test_long_arbitration_chains_wrap_before_a_suppressor(tmp_path: Path) -> None:
    from herbertc.fmt import CONT, WIDTH
    names = [f"behaviour_{i:02d}" for i in range(30)]
    head = "circuit w\nclock 10 Hz\nsensor s : bit\nactuator m : u8 idle 0\n"
    mods = "".join(f"module {n} -> m {{\n  when s\n  output {i}\n}}\n" for i, n in enumerate(names))
    chain = "m <- " + " > ".join(names) + " hold 200 ms  # the whole network\n"
    out = format_text(head + mods + chain)
    lines = out[out.index("m <- "):].splitlines()
    assert len(lines) > 3 and all(len(ln) <= WIDTH for ln in lines), lines
    assert all(ln.startswith(" " * CONT + "> ") for ln in lines[1:]), lines
    assert lines[-1].endswith("hold 200 ms  # the whole network")
    assert format_text(out) == out
    assert _ir(out, tmp_path, "a.hb") == _ir(head + mods + chain, tmp_path, "b.hb")
    short = head + mods + "m <- " + " > ".join(names[:3]) + "\n"
    assert format_text(short).endswith("m <- behaviour_00 > behaviour_01 > behaviour_02\n")


def test_syntax_error_raises() -> None:
    with pytest.raises(FormatError):
        format_text("module {\n")


# ------------------------------------------------------------------ CLI
def test_check_lists_files_and_exits_1(tmp_path: Path, capsys) -> None:
    good, bad = tmp_path / "good.hb", tmp_path / "bad.hb"
    good.write_text((ROOT / "circuits" / "snail.hb").read_text())
    bad.write_text(good.read_text().replace("module up -> crawl {", "module   up->crawl{"))
    before = bad.read_text()
    assert main(["fmt", "--check", str(good), str(bad)]) == 1
    out = capsys.readouterr().out
    assert str(bad) in out and str(good) not in out
    assert bad.read_text() == before  # --check changes nothing
    assert main(["fmt", str(good), str(bad)]) == 0
    assert bad.read_text() == good.read_text()
    assert main(["fmt", "--check", str(good), str(bad)]) == 0


def test_fmt_of_unparsable_file_exits_1(tmp_path: Path, capsys) -> None:
    p = tmp_path / "x.hb"
    p.write_text("module {\n")
    assert main(["fmt", str(p)]) == 1
    assert "E0001" in capsys.readouterr().err and p.read_text() == "module {\n"


def test_stdout_and_crlf(tmp_path: Path, capsys) -> None:
    p = tmp_path / "x.hb"
    text = (ROOT / "circuits" / "snail.hb").read_text()
    p.write_bytes(text.replace("\n", "\r\n").encode())
    assert main(["fmt", "--check", str(p)]) == 1  # CRLF is not canonical
    capsys.readouterr()
    assert main(["fmt", "--stdout", str(p)]) == 0
    assert capsys.readouterr().out == text


# ------------------------------------------------------------------ hypothesis: re-layouts of real circuits
def _pieces(text: str) -> list[tuple[int, int, str]]:
    """(start, end, kind) of tokens and comments, in order; kind: tok | qty | com."""
    tree, comments = parse_with_comments(text)
    toks = [(t.start_pos, t.end_pos, "qty" if t.type == "QUANTITY" else "tok") for t in tree.scan_values(lambda v: True)]
    return sorted(toks + [(c.start_pos, c.end_pos, "com") for c in comments])


def _ws(draw, newlines: str) -> str:
    """Random whitespace with 0 / <=1 / >=2 newlines (newlines: "0", "01", "2+")."""
    n = {"0": 0, "01": draw(st.integers(0, 1)), "2+": draw(st.integers(2, 4))}[newlines]
    parts = [draw(st.sampled_from([" ", "  ", "\t", " \t "])) for _ in range(n + 1)]
    return "\n".join(parts)


WINDOW = 800  # pieces re-spaced per example (a file bigger than that: one window of it, drawn)


@st.composite
def relayout(draw, text: str, comments: bool) -> tuple[str, list[str]]:
    """`text` with every gap re-spaced (keeping whether a gap has a blank line, and
    whether a comment starts its own line) and, optionally, comments inserted."""
    pieces = _pieces(text)
    # hypothesis' buffer holds a few thousand draws: a big file is re-spaced in one window
    # of WINDOW pieces (where the window starts is drawn too), the rest kept as written
    lo = draw(st.integers(0, max(0, len(pieces) - WINDOW)))
    out, added, pos = [], [], 0
    for i, (s, e, kind) in enumerate(pieces + [(len(text), len(text), "end")]):
        gap = text[pos:s]
        nl = gap.count("\n")
        near_comment = kind == "com" or (i > 0 and pieces[i - 1][2] == "com")
        if i == 0 or kind == "end" or not lo <= i < lo + WINDOW:
            new_gap = gap
        elif near_comment:  # keep: trailing vs own-line comment, blank line or not
            pad = draw(st.sampled_from([" ", "\t", "  "]))
            new_gap = pad if nl == 0 else pad + "\n" + draw(st.sampled_from(["", " ", "\t"])) if nl == 1 else _ws(draw, "2+")
        else:
            new_gap = _ws(draw, "2+" if nl >= 2 else "01")
            if comments and draw(st.integers(0, 9)) == 0:
                note = f"# note {len(added)}"
                added.append(note)
                new_gap = new_gap + " " + note + "\n" + (" " if nl < 2 else "\n")
        out.append(new_gap)
        piece = text[s:e]
        if kind == "qty" and lo <= i < lo + WINDOW:
            num, unit = re.fullmatch(r"([\d.]+)[ \t]*(\w+)", piece).groups()  # type: ignore[union-attr]
            piece = num + draw(st.sampled_from(["", " ", "\t", "  "])) + unit
        out.append(piece)
        pos = e
    return "".join(out), added


def _relayout_formats_back(src: Path, data) -> None:
    text = src.read_text()
    messy, _ = data.draw(relayout(text, comments=False))
    assert format_text(messy) == format_text(text)  # test_tree_is_formatted: == text


def _comments_survive(src: Path, data, tmp_path: Path) -> None:
    text = src.read_text()
    messy, added = data.draw(relayout(text, comments=True))
    out = format_text(messy)
    assert format_text(out) == out
    got = _comments(out)
    assert got == _comments(messy)
    assert [c for c in got if c.startswith("# note ")] == added
    if text not in _IR_OF:
        _IR_OF[text] = _ir(text, tmp_path, "orig.hb")
    assert _ir(out, tmp_path) == _IR_OF[text]


@pytest.mark.parametrize("src", SAMPLES, ids=lambda p: p.stem)
@HYP
@given(data=st.data())
def test_relayout_formats_back_to_the_same_text(src: Path, data) -> None:
    _relayout_formats_back(src, data)


@pytest.mark.parametrize("src", CIRCUITS, ids=lambda p: p.stem)
@HYP_BIG
@given(data=st.data())
def test_relayout_of_a_shipped_circuit_formats_back(src: Path, data) -> None:
    _relayout_formats_back(src, data)


@pytest.mark.parametrize("src", SAMPLES, ids=lambda p: p.stem)
@HYP
@given(data=st.data())
def test_inserted_comments_survive_and_ir_is_unchanged(src: Path, data, tmp_path: Path) -> None:
    _comments_survive(src, data, tmp_path)


@pytest.mark.parametrize("src", CIRCUITS, ids=lambda p: p.stem)
@HYP_BIG
@given(data=st.data())
def test_comments_in_a_shipped_circuit_survive_and_ir_is_unchanged(src: Path, data, tmp_path: Path) -> None:
    _comments_survive(src, data, tmp_path)


# ------------------------------------------------------------------ hypothesis: random small circuits
_BITS, _INTS = ["a", "b", "c"], ["n", "m"]


def _bexpr() -> st.SearchStrategy[list[str]]:
    leaf = st.one_of(st.sampled_from(_BITS).map(lambda s: [s]),
                     st.tuples(st.sampled_from(_INTS), st.sampled_from(["<", ">", "==", "!=", "<=", ">="]),
                               st.integers(0, 255)).map(lambda t: [t[0], t[1], str(t[2])]))
    return st.recursive(leaf, lambda sub: st.one_of(
        st.tuples(sub, st.sampled_from(["and", "or"]), sub).map(lambda t: t[0] + [t[1]] + t[2]),
        sub.map(lambda x: ["not", "("] + x + [")"]),
        sub.map(lambda x: ["("] + x + [")"])), max_leaves=6)


@st.composite
def small_circuit(draw) -> str:
    toks: list[str] = ["circuit", "rnd", "\n", "clock", "10 Hz", "\n"]
    toks += [t for s in _BITS for t in ("sensor", s, ":", "bit", "\n")]
    toks += [t for s in _INTS for t in ("sensor", s, ":", "u8", "\n")]
    toks += ["type", "Cmd", "=", "enum", "{", "go", ",", "halt", ",", "turn", "}", "\n",
             "actuator", "act", ":", "Cmd", "idle", "halt", "\n"]
    n = draw(st.integers(1, 4))
    for i in range(n):
        toks += ["module", f"m{i}", "->", "act", "{"]
        if draw(st.booleans()):
            toks += ["param", "hold", "=", draw(st.sampled_from(["100 ms", "1 s", "2 s"])),
                     "mode", "retrig", "for", "hold", "set", "when"] + draw(_bexpr())
        if i < n - 1 or draw(st.booleans()):
            toks += ["when"] + draw(_bexpr())
        toks += ["output"] + draw(st.one_of(st.sampled_from(["go", "halt", "turn"]).map(lambda s: [s]),
                                           _bexpr().map(lambda e: ["if"] + e + ["then", "go", "else", "turn"])))
        toks += ["}", "\n"]
    if n > 1:
        toks += ["act", "<-"] + [t for i in reversed(range(n)) for t in (f"m{i}", ">")][:-1] + ["\n"]
    out = []
    for t in toks:
        sep = draw(st.sampled_from([" ", "  ", "\t", "\n", " \n  ", "\n\n"]))
        if t == "\n":
            out.append("  # remark\n" if draw(st.integers(0, 5)) == 0 else "\n")
        else:
            out.append(t + sep)
    return "".join(out)


@HYP
@given(text=small_circuit())
def test_random_circuits_format_idempotently_to_the_same_ir(text: str, tmp_path: Path) -> None:
    out = format_text(text)
    assert format_text(out) == out
    assert _comments(out) == _comments(text)
    assert _ir(out, tmp_path) == _ir(text, tmp_path, "orig.hb")


def test_a_long_if_chain_is_wrapped_before_an_else_outside_brackets():
    """A statement longer than WIDTH wraps before an `else` of its if-chain, never inside
    brackets; the wrapped text is canonical and means the same."""
    from herbertc.fmt import WIDTH
    chain = " else ".join(f"if raw[{k}] then {k}" for k in range(15, 3, -1)) + " else 16"
    src = f"circuit w\nclock 10 Hz\nsensor raw : bits16\nsignal s = {chain}\nsignal t = (if raw[0] then 0 else {chain.replace('if raw', 'if not raw')})\n"
    out = format_text(src)
    lines = out.splitlines()
    s_lines = lines[lines.index(next(ln for ln in lines if ln.startswith("signal s"))):]
    assert all(len(ln) <= WIDTH for ln in s_lines[:3])
    assert s_lines[1].startswith("    else if raw[")  # the continuation: indented 4, at an else
    assert next(ln for ln in lines if ln.startswith("signal t")).endswith(")")  # inside brackets: one line
    assert format_text(out) == out
    assert re.sub(r"\s+", " ", out) == re.sub(r"\s+", " ", src)
