"""Figure 6-7: the theta-space sum of two cosine preference patterns peaks at the vector
sum of the two commands, with the resultant's magnitude as its height (TR 1151 §6.4)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from herbertc.theta import encode, headings, peak, vector_sum

N = 3600  # headings: a peak is located to within half a step (0.05 deg)
STEP = 2 * math.pi / N


def _angle_gap(a: float, b: float) -> float:
    d = (a - b) % (2 * math.pi)
    return min(d, 2 * math.pi - d)


def test_sum_of_two_cosines_peaks_at_the_vector_sum():
    rng = np.random.default_rng([2026, 612, 0])
    for _ in range(200):
        m1, m2 = rng.uniform(0.05, 1.0, 2)
        a1, a2 = rng.uniform(0, 2 * math.pi, 2)
        if abs(math.cos((a1 - a2) / 2)) < 0.05:  # nearly opposite and equal: no clear peak
            continue
        summed = encode(m1, a1, N) + encode(m2, a2, N)
        at, height = peak(summed)
        m3, a3 = vector_sum((m1, a1), (m2, a2))
        assert _angle_gap(at, a3) <= STEP / 2 + 1e-9, (m1, a1, m2, a2)
        assert height == pytest.approx(m3, abs=m3 * (1 - math.cos(STEP / 2)) + 1e-12)
        # the sum is itself the cosine of the resultant (the seed's coefficient matching)
        assert np.allclose(summed, encode(m3, a3, N), atol=1e-9)


def test_a_non_cosine_pattern_is_not_a_vector_sum():
    """Figure 6-6: a pattern with a secondary choice (two lobes) keeps its own peak,
    which no vector sum of its parts predicts."""
    th = headings(N)
    fence = np.exp(-((th - 1.0) / 0.2) ** 2) + 0.9 * np.exp(-((th - 3.0) / 0.2) ** 2)  # detour left or right
    goal = 0.5 * np.cos(th - 2.0)
    at, _ = peak(fence + goal)
    _, a3 = vector_sum((1.0, 1.0), (0.9, 3.0), (0.5, 2.0))
    assert _angle_gap(at, 1.0) < 0.2 or _angle_gap(at, 3.0) < 0.2  # one of the lobes
    assert _angle_gap(at, a3) > 0.3  # not the resultant's heading
