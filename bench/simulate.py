"""`herbertc simulate --stimulus` on 100k hand ticks with --trace: py against c.

    python bench/simulate.py [--ticks 100000] [--repeat 3]

Two measures, each interleaved py/c/py/c... so both backends see the same machine:
  command  the whole `herbertc simulate circuits/hand.hb --stimulus ... --trace OUT.csv`
           process (start-up, parse, compile, run, CSV), wall seconds, best of --repeat;
  run      inside one process, from a reset controller to a written CSV: the stimulus
           run (runtime/stimulus_run.py: blocks through NAME_run_traced on c, tick by
           tick on py) plus the trace writer; compile and C build excluded.
The two CSVs must be byte-identical (checked).
"""
from __future__ import annotations

import argparse
import filecmp
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
CIRCUIT = REPO / "circuits" / "hand.hb"
STIM = REPO / "circuits" / "stimuli" / "hand-grasp.toml"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ticks", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    from herbertc.driver import compile_file
    from herbertc.interface_of import interface
    from herbertc.runtime.backends import make_controller
    from herbertc.runtime.stimulus import load_stimulus
    from herbertc.runtime.stimulus_run import run_stimulus
    from herbertc.runtime.trace import write_csv
    c = compile_file(str(CIRCUIT)).circuit
    stim = load_stimulus(str(STIM), interface(c))
    ctls = {b: make_controller(c, b, c.param_values) for b in ("py", "c")}
    best = {(m, b): float("inf") for m in ("command", "run") for b in ctls}
    with tempfile.TemporaryDirectory(prefix="hb-simbench-") as tmp:
        for _ in range(a.repeat):
            for b, ctl in ctls.items():
                out = Path(tmp) / f"cmd-{b}.csv"
                t0 = time.perf_counter()
                subprocess.run([sys.executable, "-m", "herbertc", "simulate", str(CIRCUIT), "--stimulus", str(STIM),
                                "--ticks", str(a.ticks), "--backend", b, "--trace", str(out)], check=True,
                               capture_output=True)
                best["command", b] = min(best["command", b], time.perf_counter() - t0)
                ctl.reset()
                t0 = time.perf_counter()
                _, rows = run_stimulus(ctl, stim, a.ticks, trace=True)
                write_csv(str(Path(tmp) / f"run-{b}.csv"), ctl.columns, rows)
                best["run", b] = min(best["run", b], time.perf_counter() - t0)
        for m in ("cmd", "run"):
            if not filecmp.cmp(Path(tmp) / f"{m}-py.csv", Path(tmp) / f"{m}-c.csv", shallow=False):
                raise SystemExit(f"{m}: the py and c traces differ")
    print(f"hand.hb on {STIM.name}, {a.ticks:,} ticks, --trace; best of {a.repeat}, interleaved")
    print("| measure | py s | c s | py/c |")
    print("|---|---:|---:|---:|")
    for m in ("command", "run"):
        py, cc = best[m, "py"], best[m, "c"]
        print(f"| {m} | {py:.3f} | {cc:.3f} | {py / cc:.1f}x |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
