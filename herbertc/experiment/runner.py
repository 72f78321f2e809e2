"""Planning and running trials: which are missing from the store, and where they run.

Two executors with one interface: a local process pool (the default, one worker per
core) and Dask distributed (a scheduler's address, or a LocalCluster of K worker
processes).  Workers return rows; only this process writes the store, committing each
row as it arrives.  Ctrl-C stops handing out trials, waits for the running ones (a
second Ctrl-C drops them) and keeps everything finished.
"""
from __future__ import annotations

import multiprocessing
import os
import signal
import sys
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Sequence

from herbertc.errors import UsageError, UserError
from herbertc.suggest import did_you_mean

from . import registry, trial
from .registry import Experiment, Variant
from .seeding import trial_seed
from .store import Key, Store
from .trial import TrialSpec


@dataclass
class Plan:
    """One (experiment, variant) cell of a command: the trials it wants, and those missing."""

    exp: Experiment
    variant: Variant
    key: Key
    wanted: list[TrialSpec]
    missing: list[TrialSpec]
    ran: int = 0

    @property
    def seeds(self) -> set[int]:
        return {s.seed for s in self.wanted}


def default_backend() -> str:
    """The C backend when a compiler is there (every backend gives the same trajectory)."""
    from herbertc.backend_c.build import unavailable
    return "py" if unavailable() else "c"


def check_variant(exp: Experiment, variant: Variant) -> None:
    """Check the variant's -P, --kill and --disable-level names against the experiment's
    circuit (a wrong one is a usage error), then compile it with the -P values: a user
    mistake is reported before any trial runs."""
    path = str(registry.circuit_path(exp))
    c = trial.compile_circuit(path, ())
    for flag, names, pool, what in (("-P", [k for k, _ in variant.params], list(c.params) + list(exp.world_params),
                                     "parameter"),
                                    ("--kill", variant.kill, trial.kill_names(c), "module"),
                                    ("--disable-level", variant.disable_level, list(c.levels), "level")):
        for n in names:
            if n not in pool and n not in c.modules:
                raise UsageError(f"{flag} {n}: {exp.circuit} (experiment {exp.name}) has no {what} '{n}'\n"
                                 f"  help: {did_you_mean(n, pool, what)}")
    for n, v in variant.params:
        if n in exp.world_params:
            try:
                exp.world_params[n](v)
            except ValueError as e:
                raise UsageError(f"-P {n}={v}: {e}") from None
    trial.compile_circuit(path, exp.circuit_params(variant.params))


def check_names(names: Sequence[str]) -> None:
    """Every NAME is a registered experiment (a usage error otherwise)."""
    for n in names:
        if n not in registry.names():
            raise UsageError(f"no experiment named '{n}'\n  help: "
                             f"{did_you_mean(n, registry.names()) or 'experiments: ' + ', '.join(registry.names())}"
                             " (`herbertc experiment list`)")


def plan(store: Store, names: Sequence[str], variants: Sequence[Variant], trials: int, base_seed: int,
         backend: str, fresh: bool = False, files_dir: str | None = None,
         seeds: Sequence[int] | None = None) -> list[Plan]:
    """The trials of every (name, variant); `seeds` gives explicit world seeds instead of
    deriving them from (base_seed, name, i)."""
    if trials < 1 and seeds is None:
        raise UserError(None, f"--trials {trials}: at least one trial", hint="e.g. --trials 20")
    check_names(names)
    exps = [registry.get(n) for n in dict.fromkeys(names)]
    code = trial.code_version()
    plans = []
    for exp in exps:
        chash = trial.circuit_hash(exp)
        for v in variants:
            check_variant(exp, v)
            key = Key(exp.name, chash, v.key(), code)
            if seeds is not None:
                wanted = [TrialSpec(exp.name, -1, -1, int(s), v, backend, files_dir) for s in seeds]
            else:
                name = exp.seeds_of or exp.name
                wanted = [TrialSpec(exp.name, i, base_seed, trial_seed(base_seed, name, i), v, backend, files_dir)
                          for i in range(trials)]
            if fresh:
                store.delete(key)
            have = store.seeds(key)
            plans.append(Plan(exp, v, key, wanted, [s for s in wanted if s.seed not in have]))
    return plans


# ------------------------------------------------------------------------------ executors
def _worker_init() -> None:
    # Ctrl-C is the parent's to handle: a worker finishes its trial and is shut down.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalPool:
    """A process pool on this machine (spawned workers: no state leaks in from the parent)."""

    def __init__(self, workers: int):
        self.workers = max(1, workers)
        self.ex = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"),
                                      initializer=_worker_init)

    def describe(self) -> str:
        return f"{self.workers} local worker{'s' if self.workers != 1 else ''}"

    def submit(self, spec: TrialSpec):
        return self.ex.submit(trial.execute, spec)

    @staticmethod
    def result(f) -> dict:
        return f.result()

    def wait_any(self, futures: set) -> tuple[set, set]:
        return wait(futures, return_when=FIRST_COMPLETED)

    def cancel(self, futures: set) -> set:
        """Cancel what has not started; the futures still running."""
        return {f for f in futures if not f.cancel()}

    def close(self) -> None:
        self.ex.shutdown(wait=True, cancel_futures=True)


