"""Theta-space summation (Arbib and House; TR 1151 §6.4, figures 6-6 and 6-7), as a
numerical helper: a command is a preference pattern over N headings, patterns add
pointwise, and the heading of the maximum is the one the creature takes.

`encode(m, alpha, n)` is the seed's cosine pattern D(theta) = m cos(theta - alpha); the
seed shows that the sum of two such patterns is again a cosine whose peak lies at the
vector sum of (m1, alpha1) and (m2, alpha2), so vector fusion (potential fields) is a
special case of theta-space summation.  tests/test_theta.py checks that numerically.
This is not (yet) a node kind of the .hb language: docs/graded.md, "Not built yet".
"""
from __future__ import annotations

import numpy as np


def headings(n: int) -> np.ndarray:
    """The n headings of a pattern, evenly spaced over a turn, from 0."""
    return np.arange(n) * (2 * np.pi / n)


def encode(m: float, alpha: float, n: int) -> np.ndarray:
    """D(theta) = m cos(theta - alpha) at each of n headings (figure 6-7)."""
    return m * np.cos(headings(n) - alpha)


def peak(pattern: np.ndarray) -> tuple[float, float]:
    """(heading, height) of a pattern's maximum; the first heading on a tie."""
    k = int(np.argmax(pattern))
    return float(headings(len(pattern))[k]), float(pattern[k])


def vector_sum(*vectors: tuple[float, float]) -> tuple[float, float]:
    """The potential-field resultant of (magnitude, angle) vectors: (magnitude, angle in [0, 2 pi))."""
    x = sum(m * np.cos(a) for m, a in vectors)
    y = sum(m * np.sin(a) for m, a in vectors)
    return float(np.hypot(x, y)), float(np.arctan2(y, x) % (2 * np.pi))
