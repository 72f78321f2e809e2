"""User-facing errors outside .hb files (stimuli, bindings, flags), rendered like diagnostics."""
from __future__ import annotations


class UserError(Exception):
    """`FILE:LINE:COL: error: message`, the line, a caret, and a help line."""

    def __init__(self, path: str | None, message: str, line: int | None = None, col: int | None = None,
                 hint: str | None = None, text: str | None = None):
        super().__init__(message)
        self.path, self.message, self.line, self.col, self.hint, self.text = path, message, line, col, hint, text

    def format(self) -> str:
        where = ""
        if self.path:
            where = self.path + (f":{self.line}" if self.line else "") + (f":{self.col}" if self.line and self.col else "") + ": "
        out = [f"{where}error: {self.message}\n"]
        if self.text is not None and self.line:
            lines = self.text.split("\n")
            if 1 <= self.line <= len(lines):
                src = lines[self.line - 1]
                out.append(f"  {self.line:>4} | {src}\n")
                if self.col:
                    out.append(f"       | {' ' * (self.col - 1)}^\n")
        if self.hint:
            out.append(f"  help: {self.hint}\n")
        return "".join(out)
