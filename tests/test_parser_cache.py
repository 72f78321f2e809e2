"""The parser's tables are built once and cached (herbertc/parser.py, grammar()): a cached
parser parses exactly as a fresh one, positions included, and a damaged cache is rebuilt."""
from __future__ import annotations

from herbertc import parser
from herbertc.diagnostics import Diagnostics
from herbertc.source import SourceFile
from helpers import CIRCUITS


def _parse(path):
    src = SourceFile(str(path), path.read_text())
    diags = Diagnostics()
    return parser.parse(src, diags), diags


def test_cached_parser_parses_like_a_fresh_one(tmp_path, monkeypatch):
    monkeypatch.setenv("HERBERTC_CACHE", str(tmp_path))
    hand = CIRCUITS / "hand.hb"
    parser.grammar.cache_clear()
    fresh, _ = _parse(hand)  # builds the tables and writes the cache
    files = list(tmp_path.glob("parser-*.pickle"))
    assert len(files) == 1
    parser.grammar.cache_clear()
    cached, _ = _parse(hand)
    assert repr(cached) == repr(fresh)  # every node and every span (AST nodes compare by identity)
    files[0].write_bytes(b"not a pickle")
    parser.grammar.cache_clear()
    again, _ = _parse(hand)
    assert repr(again) == repr(fresh)
    parser.grammar.cache_clear()


def test_syntax_errors_from_a_cached_parser(tmp_path, monkeypatch):
    monkeypatch.setenv("HERBERTC_CACHE", str(tmp_path))
    parser.grammar.cache_clear()
    parser.grammar()
    parser.grammar.cache_clear()
    src = SourceFile("bad.hb", "circuit x\nmodule m {\n  output o: bit = ;\n}\n")
    diags = Diagnostics()
    assert parser.parse(src, diags) is None
    assert "bad.hb:2:10: error[E0001]: unexpected '{'; expected '->'" in diags.render()
    parser.grammar.cache_clear()
