"""LIR expressions -> C99 expressions with exactly the meaning backend_py gives them.

Python integers are unbounded; C's are not, so every expression is printed in one of
two modes:
  exact    an int64_t value; the LIR guarantees the true value fits (in-range operands).
           Arithmetic is still done in uint64_t and converted back (hb_add, hb_sub, ...),
           so even an impossible overflow is defined behaviour, never UB.
  modular  a uint64_t holding the true value modulo 2**64: what `wrap` needs, since a
           wrap to <= 64 bits only looks at the low bits.  + - * & | ^ ~ << and abs
           commute with reduction mod 2**64, so they stay in this mode; anything else
           is computed exactly and converted (a defined, modular conversion).
A value has a C kind: "i" (int64_t) or "u" (uint64_t, only the 64-bit tick counter,
`StateVar.wide`, and expressions over it).
"""
from __future__ import annotations

from typing import Callable

from ..lir import Bin, Call, Const, Expr, Sel, Un, Var, Wrap

INT64_MIN, INT64_MAX = -(1 << 63), (1 << 63) - 1
MODULAR_BIN = {"+", "-", "*", "&", "|", "^"}
CMP = {"==", "!=", "<", "<=", ">", ">="}

# Helpers shared by every generated file: static inline, no UB, no implementation-defined
# behaviour (no signed overflow, no right shift of a negative number, no out-of-range
# conversion to a signed type).
HELPERS = r"""
/* ---- integer helpers: the semantics of docs/semantics.md, without undefined behaviour ---- */

/* uint64_t -> int64_t, two's complement, without an implementation-defined conversion. */
static inline int64_t hb_s64(uint64_t x) { return x <= (uint64_t)INT64_MAX ? (int64_t)x : -(int64_t)(~x) - 1; }
/* Reduce modulo 2**w (1 <= w <= 64) to an unsigned / signed w-bit value. */
static inline int64_t hb_wu(uint64_t x, unsigned w) { return hb_s64(w >= 64 ? x : x & ((UINT64_C(1) << w) - 1u)); }
static inline int64_t hb_ws(uint64_t x, unsigned w)
{
    uint64_t sign = UINT64_C(1) << (w - 1u);
    if (w < 64) x &= (sign << 1) - 1u;
    return hb_s64((x ^ sign) - sign);
}
static inline int64_t hb_add(int64_t a, int64_t b) { return hb_s64((uint64_t)a + (uint64_t)b); }
static inline int64_t hb_sub(int64_t a, int64_t b) { return hb_s64((uint64_t)a - (uint64_t)b); }
static inline int64_t hb_mul(int64_t a, int64_t b) { return hb_s64((uint64_t)a * (uint64_t)b); }
static inline int64_t hb_neg(int64_t a) { return hb_s64(UINT64_C(0) - (uint64_t)a); }
static inline int64_t hb_and(int64_t a, int64_t b) { return hb_s64((uint64_t)a & (uint64_t)b); }
static inline int64_t hb_or(int64_t a, int64_t b) { return hb_s64((uint64_t)a | (uint64_t)b); }
static inline int64_t hb_xor(int64_t a, int64_t b) { return hb_s64((uint64_t)a ^ (uint64_t)b); }
static inline int64_t hb_inv(int64_t a) { return hb_s64(~(uint64_t)a); }
/* |a| modulo 2**64 (exact for every in-range value). */
static inline uint64_t hb_uabs(int64_t a) { return a < 0 ? UINT64_C(0) - (uint64_t)a : (uint64_t)a; }
static inline int64_t hb_min(int64_t a, int64_t b) { return a < b ? a : b; }
static inline int64_t hb_max(int64_t a, int64_t b) { return a > b ? a : b; }
static inline unsigned hb_clamp63(int64_t n) { return n < 0 ? 0u : n > 63 ? 63u : (unsigned)n; }
/* a << n (n clamped to 0..63), modulo 2**64. */
static inline uint64_t hb_shl(uint64_t a, int64_t n) { return a << hb_clamp63(n); }
/* Arithmetic shift right (floor division by 2**n), n clamped to 0..63. */
static inline int64_t hb_sar(int64_t a, int64_t n)
{
    unsigned k = hb_clamp63(n);
    return a >= 0 ? (int64_t)((uint64_t)a >> k) : -(int64_t)((~(uint64_t)a) >> k) - 1;
}
/* Division truncating toward zero; division by zero is 0. */
static inline int64_t hb_div(int64_t a, int64_t b)
{
    if (b == 0) return 0;
    if (b == -1) return hb_neg(a);
    return a / b;
}
static inline int64_t hb_mod(int64_t a, int64_t b)
{
    if (b == 0 || b == -1) return 0;
    return a % b;
}
/* Python's a % b (floored; the sign of the divisor); b == 0 gives 0. */
static inline int64_t hb_umod(int64_t a, int64_t b)
{
    int64_t r;
    if (b == 0 || b == -1) return 0;
    r = a % b;
    return (r != 0 && ((r < 0) != (b < 0))) ? r + b : r;
}
static inline int64_t hb_umod_u(uint64_t a, int64_t b)
{
    uint64_t m, r;
    if (b == 0) return 0;
    m = hb_uabs(b);
    r = a % m;
    return (b < 0 && r != 0) ? hb_s64(r - m) : (int64_t)r;
}
/* floor(sqrt(v)), exactly (digit by digit); 0 for v <= 0. */
static inline int64_t hb_isqrt(int64_t v)
{
    uint64_t x, r = 0, bit = UINT64_C(1) << 62;
    if (v <= 0) return 0;
    x = (uint64_t)v;
    while (bit > x) bit >>= 2;
    while (bit != 0) {
        if (x >= r + bit) {
            x -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    return (int64_t)r;
}
/* Bit i of v (two's complement), 0 outside 0..w-1. */
static inline int64_t hb_bit(int64_t v, int64_t i, int64_t w) { return (i >= 0 && i < w) ? (int64_t)(((uint64_t)v >> i) & 1u) : 0; }
/* Number of one bits of |v| (Python's int.bit_count). */
static inline int64_t hb_popcount(int64_t v)
{
    uint64_t x = hb_uabs(v);
    int64_t n = 0;
    while (x) { x &= x - 1u; n++; }
    return n;
}
/* Index of the lowest one bit; w when v is 0. */
static inline int64_t hb_first(int64_t v, int64_t w)
{
    uint64_t x = (uint64_t)v;
    int64_t i = 0;
    if (x == 0) return w;
    while (!(x & 1u)) { x >>= 1; i++; }
    return i;
}
static inline uint64_t hb_mask(int64_t w) { return w >= 64 ? ~UINT64_C(0) : (UINT64_C(1) << w) - 1u; }
/* Rotate the w-bit vector v left by n (any n; floored modulo w).  v is in 0..2**w-1. */
static inline int64_t hb_rotl(int64_t v, int64_t n, int64_t w)
{
    uint64_t x = (uint64_t)v;
    unsigned k = (unsigned)hb_umod(n, w);
    if (k == 0) return v;
    return hb_s64(((x << k) | (x >> ((unsigned)w - k))) & hb_mask(w));
}
static inline int64_t hb_rotr(int64_t v, int64_t n, int64_t w) { return hb_rotl(v, hb_umod(w - hb_umod(n, w), w), w); }
static inline int64_t hb_vshl(int64_t v, int64_t n, int64_t w) { return (n >= 0 && n < w) ? hb_s64(((uint64_t)v << n) & hb_mask(w)) : 0; }
static inline int64_t hb_vshr(int64_t v, int64_t n, int64_t w) { return (n >= 0 && n < w) ? hb_sar(v, n) : 0; }
static inline int64_t hb_grow(int64_t v, int64_t w) { return hb_or(hb_or(v, hb_rotl(v, 1, w)), hb_rotl(v, w - 1, w)); }
static inline int64_t hb_erode(int64_t v, int64_t w) { return hb_and(hb_and(v, hb_rotl(v, 1, w)), hb_rotl(v, w - 1, w)); }
"""


