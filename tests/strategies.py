"""Random valid circuits for the differential tests (hypothesis), and the harness that
runs them: compile .hb text, run every backend, compare traces.

Not a test module; tests/test_backend_c*.py and tests/test_differential*.py import it.
"""
from __future__ import annotations

import io
import re
import shutil
import tempfile
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from herbertc.driver import compile_file
from herbertc.backend_c.build import unavailable
from herbertc.runtime.backends import make_controller
from herbertc.types import BitsT
from herbertc.wires import format_cell

REPO = Path(__file__).resolve().parent.parent
CIRCUITS = sorted((REPO / "circuits").glob("*.hb"))
STIMULI = sorted(p for p in (REPO / "circuits" / "stimuli").iterdir() if p.suffix in (".toml", ".csv"))
HAVE_CC = unavailable() is None


def compile_text(src: str, name: str = "t.hb", files: Mapping[str, str] | None = None):
    """The circuit of .hb source text (with the files it imports, name -> text, beside it);
    AssertionError with the diagnostics if it does not compile."""
    d = Path(tempfile.mkdtemp(prefix="hb-"))
    try:
        for other, text in (files or {}).items():
            (d / other).parent.mkdir(parents=True, exist_ok=True)
            (d / other).write_text(text, encoding="utf-8")
        path = d / name
        path.write_text(src, encoding="utf-8")
        res = compile_file(str(path))
        errors = {d.code for d in res.diags.items if d.is_error}
        if errors == {"E0411"}:  # long valve/augment chains over arrays: 2**n winner labels, which
            from hypothesis import reject  # check refuses (tests/bad/winners-1); not a case to compare
            reject()
        if not res.ok:
            raise AssertionError(f"circuit does not compile:\n{res.diags.render()}\n--- source ---\n{src}")
        return res.circuit
    finally:
        shutil.rmtree(d, ignore_errors=True)


def run_backend(circuit, backend: str, ticks: Iterable[Mapping[str, int]], params=None, disabled=()):
    ctl = make_controller(circuit, backend, params, disabled)
    outs, rows = [], []
    for inputs in ticks:
        outs.append(dict(ctl.step(inputs)))
        rows.append(tuple(ctl.probe()))
    return outs, rows


def first_difference(columns, a: Sequence[Sequence], b: Sequence[Sequence], names=("a", "b")) -> str | None:
    """A readable description of the first tick/wire where two traces differ, or None."""
    if len(a) != len(b):
        return f"{names[0]} has {len(a)} rows, {names[1]} {len(b)}"
    for t, (ra, rb) in enumerate(zip(a, b)):
        if tuple(ra) != tuple(rb):
            diffs = [f"{c.name}: {names[0]}={va!r} {names[1]}={vb!r}" for c, va, vb in zip(columns, ra, rb) if va != vb]
            return f"tick {t}: " + "; ".join(diffs[:6])
    return None


def csv_text(columns, rows) -> str:
    """What runtime/trace.write_csv writes (same code path: it is called on a temp file)."""
    from herbertc.runtime.trace import write_csv
    d = Path(tempfile.mkdtemp(prefix="hbtrace-"))
    try:
        write_csv(str(d / "t.csv"), columns, rows)
        return (d / "t.csv").read_text(encoding="utf-8")
    finally:
        shutil.rmtree(d, ignore_errors=True)


def stimulus_csv(changes: Sequence[tuple[int, Mapping[str, int]]], fields: Mapping[str, object]) -> str:
    """A CSV stimulus (runtime/stimulus.py format, also main.c's stdin) for a list of changes."""
    names = list(fields)
    out = io.StringIO()
    out.write("tick," + ",".join(names) + "\n")
    for tick, vals in changes:
        cells = []
        for n in names:
            if n not in vals:
                cells.append("")
            elif isinstance(fields[n], BitsT) or getattr(fields[n], "kind", None) == "bits":
                cells.append(f"0b{vals[n]:b}")  # bare 0/1 strings would be read as binary anyway
            else:
                cells.append(str(vals[n]))
        out.write(f"{tick}," + ",".join(cells) + "\n")
    return out.getvalue()


def stimuli_of(circuit_path: Path) -> list[Path]:
    stem = circuit_path.stem
    return [s for s in STIMULI if s.name.startswith(stem + "-")]


def fmt_row(values, types) -> str:
    return ",".join(format_cell(v, t) for v, t in zip(values, types))


# ====================================================================== random circuits
# A hypothesis strategy that writes random *valid* .hb source, type-directed: every
# expression is generated for a known type following passes/check_types.py's rules, so
# the front end accepts it (`Case.check()` asserts that); and a random stimulus.

from dataclasses import dataclass, field  # noqa: E402

from hypothesis import strategies as st  # noqa: E402

HB_KEYWORDS = set("""circuit clock import const param type sensor actuator signal monostable level module when
output mode let packets every phase once if then else and or not true false for set clear refractory retrig pulse
hold lock idle expire unit bits enum twowire record in stay none last suppress inhibit augment andnot
graded vector peak oversample
held rise fall count any all rotl rotr shl shr grow erode first min max abs m s ms min Hz ft cm mm deg rad""".split())
# Names that stress mangling: C keywords and library names, case twins, `_` twins, a very long name.
ODD_NAMES = ["int", "while", "static", "return", "main", "NULL", "errno", "INT64_MAX", "strlen", "a", "A",
             "x_y", "xy", "tick", "out", "p", "P", "S", "I", "step", "hb_add", "_lead", "self", "def", "None",
             "n" + "x" * 199, "n" + "x" * 198 + "y"]


@dataclass(frozen=True)
class T:
    """A value type as check_types sees it: kind bit | u | s | bits, width, unit flag."""
    kind: str
    w: int = 1
    unit: bool = False

    @property
    def lo(self) -> int:
        return -(1 << (self.w - 1)) if self.kind == "s" else 0

    @property
    def hi(self) -> int:
        return (1 << (self.w - 1)) - 1 if self.kind == "s" else (1 << self.w) - 1

    def hb(self) -> str:
        return {"bit": "bit", "u": f"u{self.w}", "s": f"s{self.w}", "bits": f"bits[{self.w}]"}[self.kind]

    @property
    def is_int(self) -> bool:
        return self.kind in ("u", "s")


BIT_T = T("bit")


def promote(a: T, b: T) -> T:
    if (a.kind == "s") == (b.kind == "s"):
        w = max(a.w, b.w)
    else:
        w = max(a.w + (0 if a.kind == "s" else 1), b.w + (0 if b.kind == "s" else 1))
    return T("s" if "s" in (a.kind, b.kind) else "u", min(w, 32), a.unit or b.unit)