class DaskPool:
    """Dask distributed: a scheduler's address, or a LocalCluster of worker processes."""

    def __init__(self, address: str | None = None, local_workers: int | None = None):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise UserError(None, "--scheduler and --dask-local need Dask distributed",
                            hint="pip install 'herbertc[dask]' (or pip install distributed)") from None
        self.cluster = None
        try:
            if address is None:
                # Ctrl-C is this process's to handle: worker processes started while SIGINT is
                # ignored inherit that (Python and asyncio leave an ignored SIGINT alone).
                old = signal.signal(signal.SIGINT, signal.SIG_IGN)
                try:
                    cluster = LocalCluster(n_workers=local_workers, threads_per_worker=1, processes=True,
                                           dashboard_address=":0", silence_logs=40)
                finally:
                    signal.signal(signal.SIGINT, old)
                self.cluster = cluster
                self.client = Client(cluster)
                address = cluster.scheduler_address
            else:
                self.client = Client(address, timeout="10s")
        except OSError as e:
            raise UserError(None, f"--scheduler {address}: cannot reach the Dask scheduler ({e})",
                            hint="start one with `dask scheduler` and workers with `dask worker ADDRESS`") from None
        self.address = address
        self.workers = max(1, len(self.client.scheduler_info().get("workers", {})))

    def describe(self) -> str:
        n = len(self.client.scheduler_info().get("workers", {}))
        return f"Dask at {self.address} ({n} worker{'s' if n != 1 else ''})"

    def submit(self, spec: TrialSpec):
        return self.client.submit(trial.execute, spec, pure=False)

    @staticmethod
    def result(f) -> dict:
        try:
            return f.result()
        except RuntimeError as e:
            if "deserializ" not in str(e):
                raise
            raise UserError(None, "the Dask scheduler or a worker cannot load herbertc's trials "
                            f"({str(e).splitlines()[0]})",
                            hint="run `dask scheduler` and `dask worker` from an environment with this herbertc "
                                 "installed (pip install -e '.[dask]', the same commit)") from None

    def wait_any(self, futures: set) -> tuple[set, set]:
        from distributed import wait as dwait
        res = dwait(list(futures), return_when="FIRST_COMPLETED")
        return set(res.done), set(res.not_done)

    def cancel(self, futures: set) -> set:
        self.client.cancel([f for f in futures if f.status == "pending"])
        return {f for f in futures if f.status not in ("cancelled",)}

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def make_executor(workers: int | None = None, scheduler: str | None = None, dask_local: int | None = None):
    if scheduler and dask_local:
        raise UserError(None, "give --scheduler or --dask-local, not both")
    if scheduler or dask_local:
        return DaskPool(scheduler, dask_local)
    return LocalPool(workers or os.cpu_count() or 1)


# ------------------------------------------------------------------------------ running
@dataclass
class Outcome:
    plans: list[Plan]
    interrupted: bool = False
    executor: str = ""
    new_rows: list[dict] = field(default_factory=list)


def execute(plans: list[Plan], store: Store, executor, quiet: bool = False) -> Outcome:
    """Run every missing trial of `plans` on `executor`, storing each row as it returns."""
    todo = [(p, s) for p in plans for s in p.missing]
    out = Outcome(plans, executor=executor.describe() if todo else "")
    if not todo:
        return out
    bar = _progress(len(todo), quiet)
    successes = 0
    pending: dict = {}
    queue = iter(todo)
    window = 4 * executor.workers  # a bounded queue: Ctrl-C has little to cancel

    def refill() -> None:
        for p, s in queue:
            pending[executor.submit(s)] = p
            if len(pending) >= window:
                break

    def collect(done) -> None:
        nonlocal successes
        for f in done:
            p = pending.pop(f)
            row = executor.result(f)
            if store.add(p.key, row):
                p.ran += 1
                out.new_rows.append(row)
            successes += row["success"]
            bar.set_postfix_str(f"{successes} successes", refresh=False)
            bar.update(1)

    try:
        refill()
        while pending:
            done, _ = executor.wait_any(set(pending))
            collect(done)
            refill()
    except KeyboardInterrupt:
        out.interrupted = True
        running = executor.cancel(set(pending))
        for f in set(pending) - running:
            pending.pop(f)
        bar.write(f"interrupted: finishing {len(running)} running trial(s) (Ctrl-C again to drop them)",
                  file=sys.stderr)
        try:
            while pending:
                done, _ = executor.wait_any(set(pending))
                collect(d for d in done if not d.cancelled())
                for d in done:
                    pending.pop(d, None)
        except KeyboardInterrupt:
            pass
    finally:
        bar.close()
    return out


def _progress(total: int, quiet: bool):
    from tqdm import tqdm
    return tqdm(total=total, unit="trial", disable=quiet, file=sys.stderr, dynamic_ncols=True,
                desc="trials", smoothing=0.1)


def run_seeds(name: str, seeds: Sequence[int], variant: Variant | None = None, backend: str | None = None,
              workers: int | None = None) -> list[dict]:
    """Trials of `name` at explicit world seeds, without a store (tests and scripts):
    the rows in the order of `seeds`."""
    exp = registry.get(name)
    v = variant or Variant()
    check_variant(exp, v)
    specs = [TrialSpec(exp.name, -1, -1, int(s), v, backend or default_backend(), None) for s in seeds]
    n = min(len(specs), workers or os.cpu_count() or 1)
    if n <= 1:
        return [trial.execute(s) for s in specs]
    with ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn")) as ex:
        return list(ex.map(trial.execute, specs))
