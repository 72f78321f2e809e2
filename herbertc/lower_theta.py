"""Lowering of vector commands and the vector-fusion / theta-space nodes (§6.4) to LIR,
from docs/semantics.md's text ("Vector fusion and theta-space"), independently of
herbertc/theta.py (which the reference evaluator uses); the differential tests hold the
two to each other.

The cosine table is a constant both backends print from theta.cos_table (helper
`tcos(k, N)`: COS_N[k], k in 0..N-1); sin is the table a quarter turn on.  Bounds, for n
inputs: m COS[k] is within 2**30, sums within n 2**30, projections X COS[j] + Y SIN[j]
within n 2**46, x**2 + y**2 within n**2 2**31: every `wrap` below holds the true value.
"""
from __future__ import annotations

from .lir import C0, Bin, Const, Expr, Sel, Wrap, call, children
from .theta import FRAC, HEAD_BITS, ONE
from . import lower_graded as LG
from .types import ThetaT, VectorT


def _grow(n: int) -> int:
    return max(1, (n - 1).bit_length()) + 1


def mag(v: Expr) -> Expr:
    return call("sar", v, Const(HEAD_BITS))


def heading(v: Expr) -> Expr:
    return Wrap(False, HEAD_BITS, v)


def pack(m: Expr, k: Expr) -> Expr:
    return Wrap(False, 32, Bin("|", call("shl", m, Const(HEAD_BITS)), k))


def vec(m: Expr, k: Expr, t: VectorT) -> Expr:
    """vec(m, k): the magnitude clamped into 0..ONE, the heading reduced mod N."""
    return pack(LG.clamp(m, FRAC), call("umod", k, Const(t.heads)))


def tcos(k: Expr, n: int) -> Expr:
    return call("tcos", k, Const(n))


