"""Vector fusion and theta-space summation (TR 1151 §6.4, figures 6-5 .. 6-7): the
reference meaning of the `vector[N]` and `theta[N]` values and of the vsum / theta nodes,
bit for bit, the turn a vector or pattern makes of base.rotate (runtime/binding.py), plus
the float helpers tests/test_theta.py checks the seed's proof with.

A vector command (magnitude m, heading k) is m, a strength in counts of ONE = 2**15
(graded), and k, one of N headings 2 pi k / N counterclockwise from straight ahead
(N a multiple of 4, 4..MAX_HEADS): value = m << 16 | k.  Angles are heading indices, never
floats, and cos / sin come from one fixed-point table, COS_N[k] = round(ONE cos(2 pi k / N))
computed exactly (decimal arithmetic to 50 digits, not libm) so every backend uses the
same integers; sin is the table a quarter turn on: SIN_N[k] = COS_N[(k - N/4) mod N].
A theta[N] pattern packs N unsigned cells of min(15, 60 // N) bits, heading 0 lowest.
docs/semantics.md, "Vector fusion and theta-space" is the same text as a table; the
generated code is lowered independently (lower_theta.py) and the differential tests hold
the two to each other.
"""
from __future__ import annotations

from decimal import ROUND_HALF_UP, Decimal, localcontext
from functools import lru_cache
from math import isqrt

FRAC = 15
ONE = 1 << FRAC
MAX_HEADS = 360
MAX_PATTERN_HEADS = 20  # a theta[N] pattern's N cells share one 60-bit value
HEAD_BITS = 16  # the heading's field of a packed vector


# ------------------------------------------------------------------ the table
def _pi() -> Decimal:
    """pi to the context's precision (Machin: 16 atan(1/5) - 4 atan(1/239))."""
    def atan_inv(x: int) -> Decimal:
        total, term, n, sign = Decimal(0), Decimal(1) / x, 1, 1
        x2 = x * x
        while term != 0:
            total += sign * term / n
            term /= x2
            n += 2
            sign = -sign
        return total
    return 16 * atan_inv(5) - 4 * atan_inv(239)


@lru_cache(maxsize=None)
def cos_table(n: int) -> tuple[int, ...]:
    """COS_N: round(ONE cos(2 pi k / N)) for k in 0..N-1, half away from zero, from a 50-digit
    Taylor series on the first quadrant and the quadrant symmetries (so COS[N/4] = 0 and
    COS[N/2] = -ONE exactly)."""
    assert n % 4 == 0 and 4 <= n <= MAX_HEADS
    q = n // 4
    with localcontext() as ctx:
        ctx.prec = 50
        pi = _pi()
        first = []
        for k in range(q + 1):
            x = 2 * pi * k / n
            term, total, i = Decimal(1), Decimal(1), 0
            while abs(term) > Decimal(10) ** -45:
                i += 2
                term = -term * x * x / (i * (i - 1))
                total += term
            first.append(int((total * ONE).quantize(Decimal(1), rounding=ROUND_HALF_UP)))
    first[q] = 0
    out = []
    for k in range(n):
        r = k % n
        if r <= q:
            out.append(first[r])
        elif r <= 2 * q:
            out.append(-first[2 * q - r])
        elif r <= 3 * q:
            out.append(-first[r - 2 * q])
        else:
            out.append(first[n - r])
    return tuple(out)


def cos_(k: int, n: int) -> int:
    return cos_table(n)[k % n]


