"""A trial's seed: derived from (S, NAME, i) alone, so it is the same on any worker, in
any order, on any number of workers."""
from __future__ import annotations

import numpy as np


def trial_seed(base: int, experiment: str, index: int) -> int:
    """The world seed of trial `index` of `experiment` under base seed `base`.

    numpy's SeedSequence hashes its entropy words well (no two nearby (S, i) give
    correlated streams); the name enters as its UTF-8 bytes, after its length so that no
    two (name, i) pairs share a word list.  The result is a non-negative 32-bit integer,
    what a scenario's `seed` accepts and `default_rng([seed, COMPONENT, i])` expands.
    """
    if base < 0 or index < 0:
        raise ValueError("seeds and trial indices are non-negative")
    name = experiment.encode("utf-8")
    words = [int(base), len(name), *name, int(index)]
    return int(np.random.SeedSequence(words).generate_state(1, np.uint32)[0])
