"""The front end builds the AST in the LALR parser's reductions (parser.py `_Fast`, issue 16
item 2).  The reference here is lark's own route to the same builder: `Lark.parse` with
propagate_positions, then a Transformer that calls the builder's method for each rule with
the node's children and its position.  Both must give the same AST, spans included, for
every circuit in the repository and a large generated one; and a syntax error must give
lark's diagnostic (the fast path hands the file to lark when it meets one)."""
from __future__ import annotations

import sys
from pathlib import Path

import lark
import pytest

from herbertc import parser as P
from herbertc.diagnostics import Diagnostics
from herbertc.source import SourceFile

ROOT = Path(__file__).resolve().parents[1]
FILES = sorted({*ROOT.glob("circuits/**/*.hb"), *ROOT.glob("tests/**/*.hb"), *ROOT.glob("examples/**/*.hb")})


class _Reference(lark.Transformer):
    def __init__(self, builder: P._Builder):
        super().__init__()
        self.builder = builder

    def __default__(self, data, children, meta):
        self.builder.here = None if meta.empty else (meta.line, meta.column, meta.end_line, meta.end_column)
        method = getattr(self.builder, data, None)
        return method(children) if method else lark.Tree(data, children, meta)


def reference(text: str, path: str):
    tree = P.grammar().parse(text)
    return _Reference(P._Builder(path)).transform(tree)


def fast(text: str, path: str):
    return P._fast().parse(text, P._Builder(path))


def _text(path: Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8")
    except (UnicodeDecodeError, OSError):
        return None


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_same_ast_as_lark(path):
    text = _text(path)
    if text is None:
        pytest.skip("not UTF-8 (a test of E0002)")
    try:
        want = repr(reference(text, str(path)))
    except lark.exceptions.UnexpectedInput:
        with pytest.raises(P._Fail):
            fast(text, str(path))
        return
    assert repr(fast(text, str(path))) == want


def test_same_ast_on_a_big_generated_circuit():
    sys.path.insert(0, str(ROOT / "bench"))
    from cbuild import circuit
    text = circuit(300)
    assert repr(fast(text, "big.hb")) == repr(reference(text, "big.hb"))


@pytest.mark.parametrize("text", ["circuit x\nsensor s : u8\nsignal q = s +\n", "circuit x\nsensor s : u8 $\n",
                                  "circuit x\nmodule m -> { }\n", "circuit x\nclock 10 kHz\n"])
def test_syntax_errors_are_lark_s(text):
    diags = Diagnostics()
    assert P.parse(SourceFile("t.hb", text), diags) is None
    [d] = diags.items
    assert d.code in ("E0001", "E0301") and d.span.file == "t.hb" and d.span.line >= 2