def tsin(k: Expr, n: int) -> Expr:  # COS[(k - N/4) mod N], k in 0..N-1
    return tcos(call("umod", Wrap(False, 16, Bin("+", k, Const(3 * n // 4))), Const(n)), n)


def _held(view) -> Expr:
    present, value, active, last = view
    return Sel(active, last, C0)


def _argmax(values: list[Expr], let) -> tuple[Expr, Expr]:
    """(the first index of the maximum, the maximum): a strict `>` keeps the lower index on a tie."""
    best, at = values[0], C0
    for j, v in enumerate(values[1:], 1):
        gt = let("gt", Bin(">", v, best))
        best = let("best", Sel(gt, v, best))
        at = let("at", Sel(gt, Const(j), at))
    return at, best


def _present(views) -> Expr:
    out: Expr = C0
    for v in views:
        out = Bin("or", out, v[0])
    return out


def vsum(views, types, t: VectorT, let, k: int = 1) -> tuple[Expr, Expr]:
    n, g = t.heads, _grow(len(views))
    w = 32 + g
    x: Expr = C0
    y: Expr = C0
    for view in views:
        h = let("held", _held(view))
        m, kk = let("m", mag(h)), let("k", heading(h))
        x = let("x", Wrap(True, w, Bin("+", x, Wrap(True, 32, Bin("*", m, tcos(kk, n))))))
        y = let("y", Wrap(True, w, Bin("+", y, Wrap(True, 32, Bin("*", m, tsin(kk, n))))))
    proj = [let("proj", Wrap(True, 48 + g, Bin("+", Wrap(True, 47 + g, Bin("*", x, Const(c))),
                                                Wrap(True, 47 + g, Bin("*", y, Const(s))))))
            for c, s in ((_cos(j, n), _cos(j - n // 4, n)) for j in range(n))]
    at, _ = _argmax(proj, let)
    xs, ys = let("xs", call("sar", x, Const(FRAC))), let("ys", call("sar", y, Const(FRAC)))
    sq = Wrap(True, 2 * g + 34, Bin("+", Wrap(True, 2 * g + 33, Bin("*", xs, xs)), Wrap(True, 2 * g + 33, Bin("*", ys, ys))))
    length = let("len", call("min", call("isqrt", sq), Const(ONE)))
    return _present(views), pack(length, at)


# ------------------------------------------------------------------ theta[N] patterns
def _cell(v: Expr, j: int, t: ThetaT) -> Expr:
    return Wrap(False, t.cell_bits, call("sar", v, Const(j * t.cell_bits)))


def _pack_cells(cs: list[Expr], t: ThetaT) -> Expr:
    out: Expr = C0
    for j, c in enumerate(cs):
        out = Wrap(False, t.width, Bin("|", out, call("shl", c, Const(j * t.cell_bits))))
    return out


def _clamp(e: Expr, hi: int) -> Expr:
    return call("min", call("max", e, C0), Const(hi))


def pattern(cs: list[Expr], t: ThetaT) -> Expr:
    return _pack_cells([_clamp(c, t.cmax) for c in cs], t)


def cosine(m: Expr, k: Expr, t: ThetaT) -> Expr:
    """cell j = (m (ONE + COS[(j - k) mod N]) CMAX) >> 31: m <= 2**15, ONE + COS <= 2**16, CMAX < 2**15."""
    n = t.heads
    m = LG.clamp(m, FRAC)
    kk = call("umod", k, Const(n))
    cs: list[Expr] = []
    for j in range(n):
        idx = call("umod", Wrap(False, 17, Bin("-", Const(j + n), kk)), Const(n))
        lift = Wrap(False, 18, Bin("+", Const(ONE), tcos(idx, n)))
        cs.append(call("sar", Wrap(False, 48, Bin("*", Wrap(False, 32, Bin("*", m, lift)), Const(t.cmax))), Const(31)))
    return _pack_cells(cs, t)


def argmax(v: Expr, t: ThetaT, let) -> Expr:
    at, _ = _argmax([let("cell", _cell(v, j, t)) for j in range(t.heads)], let)
    return at


def cell(v: Expr, j: Expr, t: ThetaT) -> Expr:
    ok = Bin("and", Bin(">=", j, C0), Bin("<", j, Const(t.heads)))
    shift = Wrap(True, 40, Bin("*", j, Const(t.cell_bits)))
    return Sel(ok, Wrap(False, t.cell_bits, call("sar", v, shift)), C0)


def tsum(views, types, t: ThetaT, let) -> tuple[Expr, Expr]:
    """Each cell the inputs' cells added, saturating at CMAX."""
    held = [let("held", _held(v)) for v in views]
    g = _grow(len(views))
    cs: list[Expr] = []
    for j in range(t.heads):
        acc: Expr = C0
        for h in held:
            acc = Wrap(False, t.cell_bits + g, Bin("+", acc, _cell(h, j, t)))
        cs.append(let(f"c{j}", call("min", acc, Const(t.cmax))))
    return _present(views), _pack_cells(cs, t)


def theta(views, types, t, let, k: int = 1) -> tuple[Expr, Expr]:
    if isinstance(t, ThetaT):
        return tsum(views, types, t, let)
    n, g = t.heads, _grow(len(views))
    ms: list[Expr] = []
    ks: list[Expr] = []
    for view in views:
        h = let("held", _held(view))
        ms.append(let("m", mag(h)))
        ks.append(let("k", heading(h)))
    pattern: list[Expr] = []
    for j in range(n):
        acc: Expr = C0
        for m, kk in zip(ms, ks):  # m COS[(j - k) mod N]
            idx = call("umod", Wrap(False, 16, Bin("-", Const(j + n), kk)), Const(n))
            acc = Wrap(True, 32 + g, Bin("+", acc, Wrap(True, 32, Bin("*", m, tcos(idx, n)))))
        pattern.append(let(f"p{j}", acc))
    at, best = _argmax(pattern, let)
    height = call("min", call("max", call("sar", best, Const(FRAC)), C0), Const(ONE))
    return _present(views), pack(height, at)


def _cos(j: int, n: int) -> int:
    from .theta import cos_table
    return cos_table(n)[j % n]


LOWER = {"vsum": vsum, "theta": theta}


def tables(exprs) -> set[int]:
    """The N of every cosine table the expressions read (each backend prints those tables)."""
    out: set[int] = set()
    stack = list(exprs)
    while stack:
        e = stack.pop()
        if getattr(e, "helper", None) == "tcos":
            out.add(e.args[1].value)
        stack.extend(children(e))
    return out
