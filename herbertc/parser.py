"""Front end: lark parse tree -> AST (ast.py), and syntax errors -> diagnostics.

A syntax error never escapes as a lark exception: it becomes E0001 with the token that
was found, what would have been accepted there (in words), and a hint for the common
mistakes.
"""
from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from importlib import resources

import lark
from lark import Lark, Token, Transformer, v_args

from . import ast as A
from .diagnostics import Diagnostics
from .source import SourceFile, Span

_FRIENDLY = {
    "NAME": "a name", "INT": "an integer", "QUANTITY": "a quantity with a unit (e.g. 100 ms)",
    "STRING": 'a "string"', "$END": "end of file",
}


_OPTIONS = dict(parser="lalr", propagate_positions=True, maybe_placeholders=True)


@lru_cache(maxsize=1)
def grammar() -> Lark:
    """The LALR parser.  Building its tables costs ~0.4 s, most of a small `check`, so the
    built parser is cached (pickled by Lark.save) in the C build's cache directory, keyed
    by the grammar, the options and the lark and Python versions; a missing, stale or
    unreadable cache only costs the rebuild."""
    import hashlib
    import pickle
    import sys

    text = resources.files("herbertc.grammar").joinpath("hb.lark").read_text()
    key = hashlib.sha256(f"{text}\0{sorted(_OPTIONS.items())}\0{lark.__version__}\0{sys.version_info[:2]}".encode())
    from .backend_c.build import cache_dir
    path = cache_dir() / f"parser-{key.hexdigest()[:24]}.pickle"
    try:
        with open(path, "rb") as f:
            return Lark.load(f)
    except (OSError, EOFError, pickle.UnpicklingError, KeyError, TypeError, ValueError, AttributeError):
        pass
    parser = Lark(text, **_OPTIONS)
    try:
        from .outputs import atomic_output
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_output(path) as tmp, open(tmp, "wb") as f:
            parser.save(f)
    except Exception:  # noqa: BLE001 -- an unwritable cache is not an error
        pass
    return parser


