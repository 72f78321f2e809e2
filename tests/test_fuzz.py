"""No input file, however broken, produces a Python traceback.

>= 2000 hypothesis-generated mutations of the valid circuits (deleted, duplicated and
swapped tokens, random bytes, invalid UTF-8, empty and huge files): each one either
compiles or yields at least one rendered error diagnostic.
"""
from __future__ import annotations

import re
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings, strategies as st

from herbertc.driver import compile_file

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [p.read_bytes() for p in sorted((ROOT / "circuits").glob("*.hb"))] + \
          [p.read_bytes() for p in sorted((ROOT / "tests" / "bad").glob("*.hb"))]
TOKEN = re.compile(rb"\s+|[A-Za-z_][A-Za-z0-9_]*|\d+(?:\.\d+)?|<-|->|==|!=|<=|>=|<<|>>|\.\.|.", re.S)
WORK = Path(tempfile.mkdtemp(prefix="hbfuzz"))
(WORK / "inc").mkdir()
(WORK / "inc" / "shared.hb").write_text("sensor shared_beam : bit\n")


def tokens(src: bytes) -> list[bytes]:
    return TOKEN.findall(src)


@st.composite
def mutated(draw) -> bytes:
    src = draw(st.sampled_from(SOURCES))
    toks = tokens(src)
    kind = draw(st.sampled_from(["delete", "duplicate", "swap", "bytes", "utf8", "truncate", "splice", "empty", "huge", "multi"]))
    if kind == "empty":
        return draw(st.sampled_from([b"", b"\n", b"   ", b"# only a comment\n", b"\xef\xbb\xbf"]))
    if kind == "huge":
        return src * draw(st.integers(20, 60))
    if kind == "utf8":
        pos = draw(st.integers(0, len(src)))
        return src[:pos] + draw(st.sampled_from([b"\xff", b"\xc3", b"\xed\xa0\x80", b"\x80\x80", b"\x00"])) + src[pos:]
    if kind == "bytes":
        pos = draw(st.integers(0, len(src)))
        return src[:pos] + draw(st.binary(min_size=1, max_size=12)) + src[pos:]
    if kind == "truncate":
        return src[:draw(st.integers(0, len(src)))]
    if kind == "splice":
        other = tokens(draw(st.sampled_from(SOURCES)))
        i, j = draw(st.integers(0, len(toks))), draw(st.integers(0, len(other)))
        return b"".join(toks[:i] + other[j:j + draw(st.integers(1, 40))] + toks[i:])
    n = draw(st.integers(1, 4)) if kind == "multi" else 1
    for _ in range(n):
        if not toks:
            break
        op = kind if kind != "multi" else draw(st.sampled_from(["delete", "duplicate", "swap"]))
        i = draw(st.integers(0, len(toks) - 1))
        if op == "delete":
            del toks[i]
        elif op == "duplicate":
            toks.insert(i, toks[i])
        else:
            j = draw(st.integers(0, len(toks) - 1))
            toks[i], toks[j] = toks[j], toks[i]
    return b"".join(toks)


COUNT = {"n": 0}


@settings(max_examples=2000, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.large_base_example])
@given(mutated())
def _check_mutant(data: bytes):
    COUNT["n"] += 1
    path = WORK / "mutant.hb"
    path.write_bytes(data)
    res = compile_file(str(path))  # must not raise
    text = res.diags.render()
    if not res.ok:
        assert res.diags.has_errors
        assert re.search(r"^\S+:\d+:\d+: error\[E\d{4}\]: ", text, re.M), text
    assert "Traceback" not in text


def test_mutated_circuits_never_crash():
    COUNT["n"] = 0
    _check_mutant()
    assert COUNT["n"] >= 2000, COUNT
