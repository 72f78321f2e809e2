"""Python backend: print the LIR (lower.py) as a standalone, readable Python module.

The module needs nothing from herbertc: `Circuit(params=None, disabled=())`, `reset()`,
`step(inputs) -> {actuator: value}` in plain values (labels for enumerations, two-wire
bundles and winners), `step_codes(inputs) -> {actuator: code}` in integer codes (what
herbertc's runtime calls), `probe()` -> every traced wire of the last tick (codes),
`winners()` and the module-level `decode(column, code)` with its label tables.
Straight-line code in one function body, locals only: fast enough to co-simulate.
"""
from __future__ import annotations

from .. import __version__
from ..lir import Bin, Call, Comment, Const, Expr, Sel, Un, Var, Wrap
from ..lower import Program
from ..lower_theta import tables
from ..theta import cos_table
from ..types import EnumT, TwoWireT, Type, fmt_value


def labels_of(t: Type) -> tuple[str, ...] | None:
    """Code -> label, for the types whose trace cells are labels (types.fmt_value)."""
    if isinstance(t, EnumT):
        return t.labels
    if isinstance(t, TwoWireT):
        return tuple(fmt_value(code, t) for code in range(4))
    return None

_HELPERS = '''
def _div(a, b):
    """Integer division truncating toward zero; division by zero is 0 (docs/semantics.md)."""
    if b == 0:
        return 0
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def _mod(a, b):
    return 0 if b == 0 else a - b * _div(a, b)


def _rotl(v, n, w):
    n %= w
    return ((v << n) | (v >> (w - n))) & ((1 << w) - 1) if n else v


def _vshl(v, n, w):
    return (v << n) & ((1 << w) - 1) if 0 <= n < w else 0


def _vshr(v, n, w):
    return v >> n if 0 <= n < w else 0


def _bit(v, i, w):
    return (v >> i) & 1 if 0 <= i < w else 0


def _isqrt(v):
    """floor(sqrt(v)) of an integer, exactly; 0 for v <= 0."""
    return _math.isqrt(v) if v > 0 else 0
'''


