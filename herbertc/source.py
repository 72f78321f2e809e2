"""Source files and spans: every diagnostic points at file:line:col."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Span:
    file: str
    line: int  # 1-based
    col: int  # 1-based
    end_line: int
    end_col: int  # exclusive

    @staticmethod
    def point(file: str, line: int, col: int, width: int = 1) -> "Span":
        return Span(file, line, col, line, col + max(width, 1))

    def sort_key(self) -> tuple:
        return (self.file, self.line, self.col)


@dataclass
class SourceFile:
    path: str  # as the user wrote it (diagnostics echo it back)
    text: str

    def line_text(self, line: int) -> str:
        lines = self.text.split("\n")
        return lines[line - 1] if 1 <= line <= len(lines) else ""


class SourceLoadError(Exception):
    def __init__(self, path: str, message: str, line: int = 1, col: int = 1, hint: str | None = None):
        super().__init__(message)
        self.path, self.message, self.line, self.col, self.hint = path, message, line, col, hint


MAX_SOURCE_BYTES = 4 * 1024 * 1024


def read_source(path: str | Path) -> SourceFile:
    """Read a .hb file as UTF-8; undecodable bytes and NULs are errors with a position."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise SourceLoadError(str(path), f"no such file: {path}", hint="check the path; imports are relative to the importing file")
    except IsADirectoryError:
        raise SourceLoadError(str(path), f"{path} is a directory, not a .hb file")
    except OSError as e:
        raise SourceLoadError(str(path), f"cannot read {path}: {e.strerror}")
    if len(data) > MAX_SOURCE_BYTES:
        raise SourceLoadError(str(path), f"file is {len(data)} bytes; the limit is {MAX_SOURCE_BYTES}",
                              hint="a circuit this large is almost certainly not hand-written .hb")
    return decode_source(str(path), data)


def decode_source(path: str, data: bytes) -> SourceFile:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise SourceLoadError(path, f"invalid UTF-8 (byte 0x{data[e.start]:02x})", line, col,
                              hint=".hb files are UTF-8 text")
    if text.startswith("\ufeff"):
        text = text[1:]
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    nul = text.find("\0")
    if nul >= 0:
        line = text.count("\n", 0, nul) + 1
        col = nul - (text.rfind("\n", 0, nul) + 1) + 1
        raise SourceLoadError(path, "NUL byte in source", line, col, hint=".hb files are text; is this a binary file?")
    return SourceFile(path, text)