class _Builder(Transformer):
    def __init__(self, path: str):
        super().__init__()
        self.path = path

    # spans -------------------------------------------------------------
    def _span(self, meta) -> Span:
        if getattr(meta, "empty", True):
            return Span(self.path, 1, 1, 1, 2)
        return Span(self.path, meta.line, meta.column, meta.end_line, meta.end_column)

    def _tok(self, tok: Token) -> Span:
        return Span(self.path, tok.line, tok.column, tok.end_line or tok.line, tok.end_column or tok.column + len(tok))

    # top level --------------------------------------------------------------
    def start(self, items):
        return list(items)

    @v_args(meta=True)
    def circuit_decl(self, meta, c):
        return A.CircuitDecl(self._span(meta), str(c[0]), self._tok(c[0]))

    @v_args(meta=True)
    def clock_decl(self, meta, c):
        return A.ClockDecl(self._span(meta), self._quantity(c[0]))

    @v_args(meta=True)
    def import_decl(self, meta, c):
        return A.ImportDecl(self._span(meta), str(c[0])[1:-1])

    @v_args(meta=True)
    def table(self, meta, c):
        return A.TableLit(self._span(meta), [x for x in c if x is not None])

    @v_args(meta=True)
    def const_decl(self, meta, c):
        return A.ConstDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[1], c[2])

    @v_args(meta=True)
    def param_decl(self, meta, c):
        return A.ParamDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[1], c[2])

    @v_args(meta=True)
    def type_decl(self, meta, c):
        return A.TypeDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[1])

    # types --------------------------------------------------------------------
    @v_args(meta=True)
    def type_name(self, meta, c):
        return A.TName(self._span(meta), str(c[0]))

    @v_args(meta=True)
    def type_bits(self, meta, c):
        return A.TBits(self._span(meta), _int(c[0]))

    @v_args(meta=True)
    def type_enum(self, meta, c):
        return A.TEnum(self._span(meta), [(str(t), self._tok(t)) for t in c if t is not None])

    @v_args(meta=True)
    def type_twowire(self, meta, c):
        return A.TTwoWire(self._span(meta), [(str(t), self._tok(t)) for t in c])

    @v_args(meta=True)
    def type_record(self, meta, c):
        return A.TRecord(self._span(meta), [f for f in c if f is not None])

    @v_args(meta=True)
    def field(self, meta, c):
        return (str(c[0]), c[1], self._tok(c[0]))

    # sensors, actuators, signals ---------------------------------------------
    @v_args(meta=True)
    def sensor_decl(self, meta, c):
        rate = unit = None
        for opt in c[2:]:
            if opt[0] == "rate":
                rate = opt[1]
            else:
                unit = opt[1]
        return A.SensorDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[1], rate, unit)

    def rate_opt(self, c):
        return ("rate", self._quantity(c[0]))

    def unit_opt(self, c):
        return ("unit", self._quantity(c[0]))

    @v_args(meta=True)
    def actuator_decl(self, meta, c):
        idle = expire = None
        for opt in c[2:]:
            if opt[0] == "idle":
                idle = opt[1]
            else:
                expire = opt[1]
        return A.ActuatorDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[1], idle, expire)

    def idle_opt(self, c):
        return ("idle", (str(c[0]), self._tok(c[0])))

    def expire_opt(self, c):
        return ("expire", c[0])

    @v_args(meta=True)
    def signal_decl(self, meta, c):
        return A.SignalDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[2], c[3], array=c[1])

    @v_args(meta=True)
    def monostable_decl(self, meta, c):
        return A.MonostableDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[2], array=c[1])

    @v_args(meta=True)
    def mode_spec(self, meta, c):
        return A.ModeSpec(self._span(meta), c[0] or "retrig", c[1], c[2], c[3], c[4])

    def mode_kind(self, c):
        return str(c[0])

    def clear_clause(self, c):
        return c[0]

    def refractory_clause(self, c):
        return c[0]

    @v_args(meta=True)
    def dur_literal(self, meta, c):
        return self._quantity(c[0])

    @v_args(meta=True)
    def dur_param(self, meta, c):
        return A.NameRef(self._tok(c[0]), str(c[0]))

    # boards (docs/multiprocessor.md) ---------------------------------------------
    @v_args(meta=True)
    def board_type_decl(self, meta, c):
        return A.BoardTypeDecl(self._span(meta), str(c[0]), self._tok(c[0]), [x for x in c[1:] if x is not None])

    def board_limit(self, c):
        return (str(c[0]), _int(c[1]), self._tok(c[0]))

    @v_args(meta=True)
    def board_decl(self, meta, c):
        items = c[2:]
        return A.BoardDecl(self._span(meta), str(c[0]), self._tok(c[0]), str(c[1]) if c[1] is not None else None,
                           self._tok(c[1]) if c[1] is not None else None,
                           [n for kind, names in items if kind == "levels" for n in names],
                           [n for kind, names in items if kind == "modules" for n in names])

    def board_levels(self, c):
        return ("levels", [(str(t), self._tok(t)) for t in c])

    def board_modules(self, c):
        return ("modules", [(str(t), self._tok(t)) for t in c])

    # levels and modules -------------------------------------------------------
    @v_args(meta=True)
    def level_decl(self, meta, c):
        mods = [m for m in c[1:] if m is not None]
        for m in mods:
            m.level = str(c[0])
        return A.LevelDecl(self._span(meta), str(c[0]), self._tok(c[0]), mods)

    @v_args(meta=True)
    def module_decl(self, meta, c):
        name, array, rest = c[0], c[1], c[2:]
        targets = [x for x in rest if isinstance(x, A.Target)]
        mod = A.ModuleDecl(self._span(meta), str(name), self._tok(name), None, array, targets)
        for kind, span, payload in (x for x in rest if isinstance(x, tuple)):
            mod.items_span.append((kind, span))
            if kind == "param":
                payload.module = mod.name
                mod.params.append(payload)
            elif kind == "let":
                mod.lets.append(payload)
            elif kind == "mode":
                mod.mode = mod.mode or payload
            elif kind == "when":
                mod.when = mod.when or payload
            elif kind == "output":
                mod.outputs.append(payload)
            elif kind == "every":
                mod.every = mod.every or payload
            elif kind == "once":
                mod.once = True
        return mod

    @v_args(meta=True)
    def array_spec(self, meta, c):
        return c[0] if len(c) == 1 else list(c)  # one dimension: (var, lo, hi, span); more: a list of them

    @v_args(meta=True)
    def array_dim(self, meta, c):
        # a bound is a number, or an expression over constants that expand_arrays folds
        lo, hi = (b.value if isinstance(b, A.IntLit) else b for b in c[1:3])
        return (str(c[0]), lo, hi, self._span(meta))

    @v_args(meta=True)
    def target(self, meta, c):
        return A.Target(self._span(meta), str(c[0]), str(c[1]) if c[1] is not None else None)

    @v_args(meta=True)
    def mparam(self, meta, c):
        return ("param", self._span(meta), A.ParamDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[1], c[2]))

    @v_args(meta=True)
    def mlet(self, meta, c):
        return ("let", self._span(meta), A.SignalDecl(self._span(meta), str(c[0]), self._tok(c[0]), c[1], c[2]))

    @v_args(meta=True)
    def mmode(self, meta, c):
        return ("mode", self._span(meta), c[0])

    @v_args(meta=True)
    def mwhen(self, meta, c):
        return ("when", self._span(meta), c[0])

    @v_args(meta=True)
    def moutput(self, meta, c):
        return ("output", self._span(meta), A.OutputSpec(self._span(meta), str(c[0]) if c[0] is not None else None, c[1]))

    @v_args(meta=True)
    def mevery(self, meta, c):
        return ("every", self._span(meta), (c[0], c[1]))

    @v_args(meta=True)
    def monce(self, meta, c):
        return ("once", self._span(meta), None)

    # arbitration ---------------------------------------------------------------
    @v_args(meta=True)
    def arbitration(self, meta, c):
        return A.Arbitration(self._span(meta), c[0], c[1], c[2])

    def arb_hold(self, c):
        return c[0]

    @v_args(meta=True)
    def arbitration_add(self, meta, c):
        return A.Arbitration(self._span(meta), c[0], c[1], c[4], add=True, place=c[2], kind=c[3])

    def place_above(self, c):
        return ("above", str(c[0]) + (f"[{_int(c[1])}]" if c[1] is not None else ""), self._tok(c[0]))

    def place_below(self, c):
        return ("below", str(c[0]) + (f"[{_int(c[1])}]" if c[1] is not None else ""), self._tok(c[0]))

    def arb_as(self, c):
        return (str(c[0]), self._tok(c[0]))

    @v_args(meta=True)
    def arb(self, meta, c):
        return c[0] if len(c) == 1 else A.ArbChain(self._span(meta), list(c))

    @v_args(meta=True)
    def arb_call(self, meta, c):
        call = A.ArbCall(self._span(meta), str(c[0]), [])
        for a in c[1:]:
            if isinstance(a, tuple):
                if a[0] == "hold":
                    call.hold = a[1]
                else:
                    call.lock = a[1]
            else:
                call.args.append(a)
        return call

    def opt_hold(self, c):
        return ("hold", c[0])

    def opt_lock(self, c):
        return ("lock", c[0])

    @v_args(meta=True)
    def arb_ref(self, meta, c):
        return A.ArbRef(self._span(meta), str(c[0]), c[1], str(c[2]) if c[2] is not None else None)

    def select_range(self, c):
        return ("range", [_int(c[0]), _int(c[1])]) if c[1] is not None else ("list", [_int(c[0])])

    def select_list(self, c):
        return ("list", [_int(t) for t in c])

    # expressions ---------------------------------------------------------------
    @v_args(meta=True)
    def if_(self, meta, c):
        return A.IfExpr(self._span(meta), c[0], c[1], c[2])

    @v_args(meta=True)
    def or_(self, meta, c):
        return A.Binary(self._span(meta), "or", c[0], c[1])

    @v_args(meta=True)
    def and_(self, meta, c):
        return A.Binary(self._span(meta), "and", c[0], c[1])

    @v_args(meta=True)
    def not_(self, meta, c):
        return A.Unary(self._span(meta), "not", c[0])

    @v_args(meta=True)
    def binop(self, meta, c):
        return A.Binary(self._span(meta), c[1], c[0], c[2])

    def _op(self, c):
        return str(c[0])

    cmp_op = bor_op = bxor_op = band_op = shift_op = add_op = mul_op = _op

    @v_args(meta=True)
    def neg(self, meta, c):
        return A.Unary(self._span(meta), "-", c[0])

    @v_args(meta=True)
    def inv(self, meta, c):
        return A.Unary(self._span(meta), "~", c[0])

    @v_args(meta=True)
    def index(self, meta, c):
        return A.Index(self._span(meta), c[0], c[1])

    @v_args(meta=True)
    def field_access(self, meta, c):
        return A.FieldAccess(self._span(meta), c[0], str(c[1]))

    def int_lit(self, c):
        return A.IntLit(self._tok(c[0]), _int(c[0]))

    def quantity(self, c):
        return self._quantity(c[0])

    def _quantity(self, tok: Token) -> A.QuantityLit:
        text = str(tok)
        i = len(text)
        while i > 0 and text[i - 1].isalpha():
            i -= 1
        return A.QuantityLit(self._tok(tok), Fraction(text[:i].strip()), text[i:])

    @v_args(meta=True)
    def true_lit(self, meta, c):
        return A.BoolLit(self._span(meta), True)

    @v_args(meta=True)
    def false_lit(self, meta, c):
        return A.BoolLit(self._span(meta), False)

    def name(self, c):
        return A.NameRef(self._tok(c[0]), str(c[0]))

    @v_args(meta=True)
    def call(self, meta, c):
        return A.Call(self._span(meta), str(c[0]), [a for a in c[1:] if a is not None])


