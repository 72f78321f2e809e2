"""Graded values (TR 1151 §6.4): the reference meaning of every operation, bit for bit.

A strength is an integer count c in 0..ONE, ONE = 2**N (N fraction bits, `graded[N]`,
default 15), standing for the fraction c / ONE.  A dual bundle (`graded {left, right}`)
packs the two unary bundles' fractions L and R, each a strength: value = L << (N + 1) | R.
Every operation is exact integer arithmetic followed by a clamp into 0..ONE (saturation
is the only definition of overflow); products round toward zero (floor: both factors are
non-negative).  docs/semantics.md, "Graded values", is the same text as a table; the
reference evaluator and nodes.KINDS' graded `evaluate` call these functions, the
generated code is lowered independently (lower.py) and the differential tests hold the
two to each other.
"""
from __future__ import annotations

from fractions import Fraction

from .types import GradedT

MAX_FRAC = 15  # the product of two strengths must fit 31 bits (2**30 at N = 15)


def clamp(v: int, one: int) -> int:
    return min(max(v, 0), one)


def mul(a: int, b: int, n: int) -> int:
    """a * b: the product of two strengths, floor((a * b) / 2**N)."""
    return (a * b) >> n


def add(a: int, b: int, n: int) -> int:
    """a + b, saturating at one."""
    return clamp(a + b, 1 << n)


def sub(a: int, b: int, n: int) -> int:
    """a - b, saturating at zero."""
    return clamp(a - b, 1 << n)


def binop(op: str, a: int, b: int, n: int) -> int:
    arith = {"+": add, "-": sub, "*": mul}.get(op)
    if arith is not None:
        return arith(a, b, n)
    return {"==": a == b, "!=": a != b, "<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[op]


def frac(a: int, b: int, n: int) -> int:
    """frac(a, b): the integer ratio a / b as a strength, floor(a * 2**N / b) clamped into
    0..ONE (a <= 0 or b <= 0 gives 0).  The product is exact (Python integers; 64-bit in C)."""
    if a <= 0 or b <= 0:
        return 0
    return min((a << n) // b, 1 << n)


def counts(x: Fraction, n: int) -> int:
    """A fraction literal (0.25) in counts: round half up to the nearest count."""
    return int((x * (1 << n) + Fraction(1, 2)) // 1)


# ------------------------------------------------------------------ dual bundles
def pack(l: int, r: int, n: int) -> int:
    return (l << (n + 1)) | r


def unpack(v: int, n: int) -> tuple[int, int]:
    return v >> (n + 1), v & ((1 << (n + 1)) - 1)


def strength(v: int, t: GradedT) -> int:
    """S = L + R (clamped to one) of a dual bundle; a scalar is its own strength."""
    if not t.wires:
        return v
    l, r = unpack(v, t.frac)
    return clamp(l + r, t.one)


def wire(v: int, t: GradedT, name: str) -> int:
    """`x.left` / `x.right`: one bundle's fraction."""
    assert t.wires is not None
    l, r = unpack(v, t.frac)
    return l if name == t.wires[0] else r


def make(t: GradedT, name: str, s: int) -> int:
    """`left(s)` / `right(s)`: a command on one bundle with strength s, the other silent."""
    assert t.wires is not None
    return pack(s, 0, t.frac) if name == t.wires[0] else pack(0, s, t.frac)


# ------------------------------------------------------------------ nodes (figures 6-3, 6-4)
def attenuate(v: int, t: GradedT, s2: int) -> int:
    """v (1 - S2): every bundle of v multiplied by 1 - s2 (an inhibition cluster)."""
    n = t.frac
    k = t.one - clamp(s2, t.one)
    if not t.wires:
        return mul(v, k, n)
    l, r = unpack(v, n)
    return pack(mul(l, k, n), mul(r, k, n), n)


def valve(d: int, i: int, t: GradedT) -> int:
    """Valve suppressor (figure 6-4): per bundle x, x = x2 + x1 (1 - S2), clamped to one; so
    D = D2 + D1 (1 - S2) and S = S2 + S1 (1 - S2).  On a scalar strength: v2 + v1 (1 - v2)."""
    n = t.frac
    a = attenuate(i, t, strength(d, t))
    if not t.wires:
        return add(d, a, n)
    (l2, r2), (l1, r1) = unpack(d, n), unpack(a, n)
    return pack(add(l2, l1, n), add(r2, r1, n), n)


def inhibit(dominant: int, dt: GradedT, inferior: int, t: GradedT) -> int:
    """Valve inhibitor: v = v1 (1 - v2), v2 the dominant's strength."""
    return attenuate(inferior, t, strength(dominant, dt))


def oversampled(a: int, k: int, n: int) -> int:
    """One bundle of a k-times oversampled cluster: ONE - (ONE - a)^k, the power a chain of
    k - 1 floored products (1 - (1 - v1)(1 - v2))^k ... ; k = 1 is a itself."""
    one = 1 << n
    q = one - a
    p = q
    for _ in range(k - 1):
        p = mul(p, q, n)
    return one - p


def cluster(vals: list[int], t: GradedT, k: int = 1) -> int:
    """Augmentation cluster: v = v1 + v2 - v1 v2 per bundle, folded left over the inputs;
    oversampled k times (§6.4: k times the intersection points, each output wire the OR of
    k of them), v = 1 - (1 - v)^k per bundle."""
    n = t.frac

    def aug(a: int, b: int) -> int:
        return clamp(a + b - mul(a, b, n), t.one)

    acc = 0
    for v in vals:
        if not t.wires:
            acc = aug(acc, v)
        else:
            (la, ra), (lb, rb) = unpack(acc, n), unpack(v, n)
            acc = pack(aug(la, lb), aug(ra, rb), n)
    if k == 1:
        return acc
    if not t.wires:
        return oversampled(acc, k, n)
    la, ra = unpack(acc, n)
    return pack(oversampled(la, k, n), oversampled(ra, k, n), n)
