"""One trial, as a worker runs it: compile the circuit (once per worker and variant), load
the scenario with the trial's seed, run the world, take the measures.

Everything a worker needs travels in a TrialSpec (plain, picklable data), and the result
comes back as a dict row for the store, so the same function serves the local process
pool and Dask workers.
"""
from __future__ import annotations

import hashlib
import os
import socket
import time
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from . import registry
from .registry import Experiment, Variant

if TYPE_CHECKING:
    from herbertc.ir import Circuit
    from herbertc.runtime.cosim import Result
    from herbertc.runtime.world_run import WorldController
    from herbertc.world.scenario import Scenario


@dataclass(frozen=True)
class TrialSpec:
    experiment: str
    index: int          # i in (S, NAME, i); -1 for an explicit world seed
    base_seed: int      # S
    seed: int           # the world seed
    variant: Variant
    backend: str
    files_dir: str | None  # where to write the trajectory CSV (None: not written)


@dataclass
class WorldRun:
    """A trial's run in the world: the pose per controller tick, contacts, who drove."""

    seed: int
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    contacts: int
    touched: list
    drivers_t: list
    drivers_r: list
    csv_text: str
    stalled: np.ndarray | None = None  # the base's stall sensor per tick (0/1)


def expand_kill(circuit, names) -> set[str]:
    """Module names for --kill: a space table's name (veer) stands for all its agents."""
    out = set()
    for n in names:
        if n in circuit.modules:
            out.add(n)
        else:
            out |= {m.name for m in circuit.modules.values() if m.array == n}
    return out


def kill_names(circuit) -> list[str]:
    """What --kill accepts and --kill-each iterates: plain modules, and each space table once."""
    seen: list[str] = []
    for m in circuit.modules.values():
        n = m.array or m.name
        if n not in seen:
            seen.append(n)
    return seen


def compile_circuit(path: str, params: tuple[tuple[str, str], ...]):
    """The circuit with `params` applied, or a UserError with the compiler's diagnostics."""
    return _compiled(path, params)


@lru_cache(maxsize=None)
def _compiled(path: str, params: tuple[tuple[str, str], ...]):
    from herbertc.driver import compile_file
    from herbertc.passes.context import Options
    from herbertc.errors import UserError
    res = compile_file(path, Options(params=dict(params)))
    if not res.ok:
        raise UserError(None, f"{path} does not compile with {dict(params) or 'its defaults'}:\n"
                        + res.diags.render().rstrip())
    return res.circuit


@dataclass(frozen=True)
class OnBoards:
    """A trial on the hardware of TR 1151 §2.3 (herbertc/hardware): every board on its own
    clock within ±skew (a fraction) with random phase, serial links at `baud` (the rest
    as HardwareConfig's)."""

    skew: float
    baud: float
    phase: bool = True
    suppressor_s: float | None = None
    expire_tau: bool = False


# The hardware the trial running in this context is on (None: one global tick).  Set by
# `on_boards` around a trial function, so every trial -- a world run, the arm's, the
# creature's -- runs on boards without knowing it: they all take their controller here.
_ON_BOARDS: ContextVar[tuple[OnBoards, int] | None] = ContextVar("on_boards", default=None)


@contextmanager
def on_boards(hw: OnBoards, seed: int):
    """Controllers made inside are the boards of `hw`, their clocks drawn from `seed`."""
    token = _ON_BOARDS.set((hw, seed))
    try:
        yield
    finally:
        _ON_BOARDS.reset(token)


def _controller(path: str, params: tuple, disabled: frozenset, backend: str):
    """The trial's controller: one per worker and variant (the C library is built, or
    fetched from the cache, once, then reset for every trial); on boards inside
    `on_boards`, their clocks drawn from the trial's seed."""
    hw = _ON_BOARDS.get()
    if hw is None:
        return _sync_controller(path, params, disabled, backend)
    boards, seed = hw
    from herbertc.hardware.sim import engine_for
    ctl = _board_controller(path, params, disabled, engine_for(backend), boards)
    ctl.impl.reseed(seed)  # the run's reset() draws the clocks
    return ctl