def _int(tok) -> int:
    s = str(tok).replace("_", "")
    if s.startswith(("0x", "0X")):
        return int(s, 16)
    if s.startswith(("0b", "0B")):
        return int(s, 2)
    return int(s)


def _expected_words(expected: set[str]) -> list[str]:
    g = grammar()
    words = []
    for name in sorted(expected):
        if name in _FRIENDLY:
            words.append(_FRIENDLY[name])
            continue
        try:
            pat = g.get_terminal(name).pattern
        except KeyError:
            continue
        if isinstance(pat, lark.lexer.PatternStr):
            words.append(f"'{pat.value}'")
        else:
            words.append(name.lower())
    return sorted(set(words))


def _summarise(words: list[str]) -> list[str]:
    ops = [w for w in words if w.strip("'") in _OPERATORS]
    if len(ops) >= 4:  # "expected '!=', '%', '&', ..." says less than "an operator"
        words = ["an operator"] + [w for w in words if w not in ops]
    return words


_OPERATORS = {"!=", "%", "&", "*", "+", "-", "/", "<", "<<", "<=", "==", ">", ">=", ">>", "^", "|", "and", "or", "."}


def _hint(found: str, expected: list[str]) -> str | None:
    if found == "=" and "'=='" in expected:
        return "comparison is written '==' ('=' only appears in declarations)"
    if found == "{" and "'->'" in expected:
        return "a module names the actuator it drives: module grab -> hand { ... }"
    if found == "end of file" and "'}'" in expected:
        return "a '{' was never closed"
    if "'<-'" in expected:
        return "an arbitration statement reads: ACTUATOR <- dominant > inferior"
    if found.isidentifier() and expected == ["a name"]:
        return f"'{found}' is a keyword and cannot be used as a name here"
    return None


