"""The experiments on the boards of TR 1151 §2.3 (herbertc/experiment/hardware.py): every
synchronous entry's trial (a world run, the arm's grope, the creature's collect) runs on
boards through trial.on_boards; with --backend c on the boards' C firmware, the same
bytes as the reference boards; in the hardware's limit, the synchronous trial."""
from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from herbertc.experiment import registry
from herbertc.experiment import trial as T
from herbertc.experiment.registry import Variant
from herbertc.experiment.trial import OnBoards, TrialSpec, execute, on_boards
from herbertc.hardware.sim import HardwareConfig, HardwareController
from herbertc.interface_of import interface
from herbertc.runtime.stimulus import load_stimulus

from herbertc.cli import main

from helpers import ROOT, c_backend_available, compile_path

needs_cc = pytest.mark.skipif(c_backend_available() is not None, reason=str(c_backend_available()))


def _reference_boards(monkeypatch) -> None:
    """Every controller a trial takes is a fresh HardwareController on the reference
    semantics with every wire (what `simulate --hardware` runs), not the runner's."""
    from herbertc.runtime.world_run import WorldController

    def fresh(path, params, disabled, backend):
        hw = T._ON_BOARDS.get()
        assert hw is not None
        boards, seed = hw
        c = T._compiled(path, params)
        cfg = HardwareConfig(seed=seed, skew=boards.skew, baud=boards.baud, expire_tau=boards.expire_tau)
        return WorldController(c, "ref", set(disabled), impl=HardwareController(c, cfg, c.param_values, set(disabled)))
    monkeypatch.setattr(T, "_controller", fresh)


def _specs(name: str, seconds: float, n: int = 2, off: tuple = ()) -> list[TrialSpec]:
    from herbertc.experiment.seeding import trial_seed
    exp = registry.get(name)
    v = Variant.make(disable_level=off, seconds=seconds)
    return [TrialSpec(name, i, 0, trial_seed(0, exp.seeds_of or name, i), v, "c", None) for i in range(n)]


# A trial on C boards is the reference boards' trial.  Two trials in a row: the second runs on
# the boards the first built, reseeded and reset.  collect (herbert.hb: eight boards, 100 Hz)
# costs about a second of wall time per two ticks on the reference boards: --long only.
# A board switched off (Grip: the hand's GRAB) runs on both engines too.
BIT_IDENTICAL = [("door-hw-s20-b300", 6.0, ()), ("grope-hw-s10-b1200", 6.0, ()), ("grope-hw-s20-b300", 4.0, ("Grip",)),
                 ("grope-hw-s0-b300-tau", 4.0, ()),
                 pytest.param("collect-hw-s20-b300", 1.0, (), marks=pytest.mark.long)]


@needs_cc
@pytest.mark.parametrize("name,seconds,off", BIT_IDENTICAL)
def test_a_trial_on_c_boards_is_the_reference_boards_trial(name, seconds, off, monkeypatch):
    specs = _specs(name, seconds, off=off)
    on_c = [execute(s) for s in specs]
    base = name.split("-hw-")[0]
    synchronous = [execute(TrialSpec(base, s.index, 0, s.seed, s.variant, "c", None)) for s in specs]
    _reference_boards(monkeypatch)
    on_ref = [execute(s) for s in specs]
    for c, r in zip(on_c, on_ref):
        assert (c["trajectory_sha256"], c["measures"]) == (r["trajectory_sha256"], r["measures"])
    # the boards matter: not every trial on them is the synchronous one
    assert {r["trajectory_sha256"] for r in on_c} != {r["trajectory_sha256"] for r in synchronous}


@needs_cc
def test_a_grope_trial_in_the_hardwares_limit_is_the_synchronous_trial():
    """No skew, no phase, infinite baud, a suppressor time constant under one tick: the arm
    (swivel.hb's seven boards) retrieves the can exactly as on one global tick."""
    grope = registry.get("grope")
    spec = _specs("grope", 35.0, 1)[0]  # the first grasp comes at about 28 s on this seed
    sync = grope.trial(grope, spec.seed, spec.variant, "c", 0)
    with on_boards(OnBoards(0.0, math.inf, phase=False, suppressor_s=0.005), spec.seed):
        hw = grope.trial(grope, spec.seed, spec.variant, "c", 0)
    assert sync.holding.any() and hw.csv_text == sync.csv_text


def test_stretching_the_expiry_holds_every_command_for_the_suppressors_time_constant():
    from herbertc.hardware.sim import stretch_expiry
    c = compile_path(ROOT / "circuits/swivel.hb")
    hw = HardwareController(c, HardwareConfig(baud=1200.0, expire_tau=True), c.param_values)
    want = math.ceil(hw.tau * float(c.clock_hz))
    assert want == 4 and c.actuators["arm"].expire.ticks == 1  # 35 ms at 1200 baud; arm.hb's one 10 ms tick
    assert {a.expire.ticks for a in hw.c.actuators.values()} == {want}
    assert hw.c.entity(hw.c.actuators["arm"].key) is hw.c.actuators["arm"]  # the schedule sees the new one
    assert stretch_expiry(c, 1).actuators["arm"] is c.actuators["arm"]  # nothing shorter: unchanged