class PyPrinter:
    def __init__(self, prog: Program):
        self.p = prog

    def e(self, x: Expr) -> str:
        match x:
            case Const(v):
                return str(v)
            case Var(name, space):
                return {"state": "S.", "param": "P."}.get(space, "") + name  # inputs are locals of step()
            case Wrap(signed, w, inner):
                mask = (1 << w) - 1
                s = self.e(inner)
                if signed:
                    half = 1 << (w - 1)
                    return f"(((({s}) + {half}) & {mask}) - {half})"
                return f"(({s}) & {mask})"
            case Bin(op, a, b):
                return f"({self.e(a)} {op} {self.e(b)})"
            case Un("not", a):
                return f"(not {self.e(a)})"
            case Un(op, a):
                return f"({op}{self.e(a)})"
            case Sel(c, a, b):
                return f"({self.e(a)} if {self.e(c)} else {self.e(b)})"
            case Call(f, args):
                return self.call(f, [self.e(a) for a in args], args)
        raise AssertionError(x)

    @staticmethod
    def _shift(amount: Expr, text: str) -> str:
        """A shift amount clamped to 0..63 (as C's hb_clamp63), unless it is a constant in range."""
        return text if isinstance(amount, Const) and 0 <= amount.value <= 63 else f"min(max({text}, 0), 63)"

    def call(self, f: str, a: list[str], raw: tuple[Expr, ...]) -> str:
        if f == "shl":
            return f"({a[0]} << {self._shift(raw[1], a[1])})"
        if f == "sar":
            return f"({a[0]} >> {self._shift(raw[1], a[1])})"
        if f == "div":
            return f"_div({a[0]}, {a[1]})"
        if f == "mod":
            return f"_mod({a[0]}, {a[1]})"
        if f == "umod":
            return f"({a[0]} % {a[1]})"
        if f in ("min", "max", "abs"):
            return f"{f}({', '.join(a)})"
        if f == "bit":
            match raw:
                case (_, Const(i), Const(w)):
                    return f"(({a[0]} >> {i}) & 1)" if 0 <= i < w else "0"
            return f"_bit({a[0]}, {a[1]}, {a[2]})"
        if f == "popcount":
            return f"({a[0]}).bit_count()"
        if f == "first":
            return f"((({a[0]}) & -({a[0]})).bit_length() - 1 if {a[0]} else {a[1]})"
        if f == "grow":
            return f"({a[0]} | _rotl({a[0]}, 1, {a[1]}) | _rotl({a[0]}, {a[1]} - 1, {a[1]}))"
        if f == "erode":
            return f"({a[0]} & _rotl({a[0]}, 1, {a[1]}) & _rotl({a[0]}, {a[1]} - 1, {a[1]}))"
        if f == "vrotl":
            return f"_rotl({a[0]}, {a[1]}, {a[2]})"
        if f == "vrotr":
            return f"_rotl({a[0]}, -({a[1]}) % {a[2]}, {a[2]})"
        if f == "vshl":
            return f"_vshl({a[0]}, {a[1]}, {a[2]})"
        if f == "vshr":
            return f"_vshr({a[0]}, {a[1]}, {a[2]})"
        if f == "tcos":  # COS_N[k] (docs/semantics.md, "Vector fusion and theta-space")
            return f"_COS_{a[1]}[{a[0]}]"
        if f == "isqrt":
            return f"_isqrt({a[0]})"
        raise AssertionError(f)

    def module(self, source_files: list[str]) -> str:
        p = self.p
        L: list[str] = []
        w = L.append
        w(f'"""Step function for circuit `{p.name}`, generated by herbertc {__version__} from '
          f'{", ".join(source_files)}.')
        w("")
        w("    c = Circuit()            # or Circuit(params={...}, disabled={module or level, ...})")
        w("    out = c.step(inputs)     # once per tick: {sensor field: value} -> {actuator: value}")
        w("    c.winners()              # {actuator: the module(s) whose command it obeys, '' = none}")
        w("")
        w("Values are plain: sensors are ints (bit 0/1, uN/sN, bits[N] as an int; a record's fields")
        w("are named `sensor.field`); a command of an enumeration or a two-wire bundle is its label")
        w("(a str), any other command an int.  `step_codes` gives integer codes instead (a label's")
        w("index; a two-wire bundle 2 bits, first wire high), as `probe()` does for every traced")
        w("wire; `decode(column, code)` turns a code into its value with the LABELS tables (WINNERS:")
        w("each actuator's winner labels; a winner joins several modules with '+', dominant first).")
        w("")
        w('Do not edit: regenerate with `herbertc compile --backend py`. Semantics: docs/semantics.md.\n"""')
        w(f"CLOCK_HZ = {p.clock_hz!r}")
        w(f"SENSORS = {tuple(f for f, _, _ in p.inputs)!r}")
        w(f"ACTUATORS = {tuple(a for a, _, _ in p.outputs)!r}")
        w(f"COLUMNS = {tuple(c.name for c in p.columns)!r}")
        w("# code -> label of every labelled wire (enumerations, two-wire bundles, winners), by trace column")
        w("LABELS = {")
        for col in p.columns:
            labels = labels_of(col.type)
            if labels is not None:
                w(f"    {col.name!r}: {labels!r},")
        w("}")
        w("WINNERS = {" + ", ".join(f"{a!r}: LABELS[{a + '.winner'!r}]" for a, _, _ in p.winners) + "}")
        w("PARAMS = {")
        for name, var, default, comment in p.params:
            w(f"    {name!r}: {default},  # {comment}")
        w("}")
        w(f"MODULES = {tuple(m for m, _, _ in p.enables)!r}")
        w(f"LEVELS = {tuple(sorted({l for _, _, l in p.enables if l}))!r}")
        w("import math as _math")
        w(_HELPERS)
        for n in sorted(tables(st.expr for st in p.body if not isinstance(st, Comment))):
            w(f"# round(2**15 cos(2 pi k / {n})), k = 0..{n - 1} (herbertc/theta.py)")
            w(f"_COS_{n} = {cos_table(n)!r}")
        w("")
        w("class _Params:")
        w("    __slots__ = (" + "".join(f"{v!r}, " for _, v, _, _ in p.params) + "".join(f"{v!r}, " for _, v, _ in p.enables) + ")")
        w("")
        w("")
        w("class _State:")
        w("    __slots__ = (" + "".join(f"{s.name!r}, " for s in p.state) + ")")
        w("")
        w("")
        w("class Circuit:")
        w(f'    """`{p.name}`: reset() then step(inputs) once per tick ({p.clock_hz:g} Hz)."""')
        w("")
        w("    def __init__(self, params=None, disabled=()):")
        w("        params = dict(params or {})")
        w("        unknown = set(params) - set(PARAMS)")
        w("        if unknown:")
        w("            raise KeyError(f'unknown parameters: {sorted(unknown)}')")
        w("        disabled = set(disabled)")
        w("        bad = disabled - set(MODULES) - set(LEVELS)")
        w("        if bad:")
        w("            raise KeyError(f'unknown modules or levels: {sorted(bad)}')")
        w("        P = self.P = _Params()")
        for name, var, default, _ in p.params:
            w(f"        P.{var} = params.get({name!r}, {default})")
        for mod, var, level in p.enables:
            cond = f"{mod!r} not in disabled" + (f" and {level!r} not in disabled" if level else "")
            w(f"        P.{var} = 1 if {cond} else 0")
        w("        self.S = _State()")
        w("        self._probe = ()")
        w("        self.reset()")
        w("")
        w("    def reset(self):")
        w("        S = self.S")
        for s in p.state:
            w(f"        S.{s.name} = {s.reset}  # {s.comment}")
        w("")
        w("    def step(self, inputs):")
        w('        """One tick in plain values: {sensor field: value} -> {actuator: value} (module docstring)."""')
        w("        return {a: decode(a, v) for a, v in self.step_codes(inputs).items()}")
        w("")
        w("    def winners(self):")
        w('        """{actuator: the label of the module(s) whose command reaches it on the last tick}."""')
        at = {c.name: i for i, c in enumerate(p.columns)}
        w("        probe = self._probe")
        w("        if not probe:  # before the first tick")
        w("            return {a: '' for a in WINNERS}")
        w("        return {" + ", ".join(f"{a!r}: WINNERS[{a!r}][probe[{at[a + '.winner']}]]" for a, _, _ in p.winners) + "}"
          if p.winners else "        return {}")
        w("")
        w("    def step_codes(self, inputs):")
        w('        """One tick in codes: inputs {sensor field: int} -> {actuator: command code}."""')
        w("        S, P = self.S, self.P")
        w("        get = inputs.get")
        for f, var, _ in p.inputs:
            w(f"        {var} = get({f!r}, 0)")
        for st in p.body:
            if isinstance(st, Comment):
                w(f"        # {st.text}")
            else:
                w(f"        {st.name} = {self.e(st.expr)}" + (f"  # {st.comment}" if st.comment else ""))
        w("        # commit registers")
        for state, local in p.commit:
            w(f"        S.{state} = {local}")
        probe = ", ".join((f"(int({v}) if {pr} else None)" if pr else f"int({v})") for pr, v in p.probes)
        w(f"        self._probe = ({probe}{',' if len(p.probes) == 1 else ''})")
        w("        return {" + ", ".join(f"{a!r}: int({v})" for a, v, _ in p.outputs) + "}")
        w("")
        w("    def probe(self):")
        w('        """Every traced wire of the last tick, in COLUMNS order, as codes (None: no packet)."""')
        w("        return self._probe")
        w("")
        w("")
        w("def decode(column, code):")
        w('    """A code of a trace column (an actuator, a sensor field, `ACTUATOR.winner`, ...) -> its plain value."""')
        w("    labels = LABELS.get(column)")
        w("    if labels is None or code is None:")
        w("        return code")
        w("    return labels[code] if 0 <= code < len(labels) else code")

        return "\n".join(L) + "\n"


def emit_python(prog: Program, source_files: list[str]) -> str:
    return PyPrinter(prog).module(source_files)
