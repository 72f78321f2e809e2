"""Lowering of graded values and nodes (§6.4) to LIR, from docs/semantics.md's table
("Graded values"), independently of herbertc/graded.py (which the reference evaluator
uses): the differential tests hold the two to each other.

Every strength is in 0..ONE (ONE = 2**N, N <= 15), so products (< 2**30) and sums
(< 2**17) are exact in the `wrap` widths used here, and `frac`'s shifted dividend
(< 2**47) is exact in the backends' 64-bit integers.
"""
from __future__ import annotations

from .lir import C0, Bin, Const, Expr, Sel, Wrap, call
from .types import GradedT


def _w(width: int, e: Expr, signed: bool = False) -> Expr:
    return Wrap(signed, width, e)


def clamp(e: Expr, n: int) -> Expr:
    return call("min", call("max", e, C0), Const(1 << n))


def mul(a: Expr, b: Expr, n: int) -> Expr:
    return call("sar", _w(2 * n + 2, Bin("*", a, b)), Const(n))


def add(a: Expr, b: Expr, n: int) -> Expr:
    return call("min", _w(n + 3, Bin("+", a, b)), Const(1 << n))


def sub(a: Expr, b: Expr, n: int) -> Expr:
    return call("max", _w(n + 3, Bin("-", a, b), True), C0)


def binop(op: str, a: Expr, b: Expr, n: int) -> Expr:
    arith = {"+": add, "-": sub, "*": mul}.get(op)
    return arith(a, b, n) if arith is not None else Bin(op, a, b)  # comparisons: exact on the counts


def frac(a: Expr, b: Expr, n: int) -> Expr:
    q = call("div", _w(48, call("shl", a, Const(n))), b)
    ok = Bin("and", Bin(">", a, C0), Bin(">", b, C0))
    return Sel(ok, call("min", q, Const(1 << n)), C0)


def pack(l: Expr, r: Expr, n: int) -> Expr:
    return _w(2 * n + 2, Bin("|", call("shl", l, Const(n + 1)), r))


def high(v: Expr, n: int) -> Expr:
    return call("sar", v, Const(n + 1))


def low(v: Expr, n: int) -> Expr:
    return _w(n + 1, v)


def strength(v: Expr, t: GradedT) -> Expr:
    if not t.wires:
        return v
    return add(high(v, t.frac), low(v, t.frac), t.frac)


def wire(v: Expr, t: GradedT, name: str) -> Expr:
    assert t.wires is not None
    return high(v, t.frac) if name == t.wires[0] else low(v, t.frac)


def make(t: GradedT, name: str, args: list[Expr]) -> Expr:
    """left(s), right(s) or Steer(l, r)."""
    n = t.frac
    assert t.wires is not None
    if name == t.name:
        return pack(args[0], args[1], n)
    return pack(args[0], C0, n) if name == t.wires[0] else pack(C0, args[0], n)


# ------------------------------------------------------------------ nodes
def _attenuate(v: Expr, t: GradedT, s2: Expr, let) -> Expr:
    n = t.frac
    k = let("k", _w(n + 3, Bin("-", Const(t.one), call("min", s2, Const(t.one))), True))
    if not t.wires:
        return mul(v, k, n)
    return pack(mul(high(v, n), k, n), mul(low(v, n), k, n), n)


def _held(view: tuple[Expr, Expr, Expr, Expr]) -> Expr:
    present, value, active, last = view
    return Sel(active, last, C0)


def valve(views, types, t: GradedT, let, k: int = 1) -> tuple[Expr, Expr]:
    d, i = (let("held", _held(v)) for v in views)
    n = t.frac
    a = let("att", _attenuate(i, t, let("s2", strength(d, types[0])), let))
    if not t.wires:
        val = add(d, a, n)
    else:
        val = pack(add(high(d, n), high(a, n), n), add(low(d, n), low(a, n), n), n)
    return Bin("or", views[0][0], views[1][0]), val


def vinhibit(views, types, t: GradedT, let, k: int = 1) -> tuple[Expr, Expr]:
    d, i = (let("held", _held(v)) for v in views)
    return views[1][0], _attenuate(i, t, let("s2", strength(d, types[0])), let)


def _oversampled(a: Expr, k: int, n: int, let) -> Expr:
    """ONE - (ONE - a)^k, the power by k - 1 floored products (semantics.md)."""
    q = let("q", _w(n + 3, Bin("-", Const(1 << n), a), True))
    p: Expr = q
    for _ in range(k - 1):
        p = let("pow", mul(p, q, n))
    return _w(n + 3, Bin("-", Const(1 << n), p), True)


def cluster(views, types, t: GradedT, let, k: int = 1) -> tuple[Expr, Expr]:
    n = t.frac

    def aug(a, b):
        return clamp(_w(n + 3, Bin("-", _w(n + 3, Bin("+", a, b)), mul(a, b, n)), True), n)

    acc: Expr = C0
    pres: Expr = C0
    for v in views:
        x = let("held", _held(v))
        pres = Bin("or", pres, v[0])
        if not t.wires:
            acc = let("acc", aug(acc, x))
        else:
            acc = let("acc", pack(aug(high(acc, n), high(x, n)), aug(low(acc, n), low(x, n)), n))
    if k > 1:
        if not t.wires:
            acc = _oversampled(acc, k, n, let)
        else:
            acc = pack(_oversampled(high(acc, n), k, n, let), _oversampled(low(acc, n), k, n, let), n)
    return pres, acc


LOWER = {"valve": valve, "vinhibit": vinhibit, "cluster": cluster}


def expr_binop(e, a: Expr, b: Expr) -> Expr:
    return binop(e.op, a, b, e.left.ty.frac)
