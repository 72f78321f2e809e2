"""The statistics the report uses: Wilson score intervals, Fisher's exact test, medians."""
from __future__ import annotations

import math
import statistics
from math import comb

Z95 = 1.959963984540054  # the 97.5th percentile of the standard normal


def wilson(successes: int, trials: int, z: float = Z95) -> tuple[float, float]:
    """The Wilson score interval for a binomial proportion (95% by default).

    Unlike the normal approximation it stays inside [0, 1] and is sensible at 0/n and
    n/n, which is where TR 1151's figures (5/5, 4/5) live."""
    if trials <= 0:
        return (0.0, 1.0)
    p = successes / trials
    den = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / den
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))


def fisher_exact(k1: int, n1: int, k2: int, n2: int) -> float:
    """Two-sided p-value of Fisher's exact test on the 2x2 table (k1 of n1) vs (k2 of n2):
    the probability, with the margins fixed, of a table at most as likely as the one seen."""
    total, succ = n1 + n2, k1 + k2
    lo, hi = max(0, succ - n2), min(succ, n1)
    denom = comb(total, succ)

    def p(a: int) -> float:
        return comb(n1, a) * comb(n2, succ - a) / denom

    seen = p(k1)
    return min(1.0, sum(p(a) for a in range(lo, hi + 1) if p(a) <= seen * (1 + 1e-9)))


def compatible(paper_k: int, paper_n: int, k: int, n: int, alpha: float = 0.05) -> tuple[bool, float]:
    """Whether the simulation's k of n and the paper's figure could be the same rate:
    Fisher's exact test does not reject at `alpha`.  Returns (compatible, p)."""
    pv = fisher_exact(paper_k, paper_n, k, n)
    return pv >= alpha, pv


def median(values) -> float | None:
    vals = [float(v) for v in values if v is not None and v == v]
    return statistics.median(vals) if vals else None
