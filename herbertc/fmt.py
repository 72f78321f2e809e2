"""`herbertc fmt`: the canonical layout of a .hb file (the gofmt of .hb).

Rules: one declaration or module clause per line, in the order written; 2 spaces of
indentation per block (`level`, `module`, `board`); single spaces between tokens except around
`.`/`..` and a node tap's `@`, inside brackets, before `,` and after unary `-`/`~`; quantities as `1.5 s`;
at most one blank line between statements and none just inside a block; statements
are joined onto one line unless a comment sits inside them (the statement then
continues on the next line, indented 4 more).  A statement longer than `WIDTH`
columns is wrapped before an arbitration chain's `>` or an if-expression's `else`, the
continuation indented 4 more.  Trailing
comments in a run of adjacent lines are aligned 2 spaces past the longest line of the
run.  Every comment is kept.

The parse uses a second Lark instance over the same grammar (keep_all_tokens, with a
COMMENT lexer callback), so `parser.parse` is untouched; `format_text` re-lexes its
own output and refuses to return text whose tokens or comments differ from the input.
"""
from __future__ import annotations

import re
from collections import deque
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

from lark import Lark, Token, Tree

_BLOCKS = ("level_decl", "module_decl", "board_decl")
_QUANTITY = re.compile(r"(\d+(?:\.\d+)?|\.\d+)[ \t]*([A-Za-z]+)")
CONT = 4  # extra indentation of a statement's continuation lines
WIDTH = 100  # a statement longer than this is wrapped before a chain's `>` or an `else`
_WRAP_BEFORE = {(">", "arb"), ("else", "if_")}  # (token, rule) where a long statement may be wrapped


class FormatError(Exception):
    """The input does not parse (message: lark's), or the formatter broke an invariant."""


class _Comments:
    """Collects COMMENT tokens as the lexer skips them (one parse at a time)."""

    def __init__(self) -> None:
        self.items: list[Token] = []

    def __call__(self, tok: Token) -> Token:
        self.items.append(tok)
        return tok


@lru_cache(maxsize=1)
def _lark() -> tuple[Lark, _Comments]:
    sink = _Comments()
    text = resources.files("herbertc.grammar").joinpath("hb.lark").read_text()
    lk = Lark(text, parser="lalr", propagate_positions=True, keep_all_tokens=True,
              maybe_placeholders=False, lexer_callbacks={"COMMENT": sink})
    return lk, sink


def parse_with_comments(text: str) -> tuple[Tree, list[Token]]:
    lk, sink = _lark()
    sink.items = []
    try:
        tree = lk.parse(text)
    except Exception as e:  # lark's UnexpectedInput family
        raise FormatError(str(e).strip().splitlines()[0]) from None
    return tree, sorted(sink.items, key=lambda t: t.start_pos)


def _tokens(tree: Tree, parent: str) -> list[tuple[Token, str]]:
    out: list[tuple[Token, str]] = []
    for ch in tree.children:
        if isinstance(ch, Tree):
            out += _tokens(ch, ch.data)
        else:
            out.append((ch, parent))
    return out


def canon_token(tok: Token) -> str:
    if tok.type == "QUANTITY":
        m = _QUANTITY.fullmatch(str(tok))
        if m:
            return f"{m.group(1)} {m.group(2)}"
    return str(tok)


def _space(prev: tuple[str, str], nxt: tuple[str, str]) -> str:
    (a, pa), (b, pb) = prev, nxt
    if b == "[" and pb == "table":  # const NEAR = [3, 5]: a table, not an index
        return " "
    if a in ("(", "[") or b in (")", "]", ",", "["):
        return ""
    if b == "(" and pb in ("call", "arb_call"):
        return ""
    if "." in (a, b) or ".." in (a, b):
        return ""
    if a == "@" and pa == "node_tap" or b == "@" and pb == "node_tap":  # rotate@flip (a sensor's `@ 10 Hz` keeps its spaces)
        return ""
    if a in ("-", "~") and pa in ("neg", "inv"):
        return ""
    return " "


@dataclass
class _Line:
    indent: int
    code: str
    comment: str | None = None
    blank: bool = False
    breaks: tuple[int, ...] = ()  # offsets in `code` where a wrap may go (_WRAP_BEFORE)