@dataclass
class Case:
    src: str  # with `@NAME@` for the circuit name
    fields: dict  # sensor field -> T
    changes: list  # (tick, {field: value})
    ticks: int
    disabled: tuple = ()
    modules: tuple = ()
    files: dict = field(default_factory=dict)  # imported files: name -> source (a composed case)

    def source(self, name: str = "rnd") -> str:
        return self.src.replace("@NAME@", name)

    def inputs(self) -> list[dict[str, int]]:
        cur: dict[str, int] = {}
        out, k = [], 0
        for t in range(self.ticks):
            while k < len(self.changes) and self.changes[k][0] <= t:
                cur.update(self.changes[k][1])
                k += 1
            out.append(dict(cur))
        return out

    def stimulus_csv(self, only=None) -> str:
        """The stimulus as CSV; `only`: the circuit's fields (imported sensors nobody reads are dropped)."""
        fields = {f: (BitsT(t.w) if t.kind == "bits" else t) for f, t in self.fields.items() if only is None or f in only}
        return stimulus_csv([(t, {f: v for f, v in vals.items() if f in fields}) for t, vals in self.changes], fields)


class Gen:
    def __init__(self, draw):
        self.d = draw
        self.used: set[str] = set()
        self.n = 0
        self.clock = draw(st.sampled_from([10, 50, 100, 250, 1000]))
        self.tick_ms = 1000 // self.clock
        self.unit = draw(st.sampled_from(["1 deg", "0.25 in"]))
        self.atoms: list[tuple[str, T]] = []  # readable values at circuit scope
        self.dur_params: list[str] = []
        self.consts: set[str] = set()  # folded at compile time: not a run-time index
        self.lines: list[str] = []
        self.tap_points: dict[str, list[str]] = {}  # actuator -> modules with a node of their own (`ACT@M`)

    # -- basics ------------------------------------------------------------------
    def i(self, lo: int, hi: int) -> int:
        return self.d(st.integers(lo, hi))

    def p(self, prob: float) -> bool:
        return self.d(st.integers(0, 999)) < prob * 1000

    def pick(self, xs):
        return self.d(st.sampled_from(list(xs)))

    def name(self, base: str) -> str:
        if self.p(0.15):
            odd = self.pick(ODD_NAMES)
            if odd not in self.used and odd.lower() not in HB_KEYWORDS:
                self.used.add(odd)
                return odd
        self.n += 1
        nm = f"{base}{self.n}"
        self.used.add(nm)
        return nm

    def width(self, signed: bool = False) -> int:
        w = self.pick([1, 2, 3, 4, 5, 7, 8, 12, 16, 24, 31, 32])
        return max(w, 2) if signed else w

    def int_type(self) -> T:
        k = self.pick(["u", "s"])
        return T(k, self.width(k == "s"))

    def value_type(self) -> T:
        k = self.pick(["bit", "u", "s", "bits"])
        return BIT_T if k == "bit" else T(k, self.width(k == "s"))

    def lit(self, t: T) -> int:
        # not t.lo itself for signed types: check_types fits `-128`'s operand 128 to s8
        # before negating, so the most negative literal is rejected (reported to the lead)
        lo, hi = t.lo + (1 if t.kind == "s" else 0), t.hi
        return self.pick([lo, hi, 0, min(1, hi), max(lo, -1), self.i(lo, hi)])

    def dur(self, scope_params: list[str] = (), allow_param: bool = True) -> str:
        pool = list(self.dur_params) + list(scope_params)
        if allow_param and pool and self.p(0.3):
            return self.pick(pool)
        k = self.pick([1, 2, 3, 5, 8, 13, 30, self.i(1, 200)])
        return f"{k * self.tick_ms} ms"

    # -- expressions -----------------------------------------------------------------
    def atoms_of(self, scope, pred):
        return [(e, t) for e, t in self.atoms + scope if pred(t)]

    def int_expr(self, scope, depth: int) -> tuple[str, T]:
        atoms = self.atoms_of(scope, lambda t: t.is_int)
        if depth <= 0 or self.p(0.25):
            if atoms and self.p(0.85):
                return self.pick(atoms)
            b, _ = self.bit_expr(scope, 0)
            t = self.int_type()
            return f"{t.hb()}({b})", T(t.kind, t.w)
        form = self.i(0, 12)
        if form <= 2:
            (a, ta), (b, tb) = self.int_expr(scope, depth - 1), self.int_expr(scope, depth - 1)
            op = self.pick(["+", "-", "*", "/", "%", "&", "|", "^"])
            r = promote(ta, tb)
            if op in "*/%":
                r = T(r.kind, r.w, False)
            return f"({a} {op} {b})", r
        if form == 3:
            a, ta = self.int_expr(scope, depth - 1)
            op = self.pick(["+", "-", "*", "/", "%", "&", "|", "^"])
            # check_types fits the literal first, so `x * 2` counts as typed * typed: no unit
            return f"({a} {op} {self.lit(ta)})", ta if op in "+-&|^" else T(ta.kind, ta.w, False)
        if form == 4:
            a, ta = self.int_expr(scope, depth - 1)
            n = self.int_expr(scope, 0)[0] if self.p(0.5) else str(self.pick([0, 1, 3, 31, 62, 63, 64, 100]))
            return f"({a} {self.pick(['<<', '>>'])} {n})", ta
        if form == 5:
            a, ta = self.int_expr(scope, depth - 1)
            op = self.pick(["-", "~", "abs"])
            return (f"abs({a})" if op == "abs" else f"({op}{a})"), ta
        if form == 6:
            (a, ta), (b, tb) = self.int_expr(scope, depth - 1), self.int_expr(scope, depth - 1)
            return f"{self.pick(['min', 'max'])}({a}, {b})", promote(ta, tb)
        if form == 7:
            t = self.int_type()
            src = self.pick(["int", "bits", "bit"])
            if src == "int":
                a, ta = self.int_expr(scope, depth - 1)
                return f"{t.hb()}({a})", T(t.kind, t.w, ta.unit)
            a, _ = self.bits_expr(scope, depth - 1) if src == "bits" else self.bit_expr(scope, depth - 1)
            return f"{t.hb()}({a})", t
        if form == 8:
            v, tv = self.bits_expr(scope, depth - 1)
            return f"{self.pick(['count', 'first'])}({v})", T("u", max(1, tv.w.bit_length()))
        if form == 10:
            a, ta = self.int_expr(scope, depth - 1)
            return f"prev({a})", ta
        if form == 11 and self.tables:
            nm, n = self.pick(self.tables)
            return f"{nm}[{self.i(0, n - 1)}]", T("u", 8)
        if form == 9:
            c, _ = self.bit_expr(scope, depth - 1)
            (a, ta), (b, tb) = self.int_expr(scope, depth - 1), self.int_expr(scope, depth - 1)
            if self.p(0.3):  # the else-literal meets the *context's* type too: 0/1 fit every type
                return f"(if {c} then {a} else {self.pick([0, 1])})", ta
            return f"(if {c} then {a} else {b})", promote(ta, tb)
        return self.int_expr(scope, depth - 1)

    def bits_expr(self, scope, depth: int, w: int | None = None) -> tuple[str, T]:
        atoms = self.atoms_of(scope, lambda t: t.kind == "bits" and (w is None or t.w == w))
        if depth <= 0 or self.p(0.25):
            if atoms and self.p(0.85):
                return self.pick(atoms)
            ww = w or self.width()
            a, _ = self.int_expr(scope, 0)
            return f"bits{ww}({a})", T("bits", ww)
        form = self.i(0, 6)
        if form == 0:
            a, ta = self.bits_expr(scope, depth - 1, w)
            b, _ = self.bits_expr(scope, depth - 1, ta.w)
            return f"({a} {self.pick(['&', '|', '^'])} {b})", ta
        if form == 1:
            a, ta = self.bits_expr(scope, depth - 1, w)
            return f"({a} {self.pick(['&', '|', '^'])} {self.i(0, ta.hi)})", ta
        if form == 2:
            a, ta = self.bits_expr(scope, depth - 1, w)
            return f"(~{a})", ta
        if form == 3:
            a, ta = self.bits_expr(scope, depth - 1, w)
            n = self.int_expr(scope, 0)[0] if self.p(0.5) else str(self.pick([0, 1, -1, 2, ta.w, ta.w + 1, -40]))
            return f"{self.pick(['rotl', 'rotr', 'shl', 'shr'])}({a}, {n})", ta
        if form == 4:
            a, ta = self.bits_expr(scope, depth - 1, w)
            return f"{self.pick(['grow', 'erode'])}({a})", ta
        if form == 5:
            c, _ = self.bit_expr(scope, depth - 1)
            a, ta = self.bits_expr(scope, depth - 1, w)
            b, _ = self.bits_expr(scope, depth - 1, ta.w)
            return f"(if {c} then {a} else {b})", ta
        ww = w or self.width()
        a, _ = self.int_expr(scope, depth - 1)
        return f"bits{ww}({a})", T("bits", ww)

    def bit_expr(self, scope, depth: int) -> tuple[str, T]:
        atoms = self.atoms_of(scope, lambda t: t.kind == "bit")
        if depth <= 0 or self.p(0.2):
            if atoms and self.p(0.9):
                return self.pick(atoms)
            return self.pick(["true", "false"]), BIT_T
        form = self.i(0, 13)
        if form <= 2:
            (a, ta), (b, _) = self.int_expr(scope, depth - 1), self.int_expr(scope, depth - 1)
            op = self.pick(["==", "!=", "<", "<=", ">", ">="])
            if self.p(0.4):
                return f"({a} {op} {self.lit(ta)})", BIT_T
            return f"({a} {op} {b})", BIT_T
        if form == 3:
            a, b = self.bit_expr(scope, depth - 1)[0], self.bit_expr(scope, depth - 1)[0]
            return f"({a} {self.pick(['and', 'or', '&', '|', '^', '==', '!='])} {b})", BIT_T
        if form == 4:
            return f"(not {self.bit_expr(scope, depth - 1)[0]})", BIT_T
        if form == 5:
            src = self.pick(["bits", "int"])
            v, tv = self.bits_expr(scope, depth - 1) if src == "bits" else self.int_expr(scope, depth - 1)
            idx = self.int_expr(scope, 0)[0]
            if self.p(0.5) or idx in self.consts:
                idx = str(self.i(0, tv.w - 1))
            return f"{v}[{idx}]", BIT_T
        if form == 6:
            return f"{self.pick(['any', 'all'])}({self.bits_expr(scope, depth - 1)[0]})", BIT_T
        if form == 7:
            return f"held({self.bit_expr(scope, depth - 1)[0]}, {self.dur(self._scope_durs)})", BIT_T
        if form == 8:
            return f"{self.pick(['rise', 'fall'])}({self.bit_expr(scope, depth - 1)[0]})", BIT_T
        if form == 9:
            units = self.atoms_of(scope, lambda t: t.is_int and t.unit and t.w >= 4)
            if units:
                a, ta = self.pick(units)
                per = 1 if self.unit == "1 deg" else 4
                q = self.i(0, min(ta.hi, 1000) // per)  # a negative quantity is `-(q unit)`: q must fit
                unit = "deg" if per == 1 else "in"
                return f"({a} {self.pick(['<', '>', '==', '>='])} {q} {unit})", BIT_T
        if form == 10:
            c = self.bit_expr(scope, depth - 1)[0]
            return f"(if {c} then {self.bit_expr(scope, depth - 1)[0]} else {self.bit_expr(scope, depth - 1)[0]})", BIT_T
        if form == 11 and self.sensor_names:
            return f"updated({self.pick(self.sensor_names)})", BIT_T
        if form == 12:
            return f"prev({self.bit_expr(scope, depth - 1)[0]})", BIT_T
        return self.bit_expr(scope, depth - 1)

    sensor_names: list = []
    grids: set = set()

    _scope_durs: list = []

    def expr_of(self, t: T, scope, depth: int) -> str:
        if t.kind == "bit":
            return self.bit_expr(scope, depth)[0]
        if t.kind == "bits":
            return self.bits_expr(scope, depth, t.w)[0]
        return self.int_expr(scope, depth)[0]

    def mode_spec(self, scope, durs) -> str:
        self._scope_durs = durs
        s = f"{self.pick(['retrig', 'pulse'])} for {self.dur(durs)} set when {self.bit_expr(scope, 2)[0]}"
        if self.p(0.3):
            s += f" clear when {self.bit_expr(scope, 1)[0]}"
        if self.p(0.3):
            s += f" refractory {self.dur(durs)}"
        return s

    # -- declarations ----------------------------------------------------------------
    def sensors(self) -> dict[str, T]:
        fields: dict[str, T] = {}
        for _ in range(self.i(1, 5)):
            nm = self.name("sen")
            opts = ""
            if self.p(0.4):
                opts += f" @ {self.i(1, self.clock * 10) / 10:g} Hz"
            if self.p(0.25):
                fl = []
                for k in range(self.i(1, 3)):
                    fn = self.pick(["int", "A", "a", "x", f"f{k}"])
                    if fn in [f for f, _ in fl]:
                        fn = f"g{k}"
                    fl.append((fn, self.value_type()))
                self.lines.append(f"sensor {nm} : record {{ {', '.join(f'{f} : {t.hb()}' for f, t in fl)} }}{opts}")
                for f, t in fl:
                    self.atoms.append((f"{nm}.{f}", t))
                    fields[f"{nm}.{f}"] = t
                continue
            t = self.value_type()
            if t.is_int and t.w >= 4 and self.p(0.35):
                opts += f" unit {self.unit}"
                t = T(t.kind, t.w, True)
            self.lines.append(f"sensor {nm} : {t.hb()}{opts}")
            self.atoms.append((nm, t))
            self.sensor_names = self.sensor_names + [nm]
            fields[nm] = t
        return fields

    tables: list = []

    def globals(self) -> None:
        if self.p(0.3):  # a constant table (indexed by a constant)
            nm = self.name("TB")
            vals = [self.i(0, 255) for _ in range(self.i(1, 6))]
            self.lines.append(f"const {nm} : u8 = [{', '.join(map(str, vals))}]")
            self.tables = [(nm, len(vals))]
        for _ in range(self.i(0, 2)):
            t = self.int_type()
            nm = self.name("K")
            # non-negative: `const K : s8 = -5` is rejected as not computable (reported to the lead)
            self.lines.append(f"const {nm} : {t.hb()} = {max(0, self.lit(t))}")
            self.atoms.append((nm, t))
            self.consts.add(nm)
        for _ in range(self.i(0, 2)):
            nm = self.name("G")
            if self.p(0.5):
                t = self.pick([BIT_T, self.int_type()])
                v = self.i(0, 1) if t.kind == "bit" else self.lit(t)
                if self.p(0.3):  # a bit-vector parameter
                    t = T("bits", self.width())
                    v = self.i(0, (1 << t.w) - 1)
                self.lines.append(f"param {nm} : {t.hb()} = {v}")
                self.atoms.append((nm, t))
            else:
                self.lines.append(f"param {nm} = {self.dur(allow_param=False)}")
                self.dur_params.append(nm)

    def signals(self) -> None:
        if self.p(0.2):  # a 2-D signal array, bounds from named constants, read element by element
            nm, ka, kb = self.name("sar"), self.name("NA"), self.name("NB")
            na, nb = self.i(1, 3), self.i(1, 2)
            self.lines.append(f"const {ka} = {na}")
            self.lines.append(f"const {kb} = {nb + 1}")
            body = self.expr_of(T("u", 8), [], self.i(0, 2))
            self.lines.append(f"signal {nm}[ia in 0..{ka}, ja in 0..{kb} - 1] : u8 = u8(ia * {nb + 1} + ja) ^ {body}")
            self.atoms += [(f"{nm}[{i}][{j}]", T("u", 8)) for i in range(na + 1) for j in range(nb + 1)]
        for _ in range(self.i(0, 6)):
            nm = self.name("sig")
            t = self.value_type()
            body = self.expr_of(t, [], self.i(0, 4))
            if self.p(0.5):
                self.lines.append(f"signal {nm} : {t.hb()} = {body}")
                self.atoms.append((nm, t))
            elif not t.is_int:  # untyped bit / bits[N]: the expression's type
                self.lines.append(f"signal {nm} = {body}")
                self.atoms.append((nm, t))
            else:  # untyped integer: the expression's type, unit included
                e, te = self.int_expr([], self.i(1, 4))
                self.lines.append(f"signal {nm} = {e}")
                self.atoms.append((nm, T(te.kind, te.w, te.unit)))

    # -- graded values (§6.4) ------------------------------------------------------------
    def strength_expr(self, scope, depth: int, n: int) -> str:
        """A strength of graded[n]: fractions, frac(), saturating + -, products, min/max, if."""
        if depth <= 0 or self.p(0.3):
            form = self.i(0, 3)
            if form == 0:
                return self.pick(["0", "1", "0.5", f"0.{self.i(0, 9999):04d}", f"{self.i(0, 1)}.0"])
            a, b = self.int_expr(scope, 0)[0], self.int_expr(scope, 0)[0]
            return f"frac({a}, {b})"
        form = self.i(0, 6)
        if form <= 2:
            a, b = self.strength_expr(scope, depth - 1, n), self.strength_expr(scope, depth - 1, n)
            return f"({a} {self.pick(['+', '-', '*'])} {b})"
        if form == 3:
            a, b = self.strength_expr(scope, depth - 1, n), self.strength_expr(scope, depth - 1, n)
            return f"{self.pick(['min', 'max'])}({a}, {b})"
        if form == 4:
            c = self.bit_expr(scope, depth - 1)[0]
            return f"(if {c} then {self.strength_expr(scope, depth - 1, n)} else {self.strength_expr(scope, depth - 1, n)})"
        if form == 5 and self.duals.get(n):
            tn, wires = self.pick(self.duals[n])
            d = self.dual_expr(scope, depth - 1, tn, wires, n)
            return f"strength({d})" if self.p(0.5) else f"({d}).{self.pick(wires)}"
        return f"prev({self.strength_expr(scope, depth - 1, n)})"

    def dual_expr(self, scope, depth: int, tn: str, wires: list[str], n: int) -> str:
        form = self.i(0, 4) if depth > 0 else self.i(0, 2)
        s = lambda: self.strength_expr(scope, max(depth - 1, 0), n)  # noqa: E731
        if form <= 1:
            return f"{wires[form]}({s()})"
        if form == 2:
            return f"{tn}({s()}, {s()})"
        return self.if_or_prev(scope, depth, form == 3, lambda: self.dual_expr(scope, depth - 1, tn, wires, n))

    duals: dict = {}  # resolution -> [(type name, bundles)] of the graded dual types declared so far

    def actuator(self) -> dict:
        nm = self.name("act")
        kind = self.pick(["enum", "twowire", "bit", "int", "graded", "vector"])
        a = {"name": nm, "kind": kind, "full": [], "one": {}, "labels": []}
        if kind == "vector" and self.p(0.5):  # a theta-space pattern (figure 6-6)
            kind = a["kind"] = "theta"
            a.update(heads=self.pick([4, 8, 12, 16, 20]))
            a["type"] = f"theta[{a['heads']}]"
            idle = self.pick(["0", "last"])
        elif kind == "vector":  # §6.4: potential-field vectors and theta-space
            a.update(heads=self.pick([4, 8, 12, 16, 36]))
            a["type"] = f"vector[{a['heads']}]"
            idle = self.pick(["0", "last"])
        elif kind == "graded":
            n = self.pick([1, 4, 8, 15, 15])
            a["n"] = n
            if self.p(0.6):
                tn, wires = self.name("Gd"), [self.name("b"), self.name("b")]
                self.lines.append(f"type {tn} = graded[{n}] {{ {wires[0]}, {wires[1]} }}")
                self.duals = {**self.duals, n: self.duals.get(n, []) + [(tn, wires)]}
                a.update(type=tn, wires=wires, dual=True)
            else:
                a.update(type=self.pick([f"graded[{n}]"] + (["graded"] if n == 15 else [])), dual=False)
            idle = self.pick(["0", "last"])
        elif kind == "enum":
            tn = self.name("E")
            labels = [self.name("l") for _ in range(self.i(2, 5))]
            self.lines.append(f"type {tn} = enum {{ {', '.join(labels)} }}")
            a.update(type=tn, labels=labels)
            idle = self.pick(labels + ["last"])
        elif kind == "twowire":
            tn = self.name("W")
            wires = [self.name("w"), self.name("w")]
            self.lines.append(f"type {tn} = twowire {{ {wires[0]}, {wires[1]} }}")
            a.update(type=tn, labels=wires + ["stay", "none"], wires=wires)
            a["one"] = {wires[0]: [], wires[1]: []}
            idle = self.pick(a["labels"] + ["last"])
        elif kind == "bit":
            a["type"] = "bit"
            idle = self.pick(["0", "1", "last"])
        else:
            t = self.int_type()
            a.update(type=t.hb(), t=t)
            idle = self.pick([str(max(0, t.lo)), str(t.hi), "last"])
        opts = f" idle {idle}"
        if self.p(0.4):
            opts += f" expire {self.dur()}"
        self.lines.append(f"actuator {nm} : {a['type']}{opts}")
        return a

    def fused_expr(self, scope, depth: int, kind: str, heads: int) -> str:
        """A vector[heads] command (vec) or a theta[heads] pattern (cosine, pattern), if, prev;
        a heading or a rating that folds to a constant stays in range (E0203 otherwise)."""
        form = self.i(0, 3) if depth > 0 else self.i(0, 1)
        if form == 0 or form == 1 and kind == "vector":
            k = str(self.i(0, heads - 1)) if self.p(0.3) else f"(u16(abs({self.int_expr(scope, 1)[0]})) % {heads})"
            return f"{'vec' if kind == 'vector' else 'cosine'}({self.strength_expr(scope, max(depth - 1, 0), 15)}, {k})"
        if form == 1:
            cmax = (1 << min(15, 60 // heads)) - 1

            def rating() -> str:  # clamped at run time
                if self.p(0.6):
                    return str(self.i(0, cmax))
                e = f"u16(abs({self.int_expr(scope, 1)[0]}))"
                return f"min({e}, {cmax})" if self.p(0.5) else f"({e} % {cmax + 1})"
            return f"pattern({', '.join(rating() for _ in range(heads))})"
        return self.if_or_prev(scope, depth, form == 2, lambda: self.fused_expr(scope, depth - 1, kind, heads))

    def if_or_prev(self, scope, depth: int, branch: bool, again) -> str:
        """`(if c then X else Y)` or `prev(X)`, X and Y drawn by `again()`."""
        if branch:
            return f"(if {self.bit_expr(scope, depth - 1)[0]} then {again()} else {again()})"
        return f"prev({again()})"

    def output_expr(self, a: dict, scope, wire: str | None) -> str:
        if a["kind"] in ("vector", "theta"):
            return self.fused_expr(scope, self.i(0, 3), a["kind"], a["heads"])
        if a["kind"] == "graded":
            if a["dual"]:
                return self.dual_expr(scope, self.i(0, 3), a["type"], a["wires"], a["n"])
            return self.strength_expr(scope, self.i(0, 3), a["n"])
        if wire is not None or a["kind"] == "bit":
            return self.bit_expr(scope, self.i(0, 3))[0]
        if a["kind"] == "int":
            return self.int_expr(scope, self.i(0, 4))[0]
        labels = a["labels"]

        def lab() -> str:
            x = self.pick(labels)
            return f"{a['type']}.{x}" if self.p(0.2) else x
        if self.p(0.4):
            return lab()
        e = lab()
        for _ in range(self.i(1, 3)):
            e = f"(if {self.bit_expr(scope, 2)[0]} then {lab()} else {e})"
        return e

    def module(self, targets: list[tuple[dict, str | None]], level_modules: list) -> tuple[str, list[str]]:
        """One module (maybe an array) driving actuators (or one wire of one); returns (ref, element names)."""
        nm = self.name("m")
        array = None
        wire = targets[0][1]
        if wire is None and len(targets) == 1 and self.p(0.15):
            array = self.i(1, 3)
        scope: list[tuple[str, T]] = []
        durs: list[str] = []
        body: list[str] = []
        own = targets[0][0]
        if len(targets) == 1 and wire is None and own["kind"] in ("int", "bit") and self.p(0.3):
            scope.append((f"prev({own['name']})", own["t"] if own["kind"] == "int" else BIT_T))  # its own last command
        if self.p(0.3):
            pd = self.name("pd")
            body.append(f"param {pd} = {self.dur(allow_param=False)}")
            durs.append(pd)
        if self.p(0.2):
            pi = self.name("pi")
            t = self.int_type()
            body.append(f"param {pi} : {t.hb()} = {self.lit(t)}")
            scope.append((pi, t))
        self._scope_durs = durs
        for _ in range(self.i(0, 2)):
            ln = self.name("let")
            t = self.value_type()
            body.append(f"let {ln} : {t.hb()} = {self.expr_of(t, scope, self.i(0, 3))}")
            scope.append((ln, t))
        peak = len(targets) == 1 and wire is None and own["kind"] == "graded" and not own["dual"] \
            and own["n"] == 15 and self.p(0.8)
        if peak:  # a peak-follower mode memory (§6.4): its output is a strength, read in the output
            u = f"max(frac({self.int_expr(scope, 0)[0]}, {self.int_expr(scope, 0)[0]}), {self.strength_expr(scope, 1, 15)})"
            clear = f" clear when {self.bit_expr(scope, 1)[0]}" if self.p(0.3) else ""
            body.append(f"mode peak for {self.dur(durs)} set when {u}{clear}")
        elif self.p(0.4):
            body.append(f"mode {self.mode_spec(scope, durs)}")
            scope.append(("mode", BIT_T))
        self._scope_durs = durs
        when = self.bit_expr(scope, self.i(0, 3))[0] if self.p(0.85) else None
        if array is not None:
            idx = f"((u8({self.bit_expr(scope, 0)[0]}) << ix) > u8({self.bit_expr(scope, 0)[0]}))"
            when = f"({when} or {idx})" if when else idx
        if when:
            body.append(f"when {when}")
        r = self.i(0, 9)
        if r <= 1:
            every = self.i(2, 12)
            ph = f" phase {self.i(0, every - 1) * self.tick_ms} ms" if self.p(0.5) else ""
            body.append(f"packets every {every * self.tick_ms} ms{ph}")
        elif r == 2:
            body.append("packets once")
        if peak:
            body.append(f"output min(mode, {self.output_expr(own, scope, wire)})")
        elif len(targets) == 1:
            body.append(f"output {self.output_expr(targets[0][0], scope, wire)}")
        else:
            body += [f"output {a['name']} = {self.output_expr(a, scope, None)}" for a, _ in targets]
        self._scope_durs = []  # the module's duration params end with it: held() outside reads none of them
        head = f"module {nm}" + (f"[ix in 0..{array}]" if array is not None else "")
        names = [f"{nm}[{k}]" for k in range(array + 1)] if array is not None else [nm]
        if array is not None and self.p(0.4):  # a 2-D array (figure 4-13), arbitrated as a whole
            rows = self.i(1, 2)
            head = f"module {nm}[ix in 0..{array}, jx in 0..{rows}]"
            names = [f"{nm}[{k}][{j}]" for k in range(array + 1) for j in range(rows + 1)]
            self.grids = self.grids | {nm}
        target = ", ".join(a["name"] + (f".{w}" if w else "") for a, w in targets)
        level_modules.append(f"{head} -> {target} {{\n  " + "\n  ".join(body) + "\n}")
        return nm, names

    # -- arbitration -----------------------------------------------------------------
    def split(self, items: list, k: int) -> list[list]:
        """items in k non-empty consecutive parts."""
        if k <= 1:
            return [items]
        cuts = sorted(self.d(st.lists(st.integers(1, len(items) - 1), min_size=k - 1, max_size=k - 1, unique=True)))
        bounds = [0, *cuts, len(items)]
        return [items[bounds[j]:bounds[j + 1]] for j in range(k)]

    def tree(self, items: list[tuple[str, bool]]) -> str:
        """An arbitration expression over same-typed sources; items are (text, group) where a
        group (`m[0..2]`, with its elements in chain order) stands for several sources."""
        if len(items) == 1:
            return items[0][0]
        ops = ["chain", "chain", "suppress", "inhibit", "lock", "andnot"]
        if getattr(self, "_graded", False):  # valves mix: no lock, no wires to clear
            ops = ["chain", "chain", "valve", "suppress", "inhibit"]
        if getattr(self, "_or_ok", True):  # augment ORs wires: never enumerations (E0201)
            ops.append("augment")
        op = self.pick(ops)
        if any(text in self.grids for text, _ in items):
            op = "chain"  # a 2-D array stands for all its elements: only a chain keeps the count
        if op == "chain":
            parts = self.split(items, self.i(2, len(items)))
            terms = [self.term(pt) for pt in parts]
            return " > ".join(terms)
        if op == "augment":
            parts = self.split(items, self.i(2, len(items)))
            args = [self.term(pt) for pt in parts]
            extra = f", hold {self.dur()}" if self.p(0.3) else ""
            if getattr(self, "_graded", False) and self.p(0.4):  # §6.4's k-times oversampled cluster
                extra += f", oversample {self.i(1, 12)}"
            return f"augment({', '.join(args)}{extra})"
        parts = self.split(items, 2)
        a, b = (self.term(pt) for pt in parts)
        if op == "lock":  # Brooks' packet model
            return f"suppress({a}, {b}, lock {self.dur()})"
        extra = ""
        if op == "suppress" and self.p(0.3) and not getattr(self, "_graded", False):
            extra = f", lock {self.dur()}"
        elif self.p(0.3):
            extra = f", hold {self.dur()}"
        return f"{op}({a}, {b}{extra})"

    def term(self, part: list[tuple[str, object]]) -> str:
        """A chain term / call argument standing for exactly one source.  A lone group
        (`m[0..2]`) would still expand into several arguments, even in parentheses, so it is
        spelt out as a chain."""
        if len(part) == 1 and part[0][0] in self.grids:
            return part[0][0]
        if len(part) == 1 and part[0][1]:
            return "(" + " > ".join(part[0][1]) + ")"
        t = self.tree(part)
        if len(part) == 1 or t.startswith(("suppress(", "inhibit(", "augment(", "andnot(", "valve(")) and _balanced_call(t):
            return t
        return f"({t})"

    def arbitration(self, a: dict, full: list[tuple[str, list[str]]]) -> str | None:
        """The arbitration statement(s) for actuator a; None when one module drives it implicitly."""
        self._or_ok = a["kind"] in ("bit", "twowire", "graded")  # augment ORs wires (on graded: a cluster)
        self._graded = a["kind"] == "graded"
        ones = [(nm, w) for w, mods in a["one"].items() for nm in mods]
        if len(full) == 1 and not ones and len(full[0][1]) == 1 and self.p(0.5):
            return None
        hold = f" hold {self.dur()}" if self.p(0.3) else ""
        if a["kind"] in ("vector", "theta"):
            return f"{a['name']} <- {self.vector_tree(full, a['kind'] == 'theta')}{hold}"
        if a["kind"] == "twowire" and self.p(0.3):
            # split bundle: each wire its own network of one-wire modules and wire taps
            w1, w2 = a["wires"]
            fixed: dict[str, list[tuple[str, object]]] = {w1: [(nm, None) for nm in a["one"][w1]],
                                                          w2: [(nm, None) for nm in a["one"][w2]]}
            if any(base in self.grids for base, _ in full):
                return self._whole(a, full, ones, hold)
            for base, elems in full:
                for e in elems:  # a full module enters one wire's network through a tap `m.WIRE`
                    w = self.pick([w1, w2])
                    fixed[w].append((f"{e}.{w}", None))
            if not fixed[w1] or not fixed[w2]:
                return self._whole(a, full, ones, hold)
            order = {w: self.d(st.permutations(fixed[w])) for w in (w1, w2)}
            return "\n".join(f"{a['name']}.{w} <- {self.tree(list(order[w]))}{hold}" for w in (w1, w2))
        return self._whole(a, full, ones, hold)

    def vector_tree(self, full, pattern: bool = False) -> str:
        """vsum() / theta() over the modules (an array as one argument standing for all its
        elements), maybe nested; one source alone drives the actuator directly."""
        args: list[str] = []
        for base, elems in full:
            if len(elems) > 1 and (base in self.grids or self.p(0.5)):
                args.append(base)
            else:
                args += list(elems)
        if sum(len(elems) for _, elems in full) == 1:
            return args[0]

        def build(xs: list[str]) -> str:
            if len(xs) >= 4 and self.p(0.4):
                cut = self.i(2, len(xs) - 2)
                xs = [build(xs[:cut])] + xs[cut:]
            extra = f", hold {self.dur()}" if self.p(0.3) else ""
            return f"{'theta' if pattern else self.pick(['vsum', 'theta'])}({', '.join(xs)}{extra})"
        return build(list(self.d(st.permutations(args))))

    def _whole(self, a: dict, full, ones, hold: str) -> str:
        items: list[tuple[str, bool]] = []
        for base, elems in full:
            if base in self.grids:
                items.append((base, list(elems)))  # row-major: the order `rotate <- base` gives
                continue
            if len(elems) > 1 and self.p(0.5):
                k = len(elems) - 1
                form = self.i(0, 2)
                order = list(range(k + 1)) if form == 0 else list(range(k, -1, -1)) if form == 1 else \
                    list(self.d(st.permutations(list(range(k + 1)))))
                sel = f"{base}[0..{k}]" if form == 0 else f"{base}[{k}..0]" if form == 1 else \
                    f"{base}[{', '.join(map(str, order))}]"
                items.append((sel, [f"{base}[{j}]" for j in order]))
            else:
                items += [(e, None) for e in elems]
        items = list(self.d(st.permutations(items)))
        parts = self.split(items, self.i(1, min(3, len(items))))
        subtrees = [self.term(pt) if len(parts) > 1 or ones else self.tree(pt) for pt in parts]
        terms = subtrees[:-1] + [nm for nm, _ in ones]
        terms = list(self.d(st.permutations(terms))) + [subtrees[-1]]
        # every term but the last dominates a node; a plain module (or element) can be tapped
        self.tap_points[a["name"]] = [t for t in terms[:-1] if re.fullmatch(r"\w+(\[\d+\])?", t)]
        return f"{a['name']} <- {' > '.join(terms)}{hold}"


def _balanced_call(t: str) -> bool:
    """True if t is one call `f(...)` (its first parenthesis closes at the end)."""
    depth = 0
    for k, ch in enumerate(t):
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and ch == ")":
            return k == len(t) - 1
    return False


@dataclass
class Part:
    """One file's share of a random circuit: its lines, sensor fields, modules and levels,
    and the actuators whose whole-bundle chain a later level may add to (`<+`)."""
    lines: list
    fields: dict
    modules: list
    levels: list
    chains: dict
    acts: list


def _subsystem(g: Gen, header: list[str]) -> Part:
    """Sensors, constants, monostables, signals, actuators, modules, levels and their
    arbitration: a circuit that checks alone (or, after an import, with what it imports)."""
    g.lines = list(header)
    fields = g.sensors()
    g.globals()
    monos = [g.name("mono") for _ in range(g.i(0, 2))]
    g.atoms += [(m, BIT_T) for m in monos]
    mono_arrays = []
    if g.p(0.25):  # an array of monostables, read element by element
        nm, n = g.name("mar"), g.i(1, 3)
        mono_arrays.append((nm, n))
        g.atoms += [(f"{nm}[{k}]", BIT_T) for k in range(n + 1)]
    g.signals()
    acts = [g.actuator() for _ in range(g.i(1, 3))]
    taps = []
    for a in acts:  # a monostable set from a command on a wire (a tap): a register, so never a cycle
        if g.p(0.25):
            nm = g.name("tap")
            read = _tap_read(g, a, a["name"])
            taps.append(f"monostable {nm} for {g.dur()} set when {read}")
            g.atoms.append((nm, BIT_T))
    levels: dict[str | None, list[str]] = {None: []}
    level_names = [g.name("L") for _ in range(g.i(0, 2))]
    for ln in level_names:
        levels[ln] = []
    modules: list[str] = []
    arbs: list[str] = []
    chains: dict[str, tuple[dict, list[str]]] = {}  # actuator -> (it, the modules of its whole-bundle chain)
    full: dict[str, list] = {a["name"]: [] for a in acts}
    for a in acts:
        for _ in range(g.i(1, 3)):
            full[a["name"]].append(g.module([(a, None)], levels[g.pick([None] + level_names)]))
    if len(acts) >= 2 and g.p(0.3):  # one module driving two actuators (trace columns `m>act`)
        a1, a2 = g.d(st.permutations(acts))[:2]
        ref = g.module([(a1, None), (a2, None)], levels[g.pick([None] + level_names)])
        full[a1["name"]].append(ref)
        full[a2["name"]].append(ref)
    for a in acts:
        if a["kind"] == "twowire":
            for w in a["wires"]:
                for _ in range(g.i(0, 1)):
                    nm, names = g.module([(a, w)], levels[g.pick([None] + level_names)])
                    a["one"][w].append(nm)
                    modules += names
        modules += [m for _, names in full[a["name"]] for m in names if m not in modules]
        stmt = g.arbitration(a, full[a["name"]])
        if stmt:
            arbs.append(stmt)
        if a["kind"] not in ("vector", "theta") and (stmt is None or stmt.startswith(f"{a['name']} <- ")):  # vectors: no `<+`
            chains[a["name"]] = (a, [e for _, el in full[a["name"]] for e in el]
                                 + [nm for w in a["one"].values() for nm in w])
    for a in acts:  # a node tap `ACT@M`, read directly by a module of its own actuator (nobody reads
        pts = g.tap_points.get(a["name"], [])  # that one back: no cycle) or through a monostable
        if pts and g.p(0.5):
            pt = f"{a['name']}@{g.pick(pts)}"
            read = _tap_read(g, a, pt)
            if g.p(0.5):
                nm = g.name("ntap")
                g.lines.append(f"monostable {nm} for {g.dur()} set when {read}")
                g.atoms.append((nm, BIT_T))
            else:  # its own actuator, the tap's type: the value itself, tick by tick
                act, nm = g.name("nta"), g.name("ntm")
                g.lines.append(f"actuator {act} : {a['type']} idle last")
                g.lines.append(f"module {nm} -> {act} {{ {f'when {read} ' if g.p(0.5) else ''}output {pt} }}")
                modules.append(nm)
    for m in monos:
        g.lines.append(f"monostable {m} {g.mode_spec([], [])}")
    for nm, n in mono_arrays:
        g.lines.append(f"monostable {nm}[jx in 0..{n}] {g.mode_spec([], [])}")
    g.lines += taps
    for ln, mods in levels.items():
        if ln is None:
            g.lines += mods
        elif mods:
            g.lines.append(f"level {ln} {{\n" + "\n".join(mods) + "\n}")
    g.lines += arbs
    return Part(g.lines, fields, modules, [ln for ln in level_names if levels[ln]], chains, acts)


def _tap_read(g: Gen, a: dict, read: str) -> str:
    """A bit over the value on an actuator's wire or a node tap (`rotate@flip`)."""
    if a["kind"] == "enum":
        return f"{read} == {a['type']}.{g.pick(a['labels'])}"
    if a["kind"] == "twowire":
        return f"({read}).{g.pick(a['wires'])}" if "@" in read else f"{read}.{g.pick(a['wires'])}"
    if a["kind"] == "bit":
        return f"rise({read} == 1)"
    if a["kind"] == "graded":
        return f"strength({read}) > 0.5" if a["dual"] else f"{read} >= 0.25"
    if a["kind"] == "vector":
        return f"({read}).mag >= 0.25" if "@" in read else f"{read}.mag >= 0.25"
    if a["kind"] == "theta":
        return f"argmax({read}) == {g.i(0, a['heads'] - 1)}" if g.p(0.5) else f"cell({read}, {g.i(-1, a['heads'])}) > 2"
    return f"{read} != {max(0, a['t'].lo)}"


def _add_level(g: Gen, chains: dict, part: Part) -> None:
    """A level added to an existing chain (`<+`, subsumption by addition), maybe one an
    imported file declared."""
    a, chain = chains[g.pick(sorted(chains))]
    ln = g.name("Add")
    mods: list[str] = []
    base, names = g.module([(a, None)], mods)
    new = names[0] if len(names) == 1 else base if base in g.grids else f"{base}[0..{len(names) - 1}]"
    where = g.pick(["", "", " above", " below"])
    if where:
        pt = g.pick(chain)
        where += " " + (pt.split("[")[0] if pt.count("[") > 1 else pt)  # a grid: named as a whole
    kind = g.pick(["", "", " as suppressor", " as inhibitor"])
    hold = f" hold {g.dur()}" if g.p(0.3) else ""
    part.lines.append(f"level {ln} {{\n" + "\n".join(mods) + "\n}")
    part.lines.append(f"{a['name']} <+ {new}{where}{kind}{hold}")
    part.modules += names
    part.levels.append(ln)


LIB = "dev"  # the imported file of a composed case: `circuit dev` in dev.hb


@st.composite
def cases(draw, ticks: int = 1000) -> Case:
    """A random valid circuit (source with @NAME@ for its name) and a stimulus of `ticks` ticks.
    About a third are composed of two files: dev.hb (a subsystem: devices, signals, modules,
    arbitration; it checks alone) and the root, which imports it, reads its signals (a name
    both files declare is written `dev::name` for the imported one), adds its own devices and
    modules and may insert a level into dev.hb's chains."""
    g = Gen(draw)
    head = ["circuit @NAME@", f"clock {g.clock} Hz"]
    files: dict[str, str] = {}
    lib: Part | None = None
    if g.p(0.3):
        lib = _subsystem(g, [f"circuit {LIB}", f"clock {g.clock} Hz"])
        files[f"{LIB}.hb"] = "\n".join(lib.lines) + "\n"
        head.append(f'import "{LIB}.hb"')
        twins = [(nm, t) for nm, t in g.atoms if nm.startswith("sig") and not t.unit]
        if twins and g.p(0.6):  # the same signal name in both files: the root's own, and dev::NAME
            nm, t = g.pick(twins)
            g.atoms = [(e, te) for e, te in g.atoms if e != nm] + [(f"{LIB}::{nm}", t)]
            head.append(f"signal {nm} : {t.hb()} = {g.expr_of(t, [], g.i(0, 2))}")
            g.atoms.append((nm, t))
    root = _subsystem(g, head)
    chains = dict(root.chains)
    if lib is not None:
        chains.update(lib.chains)
    if chains and g.p(0.35 if lib is None else 0.6):
        _add_level(g, chains, root)
    fields = dict(root.fields)
    modules = list(root.modules)
    levels = list(root.levels)
    if lib is not None:  # imported sensors nobody reads are dropped (prune_unused): never in the stimulus
        fields = {**lib.fields, **fields}
        modules = lib.modules + modules
        levels = lib.levels + levels
    # stimulus
    names = list(fields)
    changes = []
    tick = 0
    for _ in range(g.i(1, 40)):
        vals = {}
        for f in g.d(st.lists(st.sampled_from(names), min_size=1, max_size=len(names), unique=True)):
            vals[f] = g.lit(fields[f])
        changes.append((tick, vals))
        tick += g.pick([1, 2, 5, 17, 50, g.i(1, 200)])
        if tick >= ticks:
            break
    disabled = tuple(sorted(set(g.d(st.lists(st.sampled_from(modules + levels), max_size=2))))) if g.p(0.2) else ()
    return Case("\n".join(root.lines) + "\n", fields, changes, ticks, disabled, tuple(modules), files)


def synthetic_changes(circuit, ticks: int = 600, seed: int = 1) -> list[tuple[int, dict[str, int]]]:
    """A seeded random stimulus for any circuit (extremes favoured), for circuits without
    a hand-written one in circuits/stimuli/ and as extra coverage for those with one."""
    import random
    from herbertc.interface_of import interface
    from herbertc.runtime.stimulus import _range, fields_of
    rnd = random.Random(f"{circuit.name}:{seed}")
    fields = fields_of(interface(circuit))
    changes, t = [], 0
    while t < ticks:
        vals = {}
        for f, pt in fields.items():
            if rnd.random() < 0.5:
                lo, hi = _range(pt)
                vals[f] = rnd.choice([lo, hi, 0, min(1, hi), rnd.randint(lo, hi), rnd.randint(lo, hi)])
        changes.append((t, vals))
        t += rnd.choice([1, 3, 10, 40, 120])
    return changes