def test_reseeding_and_resetting_the_boards_is_a_fresh_run():
    c = compile_path(ROOT / "circuits/hand.hb")  # three boards
    st = load_stimulus(str(ROOT / "circuits/stimuli/hand-grasp.toml"), interface(c))
    s = list(st.ticks(st.length))
    used = HardwareController(c, HardwareConfig(seed=1), c.param_values)
    first = [(used.step(i), used.probe()) for i in s]
    used.reseed(2)
    used.reset()
    again = [(used.step(i), used.probe()) for i in s]
    fresh = HardwareController(c, HardwareConfig(seed=2), c.param_values)
    assert again == [(fresh.step(i), fresh.probe()) for i in s] and again != first


@pytest.mark.parametrize("engine", ["ref", pytest.param("c", marks=needs_cc)])
def test_without_wires_the_boards_give_the_same_commands_drivers_and_packets(engine):
    """wires=False (the runner's boards) skips the signals and top-level monostables, which
    only the trace shows: every command, winner, module, node and link column is the same."""
    c = compile_path(ROOT / "circuits/navigation.hb")
    st = load_stimulus(str(ROOT / "circuits/stimuli/navigation-space.toml"), interface(c))
    s = list(st.ticks(st.length))
    full = HardwareController(c, HardwareConfig(seed=4), c.param_values, engine=engine)
    lean = HardwareController(c, HardwareConfig(seed=4), c.param_values, engine=engine, wires=False)
    left_out = {i for i, col in enumerate(full.columns)
                if col.group == "signal" or (col.group == "mono" and col.entity.module is None)}
    assert left_out and any(col.group == "winner" for col in full.columns)
    seen = set()
    for inp in s:
        assert full.step(inp) == lean.step(inp)
        a, b = full.probe(), lean.probe()
        assert [v for i, v in enumerate(a) if i not in left_out] == [v for i, v in enumerate(b) if i not in left_out]
        assert all(b[i] is None for i in left_out)
        seen |= {i for i in left_out if a[i]}
    assert seen  # the full trace does carry those wires


def test_grope_and_collect_on_boards_are_registered_and_paired_with_their_seeds(tmp_path):
    from herbertc.experiment.runner import plan
    from herbertc.experiment.store import Store
    names = registry.names()
    want = {f"{b}-hw-s{s}-b{r}" for b in ("grope", "collect") for s in (0, 10, 20) for r in (300, 1200)}
    assert want <= set(names)
    for n in want:
        e, sync = registry.get(n), registry.get(n.split("-hw-")[0])
        assert (e.measure, e.success, e.seconds, e.indexed, e.seeds_of) == (
            sync.measure, sync.success, sync.seconds, sync.indexed, sync.name)
    with Store(tmp_path / "plan.sqlite") as st:
        p = plan(st, ["grope", "grope-hw-s20-b300", "door", "door-hw-s20-b300"], [Variant()], 3, 0, "c")
    seeds = {pl.exp.name: [s.seed for s in pl.wanted] for pl in p}
    assert seeds["grope"] == seeds["grope-hw-s20-b300"]
    assert seeds["door"] != seeds["door-hw-s20-b300"]  # the course's and door's tables drew their own


@needs_cc
def test_grope_on_boards_runs_through_the_runner_and_fills_the_tables(tmp_path, monkeypatch):
    from herbertc.experiment.hardware import asynchrony_tables
    monkeypatch.chdir(tmp_path)
    store = str(tmp_path / "t.sqlite")
    for args in (["grope", "grope-hw-s0-b1200"], ["grope", "grope-hw-s20-b300", "--disable-level", "Grip"]):
        assert main(["experiment", "run", *args, "--trials", "2", "--seconds", "3", "--store", store,
                       "--workers", "1", "--no-files", "--quiet"]) == 0
    table = asynchrony_tables(store)
    grope = next(line for line in table.splitlines() if line.startswith("| grope |")).split(" | ")
    assert grope[1].startswith("0/2 (") and grope[5].startswith("0/2 (") and grope[2] == "–"
    assert "| Grip | 0/2 (" in table and "| grope: run | trials |" in table
    paired = next(line for line in table.splitlines() if line.startswith("| ±0%, 1200 baud | 2 |"))
    assert paired.endswith(" 2/2 |")  # 3 s: neither run retrieves the can


@needs_cc
def test_the_boards_c_build_cache_is_safe_under_concurrent_workers(tmp_path):
    """Two processes run the same trial on C boards into an empty build cache at once: both
    get the same trajectory, the cache holds the boards' libraries and nothing half-built,
    and a third run builds nothing new."""
    code = ("import sys; sys.path.insert(0, %r); from test_hardware_experiments import _specs; "
            "from herbertc.experiment.trial import execute; "
            "print(execute(_specs('grope-hw-s0-b300', 0.5, 1)[0])['trajectory_sha256'])" % str(ROOT / "tests"))
    env = {**os.environ, "HERBERTC_CACHE": str(tmp_path / "cache")}

    def run(k: int) -> list[str]:
        procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  text=True, env=env, cwd=ROOT) for _ in range(k)]
        outs = [p.communicate(timeout=300) for p in procs]
        assert all(p.returncode == 0 for p in procs), [o[1][-2000:] for o in outs]
        return [o[0].strip() for o in outs]
    first = run(2)
    assert len(set(first)) == 1
    built = sorted(f.name for f in (tmp_path / "cache").iterdir())
    assert not [n for n in built if n.startswith(".")], built  # no .build-* directory or temporary left behind
    assert len([n for n in built if n.endswith(".so")]) >= 7, built  # swivel.hb's seven boards, a library each
    stamps = {f.name: f.stat().st_mtime_ns for f in (tmp_path / "cache").iterdir()}
    assert run(1) == first[:1]
    assert {f.name: f.stat().st_mtime_ns for f in (tmp_path / "cache").iterdir()} == stamps