@lru_cache(maxsize=None)
def _sync_controller(path: str, params: tuple, disabled: frozenset, backend: str):
    from herbertc.runtime.world_run import WorldController
    c = _compiled(path, params)
    ctl = WorldController(c, backend, set(disabled))
    ctl.rows = _LastRow()  # only the drivers are needed, not every wire of every tick
    return ctl


@lru_cache(maxsize=None)
def _board_controller(path: str, params: tuple, disabled: frozenset, engine: str, boards: OnBoards):
    from herbertc.hardware.sim import HardwareConfig, HardwareController
    from herbertc.runtime.world_run import WorldController
    c = _compiled(path, params)
    # wires=False: the motor controllers skip the signals and top-level monostables,
    # which only the trace shows (a trial keeps the drivers, not every wire)
    cfg = HardwareConfig(skew=boards.skew, baud=boards.baud, phase=boards.phase, suppressor_s=boards.suppressor_s,
                         expire_tau=boards.expire_tau)
    impl = HardwareController(c, cfg, c.param_values, set(disabled), engine=engine, wires=False)
    ctl = WorldController(c, engine, set(disabled), impl=impl)
    ctl.rows = _LastRow()
    return ctl


class _LastRow(list):
    """Keep only the last probe row (WorldController.drivers reads rows[-1])."""

    def append(self, row) -> None:
        if len(self):
            self[0] = row
        else:
            super().append(row)


def _disabled(c, variant: Variant) -> frozenset:
    return frozenset(expand_kill(c, variant.kill) | set(variant.disable_level))


def _run_world(exp: Experiment, seed: int, variant: Variant, ctl, keep_scans: bool = False, scenario=None,
               prepare=None):
    """The trial's world run with controller `ctl`: (scenario, cosim Result), in the
    experiment's scenario file loaded with `seed`, or in `scenario` (a Scenario already
    built, e.g. a generated layout).  `prepare(scenario, seed)`, if given, returns the
    scenario to run instead (a trial that places its objects by the seed, e.g. the
    visual-centring can)."""
    from herbertc.runtime.cosim import run
    from herbertc.world.scenario import load_scenario
    sc = scenario if scenario is not None else load_scenario(registry.scenario_path(exp), seed)
    if prepare is not None:
        sc = prepare(sc, seed)
    seconds = variant.seconds if variant.seconds is not None else exp.seconds
    return sc, run(sc, ctl, duration=seconds, progress=False, keep_scans=keep_scans)


@dataclass
class Replay:
    """A trial run again with every wire kept, for its HTML page (herbertc/viewer)."""

    circuit: "Circuit"
    controller: "WorldController"  # its columns and every tick's row
    scenario: "Scenario"
    result: "Result"

    @property
    def trajectory_sha256(self) -> str:
        return hashlib.sha256(self.result.csv_text().encode()).hexdigest()


def replay(exp: Experiment, seed: int, variant: Variant, backend: str) -> Replay:
    """Run a world trial again, keeping every wire of every tick.  The run is the stored
    trial's (same seed, same code): the caller compares `trajectory_sha256` with the
    store's to be sure."""
    from herbertc.runtime.world_run import WorldController
    if exp.trial is not None:
        raise ValueError(f"experiment {exp.name} runs a custom trial: no world run to replay")
    c = _compiled(str(registry.circuit_path(exp)), variant.params)
    ctl = WorldController(c, backend, set(_disabled(c, variant)))
    sc, r = _run_world(exp, seed, variant, ctl, keep_scans=True)
    return Replay(c, ctl, sc, r)


def world_run(exp: Experiment, seed: int, variant: Variant, backend: str, scenario=None,
              prepare=None) -> WorldRun:
    """The trial's run (in `scenario` when given: a generated layout; `prepare`: see _run_world)."""
    path = str(registry.circuit_path(exp))
    c = _compiled(path, variant.params)
    ctl = _controller(path, variant.params, _disabled(c, variant), backend)
    return pack_world_run(seed, *_run_world(exp, seed, variant, ctl, scenario=scenario, prepare=prepare))