class _Printer:
    def __init__(self, comments: list[Token]):
        self.comments = deque(comments)
        self.lines: list[_Line] = []
        self.cur: list[str] | None = None  # pieces of the line being built
        self.cur_indent = 0
        self.cur_blank = False
        self.cur_breaks: list[int] = []
        self.cur_depth = 0  # brackets open on the current line
        self.last = ("", "")
        self.src_line = 0  # source line of the last token/comment printed
        self.fresh = True  # at the start of the file or just inside a '{'

    def end_line(self) -> None:
        if self.cur is not None:
            self.lines.append(self._line(None))

    def _line(self, comment: str | None) -> _Line:
        """The line being built, as a _Line (and no line is being built any more)."""
        assert self.cur is not None
        ln = _Line(self.cur_indent, "".join(self.cur), comment, self.cur_blank, tuple(self.cur_breaks))
        self.cur, self.cur_breaks = None, []
        return ln

    def _gap(self, line: int) -> bool:
        return not self.fresh and line - self.src_line >= 2

    def flush(self, pos: int, indent: int) -> None:
        """Print the comments before source offset `pos`; own-line ones at `indent`."""
        while self.comments and self.comments[0].start_pos < pos:
            c = self.comments.popleft()
            text = str(c).rstrip()
            if c.line == self.src_line and self.cur is not None:
                self.lines.append(self._line(text))
            elif c.line == self.src_line and self.lines and self.lines[-1].comment is None and self.lines[-1].code:
                self.lines[-1].comment = text
            else:
                self.end_line()
                self.lines.append(_Line(indent, "", text, self._gap(c.line)))
                self.fresh = False
            self.src_line = c.end_line or c.line

    def token(self, tok: Token, parent: str, indent: int, first: bool, comment_indent: int | None = None,
              blank_ok: bool = True) -> None:
        cont = indent if first else indent + CONT
        self.flush(tok.start_pos, comment_indent if comment_indent is not None else cont)
        text = canon_token(tok)
        if first:
            self.end_line()
        if self.cur is None:
            self.cur, self.cur_indent = [text], cont
            self.cur_blank = first and blank_ok and self._gap(tok.line)
            self.cur_depth = 0
        else:
            if (text, parent) in _WRAP_BEFORE and self.cur_depth == 0:  # never inside brackets
                self.cur_breaks.append(sum(map(len, self.cur)))
            self.cur.append(_space(self.last, (text, parent)) + text)
        self.cur_depth += (text in ("(", "[")) - (text in (")", "]"))
        self.fresh = False
        self.last = (text, parent)
        self.src_line = tok.end_line or tok.line

    def statement(self, tree: Tree, indent: int) -> None:
        if tree.data not in _BLOCKS:
            for i, (tok, parent) in enumerate(_tokens(tree, tree.data)):
                self.token(tok, parent, indent, i == 0)
            return
        kids = tree.children
        open_i = next(i for i, ch in enumerate(kids) if isinstance(ch, Token) and ch == "{")
        header: list[tuple[Token, str]] = []
        for ch in kids[:open_i + 1]:
            header += _tokens(ch, ch.data) if isinstance(ch, Tree) else [(ch, tree.data)]
        for i, (tok, parent) in enumerate(header):
            self.token(tok, parent, indent, i == 0)
        body, close = kids[open_i + 1:-1], kids[-1]
        if not body and not (self.comments and self.comments[0].start_pos < close.start_pos):
            self.cur.append("}")  # type: ignore[union-attr]
            self.src_line = close.line
            return
        self.end_line()
        self.fresh = True
        for st in body:
            self.statement(st, indent + 2)
        self.token(close, tree.data, indent, True, comment_indent=indent + 2, blank_ok=False)

    def finish(self) -> str:
        self.flush(1 << 62, 0)
        self.end_line()
        return _render(self.lines)


def _wrap(lines: list[_Line]) -> list[_Line]:
    """Lines longer than WIDTH with wrap points, filled greedily up to WIDTH."""
    out: list[_Line] = []
    for ln in lines:
        tail = len(ln.comment) + 2 if ln.comment else 0
        if not ln.breaks or ln.indent + len(ln.code) + tail <= WIDTH:
            out.append(ln)
            continue
        pieces, start, cut = [], 0, 0
        for b in (*ln.breaks, len(ln.code)):
            indent = ln.indent + (CONT if pieces else 0)
            if b > cut and indent + len(ln.code[start:b].strip()) > WIDTH and cut > start:
                pieces.append(ln.code[start:cut].strip())
                start = cut
            cut = b
        pieces.append(ln.code[start:].strip())
        out.append(_Line(ln.indent, pieces[0], None, ln.blank))
        out += [_Line(ln.indent + CONT, p) for p in pieces[1:]]
        out[-1].comment = ln.comment
    return out


def _render(lines: list[_Line]) -> str:
    lines = _wrap(lines)
    width: dict[int, int] = {}  # line index -> aligned comment column (relative to indent)
    i = 0
    while i < len(lines):
        j = i
        while (j < len(lines) and lines[j].comment is not None and lines[j].code
               and lines[j].indent == lines[i].indent and (j == i or not lines[j].blank)):
            j += 1
        if j > i:
            w = max(len(ln.code) for ln in lines[i:j])
            for k in range(i, j):
                width[k] = w
        i = max(j, i + 1)
    out: list[str] = []
    for k, ln in enumerate(lines):
        if ln.blank and out:
            out.append("")
        s = " " * ln.indent + ln.code
        if ln.comment is not None:
            s = (s + " " * (width[k] - len(ln.code) + 2) + ln.comment) if ln.code else " " * ln.indent + ln.comment
        out.append(s.rstrip())
    return "\n".join(out) + "\n" if out else ""


def _signature(text: str) -> tuple[list[str], list[str]]:
    tree, comments = parse_with_comments(text)
    return [canon_token(t) for t, _ in _tokens(tree, tree.data)], [str(c).rstrip() for c in comments]


def format_text(text: str) -> str:
    """The canonical text of a .hb source; raises FormatError if it does not parse."""
    text = text.replace("\r\n", "\n").replace("\r", "\n")
    tree, comments = parse_with_comments(text)
    p = _Printer(comments)
    for st in tree.children:
        p.statement(st, 0)
    out = p.finish()
    if _signature(out) != _signature(text):
        raise FormatError("internal error: formatting changed the tokens or comments (a herbertc bug)")
    return out
