"""Constant memory with no output requested (issue 16 item 5; measured by
bench/memory.py): `simulate --world` keeps neither the probe rows (WorldController
keep_rows) nor the trajectory rows (cosim.run keep_rows) unless an output asks, and a run
that keeps nothing is the same run, tick for tick; asked for, the trajectory is the same
bytes."""
from __future__ import annotations

import pytest

import herbertc
from helpers import CIRCUITS, ROOT, compile_path

COURSE = ROOT / "world" / "scenarios" / "course.toml"


def test_a_run_without_rows_keeps_none_and_is_the_same_run():
    from herbertc.runtime.cosim import run
    from herbertc.runtime.world_run import WorldController
    from herbertc.world.scenario import load_scenario
    c = compile_path(CIRCUITS / "navigation.hb")
    seen = []
    results = []
    for keep in (True, False):
        poses: list = []
        ctl = WorldController(c, "py", set(), keep_rows=keep)
        results.append(run(load_scenario(COURSE, 2), ctl, duration=6.0, progress=False, keep_rows=keep,
                           on_tick=lambda t, poses=poses: poses.append((t.time, t.pose, tuple(t.commands.items())))))
        seen.append(poses)
    kept, bare = results
    assert bare.rows == [] and ctl.rows == []
    assert bare.ticks == kept.ticks == len(kept.rows) == len(seen[0]) > 100
    assert seen[0] == seen[1]
    assert (bare.contacts, bare.touched, bare.sim_time) == (kept.contacts, kept.touched, kept.sim_time)


def test_a_run_with_no_output_and_no_callback_skips_the_rows_and_probes_and_ends_the_same():
    """Nothing reads a tick's row, drivers or probe when no output and no callback asks
    (issue 16 item 4): the loop skips them all, and the run (base, arm, hand and cans,
    every wire at the end) is the same."""
    from herbertc.runtime.cosim import run
    from herbertc.runtime.world_run import WorldController
    from herbertc.world.scenario import load_scenario
    c = compile_path(CIRCUITS / "examples" / "reach.hb")
    ends = []
    for keep in (True, False):
        ctl = WorldController(c, "py", set(), keep_rows=keep)
        probes = []
        real = ctl.impl.probe
        ctl.impl.probe = lambda: probes.append(1) or real()
        r = run(load_scenario(ROOT / "tests" / "world_body" / "reach.toml"), ctl, duration=12.0, progress=False,
                keep_rows=keep)
        ends.append((r.ticks, r.contacts, r.touched, r.cans, real()))
        assert len(probes) == (r.ticks if keep else 0)
    assert ends[0] == ends[1]
    assert any(p.grasped or p.x != 0.0 for p in ends[0][3])


def test_the_trajectory_asked_for_is_the_same_bytes(tmp_path):
    from herbertc.cli import main
    nav = herbertc.load(CIRCUITS / "navigation.hb")
    nav.run_world(COURSE, seconds=4, seed=5).to_trajectory_csv(tmp_path / "api.csv")
    assert main(["simulate", str(CIRCUITS / "navigation.hb"), "--world", str(COURSE), "--seconds", "4", "--seed", "5",
                 "--trajectory", str(tmp_path / "cli.csv")]) == 0
    assert (tmp_path / "cli.csv").read_bytes() == (tmp_path / "api.csv").read_bytes()
    assert len((tmp_path / "cli.csv").read_text().splitlines()) == 1 + round(4 * nav.clock_hz) + 1


def test_a_run_without_its_trajectory_says_so():
    nav = herbertc.load(CIRCUITS / "navigation.hb")
    run = nav.run_world(COURSE, seconds=1, seed=5, trace=False, trajectory=False)
    assert run.ticks == round(nav.clock_hz) + 1 and run.result.rows == []
    with pytest.raises(ValueError, match="kept no trajectory"):
        run.x