def sin_(k: int, n: int) -> int:
    return cos_table(n)[(k - n // 4) % n]


# ------------------------------------------------------------------ values
def pack(m: int, k: int) -> int:
    return (m << HEAD_BITS) | k


def unpack(v: int) -> tuple[int, int]:
    return v >> HEAD_BITS, v & ((1 << HEAD_BITS) - 1)


def vec(m: int, k: int, n: int) -> int:
    """vec(m, k): magnitude m (a strength), heading k reduced mod N (k >= 0 after the mod)."""
    return pack(min(max(m, 0), ONE), k % n)


def first_argmax(values: list[int]) -> int:
    """The index of the largest value; the lowest index on a tie."""
    best = 0
    for j in range(1, len(values)):
        if values[j] > values[best]:
            best = j
    return best


# ------------------------------------------------------------------ nodes
def vsum(vals: list[int], n: int) -> int:
    """Vector fusion: X = sum m COS[k], Y = sum m SIN[k] (exact, 2**30 a unit); the heading
    is the first j maximising X COS[j] + Y SIN[j] (the resultant's direction, on the grid),
    the magnitude isqrt(x**2 + y**2) with x = X >> 15, y = Y >> 15 (floor), clamped to ONE."""
    x = y = 0
    for v in vals:
        m, k = unpack(v)
        x += m * cos_(k, n)
        y += m * sin_(k, n)
    j = first_argmax([x * cos_(j, n) + y * sin_(j, n) for j in range(n)])
    mag = min(isqrt((x >> FRAC) ** 2 + (y >> FRAC) ** 2), ONE)
    return pack(mag, j)


def pattern(vals: list[int], n: int) -> list[int]:
    """Theta-space: each input's preference pattern m COS[(j - k) mod N] (m cos(theta_j - alpha),
    figure 6-7), summed pointwise over the N headings (exact, 2**30 a unit)."""
    p = [0] * n
    for v in vals:
        m, k = unpack(v)
        for j in range(n):
            p[j] += m * cos_(j - k, n)
    return p


def theta(vals: list[int], n: int) -> int:
    """Theta-space summation's arg-max readout: the first heading of the summed pattern's
    maximum, with the peak height (P >> 15, floor) clamped into 0..ONE as magnitude."""
    p = pattern(vals, n)
    j = first_argmax(p)
    return pack(min(max(p[j] >> FRAC, 0), ONE), j)


def turn(v: int, n: int, one: int, frac: int) -> tuple[int, int]:
    """A vector as a turn command (L, R): heading k in 1..N/2 turns left (counterclockwise),
    N/2+1..N-1 right, at strength min(ONE, 4 off ONE / N) (full rate from a quarter turn
    off the nose), off = k or N - k; heading 0 or magnitude 0 is no turn.  ONE here is the
    target's (2**frac); the vector's magnitude only gates."""
    m, k = unpack(v)
    if m == 0:
        return 0, 0
    left = k <= n // 2
    off = k if left else n - k
    s = min((off << (frac + 2)) // n, one)
    return (s, 0) if left else (0, s)


# ------------------------------------------------------------------ theta[N] patterns (figure 6-6)
def cell_bits(n: int) -> int:
    """Bits of one cell of a theta[N] pattern: min(15, 60 // N)."""
    return min(15, 60 // n)


def cells(v: int, n: int) -> list[int]:
    b = cell_bits(n)
    return [(v >> (j * b)) & ((1 << b) - 1) for j in range(n)]


def pack_cells(cs: list[int], n: int) -> int:
    b, cmax = cell_bits(n), (1 << cell_bits(n)) - 1
    out = 0
    for j, c in enumerate(cs):
        out |= min(max(c, 0), cmax) << (j * b)
    return out


def cosine(m: int, k: int, n: int) -> int:
    """cosine(m, k): the seed's encoding of a vector as a pattern, lifted to be non-negative:
    cell j = floor(m (ONE + COS[(j - k) mod N]) CMAX / 2**31), i.e. CMAX m (1 + cos(theta_j - alpha)) / 2
    (a constant added to m cos moves no maximum)."""
    m = min(max(m, 0), ONE)
    cmax = (1 << cell_bits(n)) - 1
    return pack_cells([(m * (ONE + cos_(j - k, n)) * cmax) >> 31 for j in range(n)], n)


def tsum(vals: list[int], n: int) -> int:
    """Theta-space summation: the patterns added cell by cell, each sum saturating at CMAX."""
    acc = [0] * n
    for v in vals:
        acc = [a + c for a, c in zip(acc, cells(v, n))]
    return pack_cells(acc, n)


def argmax(v: int, n: int) -> int:
    """The heading a pattern prefers: the first cell of its maximum (heading 0 when all tie)."""
    return first_argmax(cells(v, n))


def cell(v: int, j: int, n: int) -> int:
    """cell(p, j): heading j's rating; 0 for j outside 0..N-1."""
    return cells(v, n)[j] if 0 <= j < n else 0


def pattern_turn(v: int, n: int) -> tuple[int, int]:
    """A pattern as a turn command (L, R), ONE = 2**15: its arg-max heading as `turn` makes it of a
    vector, with the peak cell as magnitude (an all-zero pattern is no turn)."""
    j = argmax(v, n)
    return turn(pack(cells(v, n)[j], j), n, ONE, FRAC)


# ------------------------------------------------------------------ float helpers (the seed's proof)
def headings(n: int):
    """The n headings of a pattern, evenly spaced over a turn, from 0."""
    import numpy as np  # the compiler itself does not need numpy
    return np.arange(n) * (2 * np.pi / n)


def encode(m: float, alpha: float, n: int):
    """D(theta) = m cos(theta - alpha) at each of n headings (figure 6-7)."""
    import numpy as np
    return m * np.cos(headings(n) - alpha)


def peak(pattern) -> tuple[float, float]:
    """(heading, height) of a pattern's maximum; the first heading on a tie."""
    import numpy as np
    k = int(np.argmax(pattern))
    return float(headings(len(pattern))[k]), float(pattern[k])


def vector_sum(*vectors: tuple[float, float]) -> tuple[float, float]:
    """The potential-field resultant of (magnitude, angle) vectors: (magnitude, angle in [0, 2 pi))."""
    import numpy as np
    x = sum(m * np.cos(a) for m, a in vectors)
    y = sum(m * np.sin(a) for m, a in vectors)
    return float(np.hypot(x, y)), float(np.arctan2(y, x) % (2 * np.pi))