_KEYWORDS = {"and", "or", "not", "then", "else", "if", "hold", "lock", "phase", "unit", "idle", "expire", "set",
             "when", "clear", "refractory", "for", "in", "above", "below", "as", "output", "module", "level"}


def _unknown_unit(text: str, e) -> tuple[str, int, int] | None:
    """A number followed by a word that is no unit (`clock 1 kHz`, `15 degrees`): the word
    and its position, when the syntax error is at the number or at the word."""
    import re
    if not isinstance(e, lark.exceptions.UnexpectedToken) or e.token.type not in ("INT", "NAME"):
        return None
    tok = e.token
    pos = tok.start_pos
    if tok.type == "INT":
        m = re.compile(r"[ \t]*([A-Za-z_][A-Za-z0-9_]*)").match(text, tok.end_pos)
        if m is None:
            return None
        word, start = m.group(1), m.start(1)
    else:
        if re.search(r"(\d+(\.\d+)?|\.\d+)[ \t]*$", text[max(0, pos - 40):pos]) is None:
            return None
        word, start = str(tok), pos
    if word in _KEYWORDS:
        return None
    line = text.count("\n", 0, start) + 1
    col = start - (text.rfind("\n", 0, start) + 1) + 1
    return word, line, col


def parse(src: SourceFile, diags: Diagnostics) -> A.Program | None:
    """Parse one file; on a syntax error report E0001 and return None."""
    diags.add_source(src)
    try:
        tree = grammar().parse(src.text)
    except lark.exceptions.UnexpectedInput as e:
        line, col = getattr(e, "line", 1) or 1, getattr(e, "column", 1) or 1
        if line < 1:  # lark reports -1 at end of input
            lines = src.text.split("\n")
            line, col = len(lines), len(lines[-1]) + 1
        width = 1
        if isinstance(e, lark.exceptions.UnexpectedToken):
            tok = e.token
            found = "end of file" if tok.type == "$END" else str(tok)
            width = max(1, len(str(tok))) if tok.type != "$END" else 1
            expected = _expected_words(set(e.expected))
        elif isinstance(e, lark.exceptions.UnexpectedCharacters):
            ch = src.text[e.pos_in_stream] if e.pos_in_stream < len(src.text) else ""
            found = repr(ch)[1:-1] if ch.isprintable() else f"U+{ord(ch):04X}" if ch else "end of file"
            expected = _expected_words(set(e.allowed or ()))
        else:  # UnexpectedEOF
            found = "end of file"
            expected = _expected_words(set(getattr(e, "expected", ()) or ()))
        unit = _unknown_unit(src.text, e)
        if unit is not None:
            word, uline, ucol = unit
            from .units import ANGLE, FREQ, LENGTH, TIME
            units = ", ".join([*TIME, *FREQ, *LENGTH, *ANGLE])
            diags.error("E0301", f"unknown unit '{word}'", Span(src.path, uline, ucol, uline, ucol + len(word)),
                        help=f"units are {units} (docs/language.md)")
            return None
        msg = f"unexpected {found if found == 'end of file' else repr(found)}"
        if expected:
            summary = _summarise(expected)
            shown = summary if len(summary) <= 6 else summary[:6] + ["..."]
            msg += "; expected " + ", ".join(shown)
        diags.error("E0001", msg, Span(src.path, line, col, line, col + width),
                    help=_hint(found, expected) or "see docs/language.md for the syntax of each declaration")
        return None
    try:
        items = _Builder(src.path).transform(tree)
    except lark.exceptions.VisitError as e:  # a literal the builder cannot read (e.g. huge quantity)
        diags.error("E0001", f"malformed literal: {e.orig_exc}", Span(src.path, 1, 1, 1, 2))
        return None
    return A.Program(src.path, items)
