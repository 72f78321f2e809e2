"""Trials per second of `herbertc experiment run` on 1 and 2 local workers and on a
2-worker Dask LocalCluster, in one run.

    python bench/experiment.py [--experiment door] [--trials 16] [--seconds S]

Each configuration runs the same trials (seeds from (0, NAME, i)) into a fresh store in
a temporary directory, through the same planner and executor as the command line.  Two
rates per configuration: "total" counts from before the pool or cluster starts to the
last stored row (start-up, imports and the per-worker compile included); "steady"
counts the trials after the first one returned, over the time since then — what a long
sweep sees.  The rows stored by every configuration are compared: they must be
identical.
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import tempfile
import time
from pathlib import Path


def measure(name: str, trials: int, seconds: float | None, make_executor, store_path: Path) -> dict:
    from herbertc.experiment import runner
    from herbertc.experiment.registry import Variant
    from herbertc.experiment.store import Store
    stamps: list[float] = []
    with Store(store_path) as store:
        t0 = time.perf_counter()
        ex = make_executor()
        try:
            plans = runner.plan(store, [name], [Variant.make(seconds=seconds)], trials, 0, runner.default_backend())
            real_add = store.add

            def add(key, row):  # time-stamp each stored row
                stamps.append(time.perf_counter())
                return real_add(key, row)

            store.add = add
            runner.execute(plans, store, ex, quiet=True)
        finally:
            ex.close()
        rows = store.outcome_rows()
    total = stamps[-1] - t0
    steady = (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 1 else float("nan")
    return {"trials": len(stamps), "total_s": total, "total_rate": len(stamps) / total, "steady_rate": steady,
            "rows": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--experiment", default="door")
    ap.add_argument("--trials", type=int, default=16)
    ap.add_argument("--seconds", type=float, default=None, help="simulated seconds per trial (default: the experiment's)")
    a = ap.parse_args()
    from herbertc.experiment import runner
    configs = [("1 local worker", lambda: runner.LocalPool(1)),
               ("2 local workers", lambda: runner.LocalPool(2)),
               ("Dask LocalCluster, 2 workers", lambda: runner.DaskPool(local_workers=2))]
    print(f"{a.experiment}, {a.trials} trials, backend {runner.default_backend()}, Python {platform.python_version()}, "
          f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at start", file=sys.stderr)
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (label, make) in enumerate(configs):
            results[label] = measure(a.experiment, a.trials, a.seconds, make, Path(tmp) / f"s{i}.sqlite")
    base = results["1 local worker"]
    print("| configuration | trials | wall s | trials/s (total) | trials/s (steady) | steady vs 1 worker |")
    print("|---|---:|---:|---:|---:|---:|")
    for label, r in results.items():
        print(f"| {label} | {r['trials']} | {r['total_s']:.1f} | {r['total_rate']:.2f} | {r['steady_rate']:.2f} | "
              f"{r['steady_rate'] / base['steady_rate']:.2f}x |")
    same = all(r["rows"] == base["rows"] for r in results.values())
    print(f"\nstored rows identical across configurations: {'yes' if same else 'NO'}; "
          f"load average {os.getloadavg()[0]:.1f} at the end")
    if not same:
        sys.exit(1)


if __name__ == "__main__":
    main()
