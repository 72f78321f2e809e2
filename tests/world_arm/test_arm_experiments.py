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


def test_reduced_swivel_and_grope_runs(tmp_path, capsys):
    """4 swivel trials (one per offset) and 3 grope trials (one per environment, seed 0)
    through the experiment runner: each offset and each environment once, most of them
    successes, a retrieved can parked within the paper's ~2 minutes; docs/arm.md's tables
    from the store."""
    from herbertc.experiment import arm_figures
    store = str(tmp_path / "s.sqlite")
    assert main(["experiment", "run", "swivel", "--trials", "4", "--quiet", "--no-files", "--store", store,
                 "--workers", "1"]) == 0
    assert main(["experiment", "run", "grope", "--trials", "3", "--quiet", "--no-files", "--store", store,
                 "--workers", "1"]) == 0
    db = sqlite3.connect(store)
    got = [(e, json.loads(m), bool(ok)) for e, m, ok in db.execute("select experiment, measures, success from trials")]
    sw = [(m, ok) for e, m, ok in got if e == "swivel"]
    gr = [(m, ok) for e, m, ok in got if e == "grope"]
    assert sorted(m["offset_in"] for m, _ in sw) == [-1.5, -0.5, 0.5, 1.5]
    assert sorted(m["env"] for m, _ in gr) == [0, 1, 2]
    assert sum(ok for _, ok in sw) >= 3 and sum(ok for _, ok in gr) >= 2
    assert len(sw) == 4 and len(gr) == 3
    assert all(ok == m["held_end"] for m, ok in sw)
    assert all(ok == (m["parked_s"] is not None) for m, ok in gr)
    for m, ok in sw + gr:
        if m["parked_s"] is not None:
            assert m["grasped"] and m["grasp_s"] < m["parked_s"] < arm.SECONDS
    text = arm_figures.tables(store, store)
    k = sum(ok for _, ok in gr)
    assert f"| grope | 27/30 (90%) | {k}/3 (" in text and "(seed 0) |" in text
    assert "| arm-barrier.toml |" in text and "| -1.5\" |" in text


def test_a_world_parameter_is_checked_before_any_trial_runs(tmp_path, capsys):
    """-P world.palm_rocks_wrist takes 0 or 1 and world.ir_noise a small number (the hand
    model, not the circuit); anything else, or a world name the experiment does not take,
    is a usage error."""
    from herbertc.experiment import runner
    from herbertc.experiment.registry import Variant
    store = str(tmp_path / "s.sqlite")
    assert main(["experiment", "run", "grope", "--trials", "1", "-P", "world.palm_rocks_wrist=2",
                 "--store", store]) == 2
    assert "world.palm_rocks_wrist=2: takes 0 or 1" in capsys.readouterr().err
    assert main(["experiment", "run", "grope", "--trials", "1", "-P", "world.ir_noise=lots", "--store", store]) == 2
    assert "takes a number" in capsys.readouterr().err
    assert main(["experiment", "run", "grope", "--trials", "1", "-P", "world.palm_wrist=0", "--store", store]) == 2
    runner.check_variant(registry.get("grope"), Variant(params=(("world.palm_rocks_wrist", "0"),)))
    assert arm.hand_options((("world.palm_rocks_wrist", "0"), ("world.ir_noise", "0"), ("extend.reach", "5 s"))) \
        == {"palm_rocks_wrist": False, "ir_noise": 0.0}
    assert arm.hand_options(()) == {"palm_rocks_wrist": True, "ir_noise": 0.0}  # the experiments' model
    assert arm.default_world({"world.ir_noise": "0", "world.palm_rocks_wrist": "0"}) == {"world.palm_rocks_wrist": "0"}
    assert registry.get("grope").circuit_params((("world.palm_rocks_wrist", "0"), ("extend.reach", "5 s"))) \
        == (("extend.reach", "5 s"),)


def test_the_kill_table_counts_each_killed_module_against_the_intact_trials(tmp_path):
    """arm_figures.kill_table from a store: the intact row over the indices the kill runs
    used, a module's failures by cause, an unmeasured module said to be so."""
    from herbertc.experiment import arm_figures
    from herbertc.experiment.store import Key, Store

    def measures(**kw):
        return {"env": 0, "offset_in": None, "grasped": True, "grasp_s": 28.0, "parked_s": 54.0, "held_end": True,
                "knocked": False, "turns": 0, "heading_deg": 0.0} | kw

    store = str(tmp_path / "k.sqlite")
    with Store(store) as st:
        def add(name, i, kill, ok, m):
            params = json.dumps({"P": {}, "disable_level": [], "kill": kill, "seconds": 60}, sort_keys=True)
            st.add(Key(name, "h", params, "v"), {"seed": 100 + i, "base_seed": 0, "trial": i, "success": ok,
                                                "measures": m, "trajectory_sha256": None, "files": {},
                                                "backend": "c", "seconds_wall": 1.0, "worker": "w"})
        for i in (0, 1):
            add("grope", i, [], True, measures())
        add("grope", 0, ["stop"], False, measures(parked_s=None, held_end=False))
        add("grope", 0, ["extend"], False, measures(grasped=False, grasp_s=None, parked_s=None, held_end=False))
        add("swivel", 0, ["over"], False, measures(grasped=False, held_end=False, knocked=True))
    text = arm_figures.kill_table(store)
    assert "| (none: intact) | not measured | 1/1 | –; – |" in text  # trial 1 is not a killed trial's index
    assert "| stop | not measured | 0/1 | –; dropped |" in text
    assert "| extend | not measured | 0/1 | –; never grasped |" in text
    assert "| over | 0/1 | not measured | knocked over; – |" in text
    assert "| quench | not measured | not measured |" in text
