"""Lowering of graded values and nodes (§6.4) to LIR, from docs/semantics.md's table
("Graded values"), independently of herbertc/graded.py (which the reference evaluator
uses): the differential tests hold the two to each other.

Every strength is in 0..ONE (ONE = 2**N, N <= 15), so products (< 2**30) and sums
(< 2**17) are exact in the `wrap` widths used here, and `frac`'s shifted dividend
(< 2**47) is exact in the backends' 64-bit integers.
"""
from __future__ import annotations

from .types import GradedT, IntT

C0 = ("const", 0)


def _w(width: int, e: tuple, signed: bool = False) -> tuple:
    return ("wrap", signed, width, e)


def clamp(e: tuple, n: int) -> tuple:
    return ("call", "min", ("call", "max", e, C0), ("const", 1 << n))


def mul(a: tuple, b: tuple, n: int) -> tuple:
    return ("call", "sar", _w(2 * n + 2, ("bin", "*", a, b)), ("const", n))


def add(a: tuple, b: tuple, n: int) -> tuple:
    return ("call", "min", _w(n + 3, ("bin", "+", a, b)), ("const", 1 << n))


def sub(a: tuple, b: tuple, n: int) -> tuple:
    return ("call", "max", _w(n + 3, ("bin", "-", a, b), True), C0)


def binop(op: str, a: tuple, b: tuple, n: int) -> tuple:
    if op == "+":
        return add(a, b, n)
    if op == "-":
        return sub(a, b, n)
    if op == "*":
        return mul(a, b, n)
    return ("bin", op, a, b)  # comparisons: exact on the counts


def frac(a: tuple, b: tuple, n: int) -> tuple:
    q = ("call", "div", _w(48, ("call", "shl", a, ("const", n))), b)
    ok = ("bin", "and", ("bin", ">", a, C0), ("bin", ">", b, C0))
    return ("sel", ok, ("call", "min", q, ("const", 1 << n)), C0)


def pack(l: tuple, r: tuple, n: int) -> tuple:
    return _w(2 * n + 2, ("bin", "|", ("call", "shl", l, ("const", n + 1)), r))


def high(v: tuple, n: int) -> tuple:
    return ("call", "sar", v, ("const", n + 1))


def low(v: tuple, n: int) -> tuple:
    return _w(n + 1, v)


def strength(v: tuple, t: GradedT) -> tuple:
    if not t.wires:
        return v
    return add(high(v, t.frac), low(v, t.frac), t.frac)


def wire(v: tuple, t: GradedT, name: str) -> tuple:
    assert t.wires is not None
    return high(v, t.frac) if name == t.wires[0] else low(v, t.frac)


def make(t: GradedT, name: str, args: list[tuple]) -> tuple:
    """left(s), right(s) or Steer(l, r)."""
    n = t.frac
    assert t.wires is not None
    if name == t.name:
        return pack(args[0], args[1], n)
    return pack(args[0], C0, n) if name == t.wires[0] else pack(C0, args[0], n)


# ------------------------------------------------------------------ nodes
def _attenuate(v: tuple, t: GradedT, s2: tuple, let) -> tuple:
    n = t.frac
    k = let("k", _w(n + 3, ("bin", "-", ("const", t.one), ("call", "min", s2, ("const", t.one))), True))
    if not t.wires:
        return mul(v, k, n)
    return pack(mul(high(v, n), k, n), mul(low(v, n), k, n), n)


def _held(view) -> tuple:
    present, value, active, last = view
    return ("sel", active, last, C0)


def valve(views, types, t: GradedT, let) -> tuple[tuple, tuple]:
    d, i = (let("held", _held(v)) for v in views)
    n = t.frac
    a = let("att", _attenuate(i, t, let("s2", strength(d, types[0])), let))
    if not t.wires:
        val = add(d, a, n)
    else:
        val = pack(add(high(d, n), high(a, n), n), add(low(d, n), low(a, n), n), n)
    return ("bin", "or", views[0][0], views[1][0]), val


def vinhibit(views, types, t: GradedT, let) -> tuple[tuple, tuple]:
    d, i = (let("held", _held(v)) for v in views)
    return views[1][0], _attenuate(i, t, let("s2", strength(d, types[0])), let)


def cluster(views, types, t: GradedT, let) -> tuple[tuple, tuple]:
    n = t.frac

    def aug(a, b):
        return clamp(_w(n + 3, ("bin", "-", ("bin", "+", a, b), mul(a, b, n)), True), n)

    acc: tuple = C0
    pres: tuple = C0
    for v in views:
        x = let("held", _held(v))
        pres = ("bin", "or", pres, v[0])
        if not t.wires:
            acc = let("acc", aug(acc, x))
        else:
            acc = let("acc", pack(aug(high(acc, n), high(x, n)), aug(low(acc, n), low(x, n)), n))
    return pres, acc


LOWER = {"valve": valve, "vinhibit": vinhibit, "cluster": cluster}


def expr_binop(e, a, b) -> tuple:
    return binop(e.op, a, b, e.left.ty.frac)


def graded_int(t: GradedT) -> IntT:
    return IntT(False, t.width)
