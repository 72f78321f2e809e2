"""C identifiers and C text made from .hb names: nothing from a .hb file reaches C unescaped.

Entity names reach the LIR through `lower.mangle` (prefix + injective body, <= 60
characters).  This module adds what C in particular needs: a safe file/function prefix
for the circuit name, short identifiers for long LIR locals (C99 guarantees only 63
significant characters), string literals and comments.
"""
from __future__ import annotations

import hashlib
import re

C_KEYWORDS = frozenset("""auto break case char const continue default do double else enum extern float for goto if
inline int long register restrict return short signed sizeof static struct switch typedef union unsigned void
volatile while _Bool _Complex _Imaginary bool true false""".split())
MAX_C_IDENT = 60
MAX_PREFIX = 40


def _short(ident: str, limit: int, key: str) -> str:
    if len(ident) <= limit:
        return ident
    digest = hashlib.sha1(key.encode()).hexdigest()[:10]
    return f"{ident[:limit - 11]}_{digest}"


def c_ident(name: str) -> str:
    """A LIR variable name (already a valid identifier) as a C identifier of <= 60 characters."""
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
        raise ValueError(f"not an identifier: {name!r}")
    return _short(name, MAX_C_IDENT, name)


def _reserved_prefix(name: str) -> bool:
    """Names C or its library reserve (C99 7.1.3, 7.26) or that our own helpers use."""
    return (name in C_KEYWORDS or name.startswith(("hb_", "main"))
            or re.match(r"(str|mem|wcs|is|to)[a-z]", name) is not None
            or re.match(r"(E[0-9A-Z]|LC_|SIG|PRI|SCN|INT|UINT)", name) is not None)


def c_prefix(circuit: str) -> str:
    """Prefix of every global symbol and of the file names: the circuit name when that is a
    safe, short C identifier; otherwise `hb_` + a sanitised, hashed form."""
    if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", circuit) and not _reserved_prefix(circuit) and len(circuit) <= MAX_PREFIX:
        return circuit
    body = re.sub(r"[^A-Za-z0-9_]", "_", circuit)
    return _short(f"hb_{body}", MAX_PREFIX, circuit)


def field_name(prefix: str, index: int, name: str) -> str:
    """A struct member for trace column `index`: the index makes it unique, the rest is for readers."""
    body = re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_")[:40]
    return f"{prefix}{index}_{body}" if body else f"{prefix}{index}"


def c_string(s: str) -> str:
    """A C string literal with exactly the bytes of `s` (UTF-8); no trigraphs, no escapes leaking."""
    out = ['"']
    for b in s.encode("utf-8"):
        ch = chr(b)
        if ch in '"\\?':
            out.append("\\" + ch)
        elif 0x20 <= b < 0x7F:
            out.append(ch)
        else:
            out.append(f"\\{b:03o}")  # octal escapes take at most three digits: no run-on
    out.append('"')
    return "".join(out)


def c_comment(text: str) -> str:
    """Text safe inside /* ... */: printable ASCII, no comment terminator, no trigraphs."""
    t = "".join(ch if 0x20 <= ord(ch) < 0x7F else "?" for ch in text)
    t = t.replace("*/", "* /").replace("/*", "/ *")
    while "??" in t:
        t = t.replace("??", "? ?")
    return t.rstrip("\\")
