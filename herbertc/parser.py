"""Front end: source -> AST (ast.py), and syntax errors -> diagnostics.

lark's LALR tables and contextual lexer read the file; the AST is built in the
reductions (`_Fast`, `_Builder`), without a parse tree in between.

A syntax error never escapes as a lark exception: it becomes E0001 with the token that
was found, what would have been accepted there (in words), and a hint for the common
mistakes.
"""
from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from typing import Any
import weakref
from importlib import resources

import lark
from lark import Lark, Token
from lark.parse_tree_builder import ParseTreeBuilder
from lark.parsers.lalr_analysis import Shift
from lark.tree import Tree

from . import ast as A
from .diagnostics import Diagnostics
from .source import SourceFile, Span

_FRIENDLY = {
    "NAME": "a name", "INT": "an integer", "QUANTITY": "a quantity with a unit (e.g. 100 ms)",
    "DECIMAL": "a fraction (e.g. 0.25)",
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


class _Builder:
    """The AST, built in the parser's reductions (one callback per grammar rule, named as
    the rule or its alias): `_Fast.parse` sets `here` to the span of the rule being reduced
    (its first token's start to its last token's end, anonymous tokens included, as lark's
    propagate_positions does) before it calls the rule's method with the rule's children."""

    def __init__(self, path: str):
        self.path = path
        self.here: tuple[int, int, int, int] | None = None

    # spans -------------------------------------------------------------
    def _here(self) -> Span:
        h = self.here
        if h is None:  # an empty rule
            return Span(self.path, 1, 1, 1, 2)
        return Span(self.path, *h)

    def _tok(self, tok: Token) -> Span:
        return Span(self.path, tok.line, tok.column, tok.end_line or tok.line, tok.end_column or tok.column + len(tok))

    # top level --------------------------------------------------------------
    def start(self, items):
        return list(items)

    def circuit_decl(self, c):
        return A.CircuitDecl(self._here(), str(c[0]), self._tok(c[0]))

    def clock_decl(self, c):
        return A.ClockDecl(self._here(), self._quantity(c[0]))

    def import_decl(self, c):
        return A.ImportDecl(self._here(), str(c[0])[1:-1])

    def table(self, c):
        return A.TableLit(self._here(), [x for x in c if x is not None])

    def const_decl(self, c):
        return A.ConstDecl(self._here(), str(c[0]), self._tok(c[0]), c[1], c[2])

    def param_decl(self, c):
        return A.ParamDecl(self._here(), str(c[0]), self._tok(c[0]), c[1], c[2])

    def type_decl(self, c):
        return A.TypeDecl(self._here(), str(c[0]), self._tok(c[0]), c[1])

    # types --------------------------------------------------------------------
    def type_name(self, c):
        return A.TName(self._here(), str(c[0]))

    def type_bits(self, c):
        return A.TBits(self._here(), _int(c[0]))

    def type_enum(self, c):
        return A.TEnum(self._here(), [(str(t), self._tok(t)) for t in c if t is not None])

    def type_twowire(self, c):
        return A.TTwoWire(self._here(), [(str(t), self._tok(t)) for t in c])

    def type_graded(self, c):
        n, a, b = c
        return A.TGraded(self._here(), None if n is None else _int(n),
                         None if a is None else [(str(t), self._tok(t)) for t in (a, b)])

    def type_vector(self, c):
        return A.TVector(self._here(), _int(c[0]))

    def type_theta(self, c):
        return A.TTheta(self._here(), _int(c[0]))

    def type_record(self, c):
        return A.TRecord(self._here(), [f for f in c if f is not None])

    def field(self, c):
        return (str(c[0]), c[1], self._tok(c[0]))

    # sensors, actuators, signals ---------------------------------------------
    def sensor_decl(self, c):
        rate = unit = None
        for opt in c[2:]:
            if opt[0] == "rate":
                rate = opt[1]
            else:
                unit = opt[1]
        return A.SensorDecl(self._here(), str(c[0]), self._tok(c[0]), c[1], rate, unit)

    def rate_opt(self, c):
        return ("rate", self._quantity(c[0]))

    def unit_opt(self, c):
        return ("unit", self._quantity(c[0]))

    def actuator_decl(self, c):
        idle = expire = None
        for opt in c[2:]:
            if opt[0] == "idle":
                idle = opt[1]
            else:
                expire = opt[1]
        return A.ActuatorDecl(self._here(), str(c[0]), self._tok(c[0]), c[1], idle, expire)

    def idle_opt(self, c):
        return ("idle", (str(c[0]), self._tok(c[0])))

    def expire_opt(self, c):
        return ("expire", c[0])

    def signal_decl(self, c):
        return A.SignalDecl(self._here(), str(c[0]), self._tok(c[0]), c[2], c[3], array=c[1])

    def monostable_decl(self, c):
        return A.MonostableDecl(self._here(), str(c[0]), self._tok(c[0]), c[2], array=c[1])

    def mode_spec(self, c):
        return A.ModeSpec(self._here(), c[0] or "retrig", c[1], c[2], c[3], c[4])

    def mode_kind(self, c):
        return str(c[0])

    def clear_clause(self, c):
        return c[0]

    def refractory_clause(self, c):
        return c[0]

    def dur_literal(self, c):
        return self._quantity(c[0])

    def dur_param(self, c):
        return A.NameRef(self._tok(c[0]), str(c[0]))

    # boards (docs/multiprocessor.md) ---------------------------------------------
    def board_type_decl(self, c):
        return A.BoardTypeDecl(self._here(), str(c[0]), self._tok(c[0]), [x for x in c[1:] if x is not None])

    def board_limit(self, c):
        return (str(c[0]), _int(c[1]), self._tok(c[0]))

    def board_decl(self, c):
        items = c[2:]
        return A.BoardDecl(self._here(), str(c[0]), self._tok(c[0]), str(c[1]) if c[1] is not None else None,
                           self._tok(c[1]) if c[1] is not None else None,
                           [n for kind, names in items if kind == "levels" for n in names],
                           [n for kind, names in items if kind == "modules" for n in names])

    def board_levels(self, c):
        return ("levels", [(str(t), self._tok(t)) for t in c])

    def board_modules(self, c):
        return ("modules", [(str(t), self._tok(t)) for t in c])

    # levels and modules -------------------------------------------------------
    def level_decl(self, c):
        mods = [m for m in c[1:] if m is not None]
        for m in mods:
            m.level = str(c[0])
        return A.LevelDecl(self._here(), str(c[0]), self._tok(c[0]), mods)

    def module_decl(self, c):
        name, array, rest = c[0], c[1], c[2:]
        targets = [x for x in rest if isinstance(x, A.Target)]
        mod = A.ModuleDecl(self._here(), str(name), self._tok(name), None, array, targets)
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

    def array_spec(self, c):
        return c[0] if len(c) == 1 else list(c)  # one dimension: (var, lo, hi, span); more: a list of them

    def array_dim(self, c):
        # a bound is a number, or an expression over constants that expand_arrays folds
        lo, hi = (b.value if isinstance(b, A.IntLit) else b for b in c[1:3])
        return (str(c[0]), lo, hi, self._here())

    def target(self, c):
        return A.Target(self._here(), str(c[0]), str(c[1]) if c[1] is not None else None)

    def mparam(self, c):
        return ("param", self._here(), A.ParamDecl(self._here(), str(c[0]), self._tok(c[0]), c[1], c[2]))

    def mlet(self, c):
        return ("let", self._here(), A.SignalDecl(self._here(), str(c[0]), self._tok(c[0]), c[1], c[2]))

    def mmode(self, c):
        return ("mode", self._here(), c[0])

    def mwhen(self, c):
        return ("when", self._here(), c[0])

    def moutput(self, c):
        return ("output", self._here(), A.OutputSpec(self._here(), str(c[0]) if c[0] is not None else None, c[1]))

    def mevery(self, c):
        return ("every", self._here(), (c[0], c[1]))

    def monce(self, c):
        return ("once", self._here(), None)

    # arbitration ---------------------------------------------------------------
    def arbitration(self, c):
        return A.Arbitration(self._here(), c[0], c[1], c[2])

    def arb_hold(self, c):
        return c[0]

    def arbitration_add(self, c):
        return A.Arbitration(self._here(), c[0], c[1], c[4], add=True, place=c[2], kind=c[3])

    def place_above(self, c):
        return ("above", str(c[0]) + (f"[{_int(c[1])}]" if c[1] is not None else ""), self._tok(c[0]))

    def place_below(self, c):
        return ("below", str(c[0]) + (f"[{_int(c[1])}]" if c[1] is not None else ""), self._tok(c[0]))

    def arb_as(self, c):
        return (str(c[0]), self._tok(c[0]))

    def arb(self, c):
        return c[0] if len(c) == 1 else A.ArbChain(self._here(), list(c))

    def arb_call(self, c):
        call = A.ArbCall(self._here(), str(c[0]), [])
        for a in c[1:]:
            if isinstance(a, tuple):
                if a[0] == "hold":
                    call.hold = a[1]
                elif a[0] == "oversample":
                    call.oversample = a[1]
                else:
                    call.lock = a[1]
            else:
                call.args.append(a)
        return call

    def opt_hold(self, c):
        return ("hold", c[0])

    def opt_lock(self, c):
        return ("lock", c[0])

    def opt_oversample(self, c):
        return ("oversample", (_int(c[0]), self._tok(c[0])))

    def arb_ref(self, c):
        return A.ArbRef(self._here(), str(c[0]), c[1], str(c[2]) if c[2] is not None else None)

    def select_range(self, c):
        return ("range", [_int(c[0]), _int(c[1])]) if c[1] is not None else ("list", [_int(c[0])])

    def select_list(self, c):
        return ("list", [_int(t) for t in c])

    # expressions ---------------------------------------------------------------
    def if_(self, c):
        return A.IfExpr(self._here(), c[0], c[1], c[2])

    def or_(self, c):
        return A.Binary(self._here(), "or", c[0], c[1])

    def and_(self, c):
        return A.Binary(self._here(), "and", c[0], c[1])

    def not_(self, c):
        return A.Unary(self._here(), "not", c[0])

    def binop(self, c):
        return A.Binary(self._here(), c[1], c[0], c[2])

    def _op(self, c):
        return str(c[0])

    cmp_op = bor_op = bxor_op = band_op = shift_op = add_op = mul_op = _op

    def neg(self, c):
        return A.Unary(self._here(), "-", c[0])

    def inv(self, c):
        return A.Unary(self._here(), "~", c[0])

    def index(self, c):
        return A.Index(self._here(), c[0], c[1])

    def field_access(self, c):
        return A.FieldAccess(self._here(), c[0], str(c[1]))

    def node_tap(self, c):
        base, (point, point_span) = c
        act, wire = "", None
        if isinstance(base, A.NameRef):
            act = base.name
        elif isinstance(base, A.FieldAccess) and isinstance(base.base, A.NameRef):
            act, wire = base.base.name, base.name
        return A.NodeTap(self._here(), act, wire, point, base.span, point_span)

    def tap_point(self, c):
        return str(c[0]) + "".join(f"[{_int(i)}]" for i in c[1:]), self._here()

    def int_lit(self, c):
        return A.IntLit(self._tok(c[0]), _int(c[0]))

    def quantity(self, c):
        return self._quantity(c[0])

    def fraction_lit(self, c):
        return A.FractionLit(self._tok(c[0]), Fraction(str(c[0])), str(c[0]))

    def _quantity(self, tok: Token) -> A.QuantityLit:
        text = str(tok)
        i = len(text)
        while i > 0 and text[i - 1].isalpha():
            i -= 1
        return A.QuantityLit(self._tok(tok), Fraction(text[:i].strip()), text[i:])

    def true_lit(self, c):
        return A.BoolLit(self._here(), True)

    def false_lit(self, c):
        return A.BoolLit(self._here(), False)

    def name(self, c):
        return A.NameRef(self._tok(c[0]), str(c[0]))

    def call(self, c):
        return A.Call(self._here(), str(c[0]), [a for a in c[1:] if a is not None])


class _Fail(Exception):
    """The fast path met a syntax error: lark's own parser re-reads the file to raise its
    exception (with what it expected there), which `parse` turns into a diagnostic."""


class _Fast:
    """lark's LALR tables and contextual lexer driven by one loop that calls `_Builder`'s
    methods as it reduces, so no parse tree is built and walked a second time and positions
    come from a stack beside the value stack instead of lark's per-node meta.  3.6x faster
    than `Lark.parse` + `Transformer.transform` on 1000 modules; the AST is the same, spans
    included (tests/test_parser_fast.py compares the two on every circuit)."""

    def __init__(self, g: Lark):
        frontend = g.parser
        table = frontend.parser._parse_table
        self.start = table.start_states["start"]
        self.end = table.end_states["start"]
        self.lexers = frontend.lexer.lexers  # per parser state: the terminals it accepts
        self.scanners: dict[int, tuple] = {}  # state -> its lexer's regexes etc., built on first use
        self.chains: dict[tuple[int, int, str], int] = {}  # see _chain
        self.builder_rules = ParseTreeBuilder(g.rules, Tree, propagate_positions=False,
                                              maybe_placeholders=g.options.maybe_placeholders)
        index = {rule: i for i, rule in enumerate(g.rules)}
        # state -> terminal or rule name -> (True, next state) | (False, (size, origin, rule index));
        # size 0 for `?a: b` (a rule of one symbol that passes it on): half of all reductions
        # in an expression-heavy file, done by replacing the state alone.
        self.actions: dict[int, dict[str, tuple[bool, Any]]] = {
            state: {sym: (True, arg) if act is Shift else (False, (_size(arg), arg.origin.name, index[arg]))
                    for sym, (act, arg) in row.items()}
            for state, row in table.states.items()}
        self.rules = g.rules

    def _scanner(self, state: int) -> tuple:
        """(regexes, newline terminals, ignored terminals, keywords): `keywords` maps a
        terminal to {text: keyword terminal} where lark's UnlessCallback would re-type a
        NAME that spells a keyword by a regex fullmatch (a dict lookup does the same for
        plain strings), or to the callback itself otherwise."""
        from lark.lexer import PatternStr, UnlessCallback
        lexer = self.lexers[state]
        regexes = lexer.scanner._mres  # builds lexer.callback too
        keywords: dict = {}
        for kind, cb in lexer.callback.items():
            terms = cb.scanner.terminals if isinstance(cb, UnlessCallback) else None
            if terms is not None and all(isinstance(t.pattern, PatternStr) and not t.pattern.flags for t in terms):
                keywords[kind] = {t.pattern.value: t.name for t in terms}
            else:
                keywords[kind] = cb
        self.scanners[state] = got = (regexes, lexer.newline_types, lexer.ignore_types, keywords)
        return got

    def _chain(self, below: int, top: int, kind: str) -> int:
        """The state on top after every pass-on reduction (`?a: b`, `?b: c`, ...) that
        `kind` triggers over `below`: an expression's operand climbs the precedence rules
        one by one (eight of them for an operand of a comparison), and each step depends only
        on the state below, the state on top and the lookahead, so the whole climb is
        looked up once per (below, top, lookahead)."""
        while True:
            shift, arg = self.actions[top].get(kind, (True, None))
            if shift or arg[0] is not None:
                return top
            top = self.actions[below][arg[1]][1]

    def parse(self, text: str, builder: _Builder):
        made = self.builder_rules.create_callback(builder)
        callbacks = [made[r] for r in self.rules]
        actions, scanners, chains, end = self.actions, self.scanners, self.chains, self.end
        states = [self.start]
        values: list = []
        spans: list = []  # (line, col, end_line, end_col) of each value, None for an empty rule
        pos, line, col, n = 0, 1, 1, len(text)
        new_token = Token._future_new  # Token() without its check for a deprecated keyword
        while True:
            if pos < n:
                try:
                    regexes, newline_types, ignore_types, keywords = scanners[states[-1]]
                except KeyError:
                    regexes, newline_types, ignore_types, keywords = self._scanner(states[-1])
                for regex in regexes:
                    m = regex.match(text, pos)
                    if m is not None:
                        break
                else:
                    raise _Fail
                value, kind = m.group(0), m.lastgroup
                if kind in newline_types and "\n" in value:
                    nl = value.count("\n")
                    end_line, end_col = line + nl, len(value) - value.rfind("\n")
                else:
                    end_line, end_col = line, col + len(value)
                if kind in ignore_types:
                    pos += len(value)
                    line, col = end_line, end_col
                    continue
                retype = keywords.get(kind)
                if retype is not None:
                    if isinstance(retype, dict):
                        kind = retype.get(value, kind)  # a keyword matched as a NAME gets its own type
                        tok = new_token(kind, value, pos, line, col, end_line, end_col, pos + len(value))
                    else:
                        tok = retype(new_token(kind, value, pos, line, col, end_line, end_col, pos + len(value)))
                        kind = tok.type
                else:
                    tok = new_token(kind, value, pos, line, col, end_line, end_col, pos + len(value))
                tok_span = (line, col, end_line, end_col)
                pos += len(value)
                line, col = end_line, end_col
            else:
                kind, tok, tok_span = "$END", None, None
            while True:
                try:
                    shift, arg = actions[states[-1]][kind]
                except KeyError:
                    raise _Fail from None
                if shift:
                    states.append(arg)
                    values.append(tok)
                    spans.append(tok_span)
                    break
                size, origin, rule = arg
                if size is None:  # passes its one child on: same value, same span
                    key = (states[-2], states[-1], kind)
                    top = chains.get(key)
                    if top is None:
                        top = chains[key] = self._chain(*key)
                    states[-1] = top
                    continue
                if size == 1:  # one child: its span is the rule's
                    children = [values.pop()]
                    states.pop()
                    builder.here = span = spans.pop()
                elif size:
                    children = values[-size:]
                    here = spans[-size:]
                    del states[-size:], values[-size:], spans[-size:]
                    first = next((h for h in here if h is not None), None)
                    if first is not None:
                        final = next(h for h in reversed(here) if h is not None)
                        builder.here = span = (first[0], first[1], final[2], final[3])
                    else:
                        builder.here = span = None
                else:
                    children = []
                    builder.here = span = None
                value = callbacks[rule](children)
                states.append(actions[states[-1]][origin][1])
                values.append(value)
                spans.append(span)
                if tok is None and states[-1] == end:
                    return value


def _size(rule) -> int | None:
    """How many values a reduction by `rule` pops; None when it passes its one child on
    unchanged (an inlined `?rule` of one kept symbol: ExpandSingleChild returns it)."""
    exp = rule.expansion
    if (rule.options.expand1 and not rule.alias and len(exp) == 1 and not rule.options.keep_all_tokens
            and not (exp[0].is_term and exp[0].filter_out) and not (not exp[0].is_term and exp[0].name.startswith("_"))):
        return None
    return len(exp)


def _fast() -> _Fast:
    """The fast driver of `grammar()`'s tables (made once per loaded grammar)."""
    g = grammar()
    made = _FAST.get(g)
    if made is None:
        made = _FAST[g] = _Fast(g)
    return made


_FAST: "weakref.WeakKeyDictionary[Lark, _Fast]" = weakref.WeakKeyDictionary()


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
    builder = _Builder(src.path)
    try:
        try:
            items = _fast().parse(src.text, builder)
        except _Fail:
            grammar().parse(src.text)  # raises lark's exception for this error
            raise AssertionError("lark accepted what the fast parser rejected") from None
    except (ValueError, ArithmeticError) as e:  # a literal the builder cannot read (e.g. huge quantity)
        diags.error("E0001", f"malformed literal: {e}", Span(src.path, 1, 1, 1, 2))
        return None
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
    return A.Program(src.path, items)
