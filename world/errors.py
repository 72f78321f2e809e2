"""Diagnostics for world files (scenarios, robot bindings), in the compiler's style.

`FILE:LINE:COL: error: message` then a `help:` line, so an editor can jump to the
offending key and the message says what to write instead.
"""
from __future__ import annotations

import re

from herbertc.errors import UserError


class ScenarioError(UserError):
    """A scenario (or robot) file that cannot be loaded.

    path:    the file; message: what is wrong, naming the key path (`doors[1].width: ...`);
    line/col: 1-based position when known (tomllib syntax errors, or the key located
    in the source); hint: what to write instead; text: the source, to quote the line.
    It is a `UserError`, so the CLI prints `format()` -- `FILE:LINE:COL: error: ...`,
    the offending line with a caret, and `help: ...` -- instead of a traceback.
    """

    def __init__(self, path: str, message: str, line: int | None = None, col: int | None = None,
                 hint: str | None = None, text: str | None = None) -> None:
        super().__init__(str(path), message, line, col, hint, text)

    def __str__(self) -> str:
        return self.format()


_TOML_POS = re.compile(r"\(at line (\d+), column (\d+)\)")


def from_toml_error(path: str, err: Exception, source: str = "") -> ScenarioError:
    """Turn a tomllib.TOMLDecodeError into a ScenarioError carrying its line/col."""
    text = str(err)
    m = _TOML_POS.search(text)
    message = _TOML_POS.sub("", text).strip()
    line = col = None
    if m:
        line, col = int(m.group(1)), int(m.group(2))
    elif "(at end of document)" in text and source:
        lines = source.rstrip("\n").splitlines() or [""]
        line, col = len(lines), len(lines[-1]) + 1
        message = message.replace("(at end of document)", "").strip() + " (at end of file)"
    return ScenarioError(path, f"TOML syntax: {message}", line, col,
                         hint="see https://toml.io; strings need quotes, e.g. width = \"26 in\"", text=source)


_HEADER = re.compile(r"^\s*\[\[?\s*([A-Za-z0-9_.\"-]+)\s*\]\]?")


def locate_key(source: str, keypath: str) -> tuple[int, int] | None:
    """Best-effort 1-based (line, col) of a key path such as `doors[1].width` in TOML text.

    tomllib keeps no positions, so we scan: the n-th `[[doors]]` header, then the
    `width =` key inside that table (or inside an inline table on one of its lines).
    """
    segs = [(n, int(i) if i else None) for n, i in re.findall(r"([A-Za-z0-9_]+)(?:\[(\d+)\])?", keypath)]
    if not segs:
        return None
    lines = source.splitlines()
    start, keys = -1, [s[0] for s in segs]  # default: a top-level key
    for k in range(len(segs), 0, -1):  # the longest dotted prefix that is a table header
        head, want = ".".join(s[0] for s in segs[:k]), segs[k - 1][1] or 0
        seen = -1
        for i, raw in enumerate(lines):
            m = _HEADER.match(raw)
            if m and m.group(1).replace('"', "") == head:
                seen += 1
                if seen == want:
                    start, keys = i, [s[0] for s in segs[k:]]
                    break
        if start >= 0:
            break
    if start >= 0 and not keys:
        return start + 1, 1
    for i in range(start + 1, len(lines)):
        if i > start + 1 and start >= 0 and _HEADER.match(lines[i]):
            break
        m = re.search(rf"(^|[\s{{,]){re.escape(keys[0])}\s*=", lines[i])
        if m:
            col = m.start() + len(m.group(1)) + 1
            for k in keys[1:]:  # refine inside an inline table on the same line
                m2 = re.search(rf"(^|[\s{{,]){re.escape(k)}\s*=", lines[i][col:])
                if m2:
                    col += m2.start() + len(m2.group(1)) + 1
            return i + 1, col
    return (start + 1, 1) if start >= 0 else None
