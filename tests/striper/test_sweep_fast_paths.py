"""The striper's sweep computes only what can matter (issue 16): the candidate surfaces
still possible per pixel, one ray cast per column for the untipped lines, the tipped
lines only where a return is.  Each shortcut must give the image the full computation
gives, noise draws included."""
from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from herbertc.world.scenario import load_scenario
from herbertc.world.striper import N_COLS, N_ROWS, Striper, _scene
from striper_scenes import can, cluttered_bench, person

OFFICE = Path(__file__).resolve().parents[2] / "world" / "scenarios" / "office.toml"

# (scene, pose, sha256[:16] of the image, pixels with a return), recorded with the dense
# implementation that computed every (candidate, pixel) pair (commit 6e3fb1a), on the
# tests' own scenes (tests/striper/striper_scenes.py) so that scenario edits leave them be.
DENSE = [(lambda: cluttered_bench(), (0.0, 0.0, 0.0), "f1486be998761505", 646),
         (lambda: cluttered_bench((0.9, -0.2)) + person(1.6, 0.4), (0.05, -0.02, 0.15), "ecdd3b4b24bbabe3", 568),
         (lambda: cluttered_bench() + [can(0.8, 0.3)], (-0.1, 0.05, -0.2), "4a7ad0fdd23f82ee", 597)]


@pytest.fixture(scope="module")
def office():
    sc = load_scenario(str(OFFICE), 7)
    return sc, sc.static_solids()


@pytest.mark.parametrize("i", range(len(DENSE)))
def test_sweeps_are_the_bytes_the_dense_computation_gave(i):
    scene, pose, digest, lit = DENSE[i]
    img = Striper(rng=np.random.default_rng([7, 301, i])).sweep(scene(), pose)
    assert int((img > 0).sum()) == lit
    assert hashlib.sha256(img.tobytes()).hexdigest()[:16] == digest


def _pixels(office, cols=None, uniform=False, tipped=False):
    sc, solids = office
    pose = (sc.start.x + 0.4, sc.start.y - 0.3, sc.start.heading + 0.9)
    st = Striper(rng=np.random.default_rng(5))
    g = st.geometry
    az = np.broadcast_to(g.azimuths[None, :], (N_ROWS, N_COLS)).ravel().copy()
    if tipped:  # not the same azimuth in every row
        az += 0.01 * np.sin(np.arange(az.size))
    rows = np.repeat(np.arange(N_ROWS), N_COLS)
    sub = slice(None) if cols is None else cols
    return st._pixels(_scene(solids, pose), az[sub], rows[sub], cols=cols, uniform_rows=uniform)


def test_casting_one_row_of_rays_for_all_rows_changes_nothing(office):
    s, e, k = _pixels(office)
    s1, e1, k1 = _pixels(office, uniform=True)
    lit = s > 0
    assert lit.any()
    assert np.array_equal(s, s1) and np.array_equal(k, k1) and np.array_equal(e[lit], e1[lit])


@pytest.mark.parametrize("tipped", [False, True])
def test_a_subset_of_pixels_gets_the_values_and_noise_it_gets_in_the_whole_image(office, tipped):
    s, e, k = _pixels(office, tipped=tipped)
    cols = np.nonzero(s > 0)[0][::3]
    cols = np.concatenate([cols, np.arange(0, N_ROWS * N_COLS, 97)])  # and some without a return
    s1, e1, k1 = _pixels(office, cols=np.sort(cols), tipped=tipped)
    cols = np.sort(cols)
    assert np.array_equal(s[cols], s1) and np.array_equal(k[cols], k1)
    lit = s1 > 0
    assert lit.any() and np.array_equal(e[cols][lit], e1[lit])