def c_int(v: int) -> str:
    """An int64_t constant."""
    if not INT64_MIN <= v <= INT64_MAX:
        raise ValueError(f"constant {v} does not fit int64_t")
    if v == INT64_MIN:
        return "(-INT64_MAX - 1)"
    if -(1 << 31) < v < (1 << 31):
        return str(v)
    return f"INT64_C({v})"


def c_uint(v: int) -> str:
    """A uint64_t constant holding v modulo 2**64."""
    v %= 1 << 64
    return f"UINT64_C({v})"


class ExprPrinter:
    """Prints one LIR expression; `name(var)` maps LIR variables (state, params, inputs, locals) to C."""

    def __init__(self, name: Callable[[Var], str], kind: Callable[[Var], str]):  # a Var -> C name, C kind
        self.name, self.kind = name, kind

    # -- exact mode: an int64_t (or uint64_t for kind "u") -------------------------
    def exact(self, x: Expr) -> tuple[str, str]:
        match x:
            case Const(v):
                return c_int(v), "i"
            case Var():
                return self.name(x), self.kind(x)
            case Wrap(signed, w, inner):
                m = self.modular(inner)
                if not signed and w >= 64:
                    return m, "u"
                return f"hb_w{'s' if signed else 'u'}({m}, {w})", "i"
            case Bin("and" | "or" as op, a, b):
                return f"({self.truth(a)} {'&&' if op == 'and' else '||'} {self.truth(b)})", "i"
            case Bin(op, a, b):
                (pa, ka), (pb, kb) = self.exact(a), self.exact(b)
                if op in CMP:
                    if ka != kb:
                        raise AssertionError(f"comparison of mixed kinds in {x}")
                    return f"({pa} {op} {pb})", "i"
                self._int(ka, kb, x)
                fn = {"+": "hb_add", "-": "hb_sub", "*": "hb_mul", "&": "hb_and", "|": "hb_or", "^": "hb_xor"}.get(op)
                if fn is None:
                    raise AssertionError(f"operator {op} outside wrap: {x}")
                return f"{fn}({pa}, {pb})", "i"
            case Un("not", a):  # parenthesised: `(!a) != b`, never gcc's -Wlogical-not-parentheses `!a != b`
                return f"(!{self.truth(a)})", "i"
            case Un(op, a):
                pa, ka = self.exact(a)
                self._int(ka, "i", x)
                return f"{'hb_neg' if op == '-' else 'hb_inv'}({pa})", "i"
            case Sel(c, a, b):
                (pa, ka), (pb, kb) = self.exact(a), self.exact(b)
                if ka != kb:
                    raise AssertionError(f"sel of mixed kinds in {x}")
                return f"({self.truth(c)} ? {pa} : {pb})", ka
            case Call(f, args):
                return self.call(f, args), "i"
        raise AssertionError(x)

    def truth(self, x: Expr) -> str:
        """A C condition (0/1) for a LIR value used as a truth value."""
        match x:
            case Const(v):
                return "1" if v else "0"
            case Bin(op) if op in CMP or op in ("and", "or"):
                return self.exact(x)[0]
            case Un("not"):
                return self.exact(x)[0]
        p, _ = self.exact(x)
        return f"({p} != 0)"

    @staticmethod
    def _int(ka: str, kb: str, x: object) -> None:
        if ka != "i" or kb != "i":
            raise AssertionError(f"64-bit unsigned value outside wrap/umod: {x}")

    # -- modular mode: a uint64_t congruent to the true value mod 2**64 --------------
    def modular(self, x: Expr) -> str:
        match x:
            case Const(v):
                return c_uint(v)
            case Bin(op, a, b) if op in MODULAR_BIN:
                return f"({self.modular(a)} {op} {self.modular(b)})"
            case Un("-", a):
                return f"(UINT64_C(0) - {self.modular(a)})"
            case Un("~", a):
                return f"(~{self.modular(a)})"
            case Call("shl", (a, n)):
                return f"hb_shl({self.modular(a)}, {self.exact(n)[0]})"
            case Call("abs", (a,)):
                return f"hb_uabs({self.exact(a)[0]})"
            case Sel(c, a, b):
                return f"({self.truth(c)} ? {self.modular(a)} : {self.modular(b)})"
            case Wrap(signed, w, inner) if not signed and w < 64:  # an unsigned wrap is a mask, also mod 2**64
                return f"({self.modular(inner)} & {c_uint((1 << w) - 1)})"
        p, k = self.exact(x)
        return p if k == "u" else f"(uint64_t){p}" if isinstance(x, Var) else f"(uint64_t)({p})"

    # -- helper calls ------------------------------------------------------------------
    def call(self, f: str, args: tuple[Expr, ...]) -> str:
        if f == "umod":
            (pa, ka), (pb, kb) = self.exact(args[0]), self.exact(args[1])
            if kb != "i":
                raise AssertionError("umod by a 64-bit unsigned value")
            return f"hb_umod{'_u' if ka == 'u' else ''}({pa}, {pb})"
        if f in ("shl", "abs"):  # only meaningful under wrap; exact form via modular
            return f"hb_s64({self.modular(Call(f, args))})"
        ps = []
        for a in args:
            p, k = self.exact(a)
            self._int(k, "i", (f, args))
            ps.append(p)
        match f, args:
            case "tcos", (_, Const(n)):  # COS_N[k] (docs/semantics.md, "Vector fusion and theta-space")
                return f"hb_cos_{n}[{ps[0]}]"
            case "bit", (_, Const(i), Const(w)):
                return f"(int64_t)(((uint64_t){ps[0]} >> {i}) & 1u)" if 0 <= i < w else "0"
        name = {"div": "hb_div", "mod": "hb_mod", "sar": "hb_sar", "min": "hb_min", "max": "hb_max",
                "bit": "hb_bit", "popcount": "hb_popcount", "first": "hb_first", "grow": "hb_grow",
                "erode": "hb_erode", "vrotl": "hb_rotl", "vrotr": "hb_rotr", "vshl": "hb_vshl",
                "vshr": "hb_vshr", "isqrt": "hb_isqrt"}.get(f)
        if name is None:
            raise AssertionError(f"unknown helper {f}")
        return f"{name}({', '.join(ps)})"
