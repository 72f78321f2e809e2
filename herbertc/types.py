"""The value types of .hb.  Every value is an integer at run time (docs/semantics.md):
bit 0/1; uN/sN two's complement of N bits; bits[N] an N-bit unsigned vector; an
enumeration the index of its label; a two-wire bundle two bits, first-declared wire
high (hand {open, close}: open = 0b10, close = 0b01, both = 0b11 "stay", 0b00 invalid).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

MAX_WIDTH = 32


@dataclass(frozen=True)
class Unit:
    """A count's physical meaning: dimension and the SI value of one count."""

    dimension: str  # "length" | "angle"
    scale: Fraction  # metres or radians per count
    written: str = field(default="", compare=False)  # as declared ("1.40625 deg"), for messages

    def __str__(self) -> str:
        return self.written or f"{float(self.scale):g} {'m' if self.dimension == 'length' else 'rad'}"


class Type:
    width: int = 1

    def is_int(self) -> bool:
        return False


@dataclass(frozen=True)
class BitT(Type):
    width: int = 1

    def __str__(self) -> str:
        return "bit"


@dataclass(frozen=True)
class IntT(Type):
    signed: bool
    width: int
    unit: Unit | None = None
    literal: bool = False  # an integer constant whose type is not fixed yet

    def is_int(self) -> bool:
        return True

    @property
    def lo(self) -> int:
        return -(1 << (self.width - 1)) if self.signed else 0

    @property
    def hi(self) -> int:
        return (1 << (self.width - 1)) - 1 if self.signed else (1 << self.width) - 1

    def fits(self, v: int) -> bool:
        return self.lo <= v <= self.hi

    def plain(self) -> "IntT":
        return IntT(self.signed, self.width)

    def __str__(self) -> str:
        if self.literal:
            return "integer constant"
        return f"{'s' if self.signed else 'u'}{self.width}"


@dataclass(frozen=True)
class BitsT(Type):
    width: int

    def __str__(self) -> str:
        return f"bits[{self.width}]"


@dataclass(frozen=True)
class EnumT(Type):
    name: str
    labels: tuple[str, ...]

    @property
    def width(self) -> int:  # type: ignore[override]
        return max(1, (len(self.labels) - 1).bit_length())

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class TwoWireT(Type):
    name: str
    wires: tuple[str, str]  # (high wire, low wire)
    width: int = 2

    def code(self, label: str) -> int | None:
        hi, lo = self.wires
        return {hi: 0b10, lo: 0b01, "stay": 0b11, "none": 0b00}.get(label)

    def wire_mask(self, wire: str) -> int:
        return 0b10 if wire == self.wires[0] else 0b01

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class GradedT(Type):
    """A graded command (TR 1151 §6.4): a fraction in [0, 1] in fixed point with `frac`
    fraction bits (one = 2**frac, held in frac + 1 bits), or, with `wires`, a dual unary
    bundle (L, R): L in the high frac + 1 bits, R in the low ones; direction D = L - R,
    strength S = L + R.  Operations: herbertc/graded.py and docs/semantics.md, "Graded values"."""

    frac: int = 15
    name: str = ""
    wires: tuple[str, str] | None = None

    @property
    def one(self) -> int:
        return 1 << self.frac

    @property
    def width(self) -> int:  # type: ignore[override]
        return (self.frac + 1) * (2 if self.wires else 1)

    def strength(self) -> "GradedT":
        return GradedT(self.frac)

    def __str__(self) -> str:
        if self.wires:
            return self.name
        return "graded" if self.frac == 15 else f"graded[{self.frac}]"


@dataclass(frozen=True)
class VectorT(Type):
    """A vector command (TR 1151 §6.4, potential fields and theta-space): magnitude m, a
    strength (graded, 15 fraction bits), and heading k, one of `heads` headings 2 pi k / heads
    counterclockwise from straight ahead: value = m << 16 | k.  herbertc/theta.py."""

    heads: int
    width: int = 32

    def __str__(self) -> str:
        return f"vector[{self.heads}]"


@dataclass(frozen=True)
class ThetaT(Type):
    """A theta-space preference pattern (TR 1151 §6.4, Arbib and House, figure 6-6): a rating
    of each of `heads` headings (2 pi j / heads counterclockwise from straight ahead), cell j
    an unsigned count 0..cmax in bits [j b, (j + 1) b), b = cell_bits = min(15, 60 // heads).
    herbertc/theta.py."""

    heads: int

    @property
    def cell_bits(self) -> int:
        return min(15, 60 // self.heads)

    @property
    def cmax(self) -> int:
        return (1 << self.cell_bits) - 1

    @property
    def width(self) -> int:  # type: ignore[override]
        return self.heads * self.cell_bits

    def __str__(self) -> str:
        return f"theta[{self.heads}]"


@dataclass(frozen=True)
class RecordT(Type):
    name: str
    fields: tuple[tuple[str, Type], ...]

    def field(self, name: str) -> Type | None:
        return dict(self.fields).get(name)

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class DurationT(Type):
    """Durations exist only at compile time and in the params struct (as ticks)."""

    def __str__(self) -> str:
        return "duration"


BIT = BitT()
TICKS = IntT(False, 32)


def parse_int_type(name: str) -> IntT | None:
    if len(name) >= 2 and name[0] in "us" and name[1:].isdigit() and not name[1:].startswith("0"):
        return IntT(name[0] == "s", int(name[1:]))
    return None


def int_type_for(value: int) -> IntT:
    """The narrowest type holding an untyped constant (unsigned if non-negative)."""
    if value >= 0:
        return IntT(False, max(1, value.bit_length()), literal=True)
    return IntT(True, max(2, (-value - 1).bit_length() + 1), literal=True)


def promote(a: IntT, b: IntT) -> IntT:
    """Arithmetic happens at the wider operand's width (signed if either is); it wraps."""
    if a.signed == b.signed:
        w = max(a.width, b.width)
    else:
        w = max(a.width + (0 if a.signed else 1), b.width + (0 if b.signed else 1))
    return IntT(a.signed or b.signed, min(w, MAX_WIDTH), a.unit or b.unit)


def wrap(value: int, t: Type) -> int:
    """Reduce an integer to a type's range (the one definition of overflow)."""
    w = t.width
    v = value & ((1 << w) - 1)
    if isinstance(t, IntT) and t.signed and v >> (w - 1):
        v -= 1 << w
    return v


def fmt_value(v: int, t: Type) -> str:
    """How a value appears in traces (CSV, VCD strings, plots)."""
    if isinstance(t, EnumT):
        return t.labels[v] if 0 <= v < len(t.labels) else str(v)
    if isinstance(t, TwoWireT):
        hi, lo = t.wires
        return {0b00: "none", 0b01: lo, 0b10: hi, 0b11: "stay"}.get(v, str(v))
    if isinstance(t, BitsT):
        return format(v, f"0{t.width}b")
    if isinstance(t, GradedT) and t.wires:  # the two unary bundles' counts, L:R
        return f"{v >> (t.frac + 1)}:{v & ((1 << (t.frac + 1)) - 1)}"
    if isinstance(t, VectorT):  # magnitude (counts of 2**15) at heading index
        return f"{v >> 16}@{v & 0xFFFF}"
    if isinstance(t, ThetaT):  # the cells, heading 0 first
        b = t.cell_bits
        return "/".join(str((v >> (j * b)) & t.cmax) for j in range(t.heads))
    return str(v)
