"""The swivel and grope experiments (herbertc/experiment/arm.py) at reduced trial counts:
the entries are registered, trial i's environment and offset follow its index, the can
is placed from the seed, and a few trials of each reproduce the paper's behaviour.  The
full counts (40 and 30) are measured by the commands in docs/arm.md, not here."""
from __future__ import annotations

import json
import math
import sqlite3

import pytest

from herbertc.cli import main
from herbertc.experiment import arm, registry
from herbertc.world.solids import INCH


def test_entries_quote_the_paper_and_take_their_trial_index():
    sw, gr = registry.get("swivel"), registry.get("grope")
    assert registry.get("grope-placed").paper == gr.paper
    assert (sw.paper.trials, sw.paper.successes) == (40, 36)
    assert (gr.paper.trials, gr.paper.successes) == (30, 27)
    assert sw.indexed and gr.indexed and sw.circuit == gr.circuit == "circuits/swivel.hb"


@pytest.mark.parametrize("env", arm.ENVIRONMENTS)
def test_the_can_is_placed_from_the_seed_within_the_workspace(env):
    lo, hi = arm.CAN_RANGE_IN[env]
    places = [arm.can_place(env, s, None) for s in range(40)]
    assert places == [arm.can_place(env, s, None) for s in range(40)]  # seeded: the same every time
    assert all(lo <= u <= hi and abs(w) <= 0.5 for u, w in places)
    assert len({round(u, 3) for u, _ in places}) == 40                  # varied
    sc = arm.placed_scenario(env, 7)
    (can,) = [s for s in sc.static_solids() if s.kind == "can"]
    u, w = arm.can_place(env, 7, None)
    assert math.isclose(can.center[0], (u + 9) * INCH, abs_tol=1e-9) and math.isclose(can.center[1], w * INCH)
    table = sc.tables[0]
    assert table.center[0] - table.size[0] / 2 < can.center[0] - 1.3 * INCH  # on the table top


def test_swivel_offsets_and_grope_environments_follow_the_trial_index():
    assert [arm.can_place("arm-nominal.toml", 3, o)[1] for o in arm.SWIVEL_OFFSETS_IN] == [-1.5, -0.5, 0.5, 1.5]
    u, _ = arm.can_place("arm-nominal.toml", 3, 1.5)
    assert 19.5 <= u <= 20.5  # the centre of the workspace


def test_reduced_swivel_and_grope_runs(tmp_path):
    """4 swivel trials (one per offset) and 3 grope-placed trials (one per environment) through the
    experiment runner: each offset and each environment once, most of them successes, and a
    retrieved can parked within the paper's ~2 minutes."""
    store = str(tmp_path / "s.sqlite")
    assert main(["experiment", "run", "swivel", "--trials", "4", "--quiet", "--no-files", "--store", store,
                 "--workers", "1"]) == 0
    assert main(["experiment", "run", "grope-placed", "--trials", "3", "--quiet", "--no-files", "--store", store,
                 "--workers", "1"]) == 0
    db = sqlite3.connect(store)
    got = [(e, json.loads(m), bool(ok)) for e, m, ok in db.execute("select experiment, measures, success from trials")]
    sw = [(m, ok) for e, m, ok in got if e == "swivel"]
    gr = [(m, ok) for e, m, ok in got if e == "grope-placed"]
    assert sorted(m["offset_in"] for m, _ in sw) == [-1.5, -0.5, 0.5, 1.5]
    assert sorted(m["env"] for m, _ in gr) == [0, 1, 2]
    assert sum(ok for _, ok in sw) >= 3 and sum(ok for _, ok in gr) >= 2
    assert len(sw) == 4 and len(gr) == 3
    assert all(ok == m["held_end"] for m, ok in sw)
    assert all(ok == (m["parked_s"] is not None) for m, ok in gr)
    for m, ok in sw + gr:
        if m["parked_s"] is not None:
            assert m["grasped"] and m["grasp_s"] < m["parked_s"] < 90