def pack_world_run(seed: int, sc, r) -> WorldRun:
    """A cosim Result as the WorldRun the measures read."""
    col = r.columns.index
    a = np.array([[row[col("time_s")], row[col("x_m")], row[col("y_m")], row[col("heading_deg")]] for row in r.rows])
    turn = col("driver_rotate" if "driver_rotate" in r.columns else "driver_steer")  # steer: graded (§6.4)
    return WorldRun(seed, a[:, 0], a[:, 1], a[:, 2], a[:, 3], r.contacts, list(r.touched),
                    [row[col("driver_translate")] for row in r.rows], [row[turn] for row in r.rows],
                    r.csv_text(), np.array([row[col("stalled")] for row in r.rows]))


def execute(spec: TrialSpec) -> dict:
    """Run one trial; the store's row (without the key columns the parent adds)."""
    exp = registry.get(spec.experiment)
    t0 = time.perf_counter()
    if exp.trial is not None and exp.indexed:
        run = exp.trial(exp, spec.seed, spec.variant, spec.backend, spec.index)
    else:
        run = (exp.trial or world_run)(exp, spec.seed, spec.variant, spec.backend)
    measures = {k: _plain(v) for k, v in exp.measure(run).items()}
    files = {}
    digest = None
    text = getattr(run, "csv_text", None)
    if text is not None:
        digest = hashlib.sha256(text.encode()).hexdigest()
        if spec.files_dir:
            d = Path(spec.files_dir) / spec.experiment
            d.mkdir(parents=True, exist_ok=True)
            p = d / f"{spec.seed:010d}-{digest[:12]}.csv"
            if not p.exists():  # content-addressed: an identical trial writes an identical file
                from herbertc.outputs import atomic_write
                atomic_write(p, text)
            files["trajectory"] = str(p)
    return {"experiment": spec.experiment, "trial": spec.index, "base_seed": spec.base_seed, "seed": spec.seed,
            "success": bool(exp.success(measures)), "measures": measures, "trajectory_sha256": digest,
            "files": files, "backend": spec.backend, "seconds_wall": time.perf_counter() - t0,
            "worker": f"{socket.gethostname()}:{os.getpid()}"}


def _plain(v):
    """JSON-safe and exact: numpy scalars to Python, NaN to None."""
    if v is None:
        return None
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    f = float(v)
    return None if f != f else f


@lru_cache(maxsize=None)
def code_version() -> str:
    """herbertc's version and a hash of every source file a trial's outcome depends on
    (compiler, runtime, world, scenarios, robot files, the experiment entries): an edit
    to any of them makes stored trials stale, so they are run again."""
    import herbertc
    from herbertc import runtime, world
    h = hashlib.sha256()
    skip = {"cli.py", "report.py", "runner.py", "store.py", "summary.py", "stats.py", "ablate.py", "sweep.py"}
    for pkg in (herbertc, runtime, world):
        root = Path(str(pkg.__file__)).resolve().parent
        for p in sorted(root.rglob("*")):
            if p.suffix not in (".py", ".lark", ".toml") or "__pycache__" in p.parts:
                continue
            if p.parent.name == "experiment" and p.name in skip:
                continue
            if pkg is herbertc and p.relative_to(root).parts[0] in ("runtime", "world"):
                continue
            h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    return f"{herbertc.__version__}+{h.hexdigest()[:12]}"


def circuit_hash(exp: Experiment) -> str:
    """SHA-256 of the circuit's source files (every file the compile read)."""
    c = compile_circuit(str(registry.circuit_path(exp)), ())
    h = hashlib.sha256()
    for f in c.files:
        h.update(Path(f).name.encode() + b"\0" + Path(f).read_bytes() + b"\0")
    return h.hexdigest()[:16]
