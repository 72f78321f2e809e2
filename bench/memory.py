"""Peak memory of a world run with no output requested, against its length (issue 16 item 5).

    python bench/memory.py [--seconds 60,600] [--backend c] [--circuit C] [--scenario S]

Runs `herbertc simulate CIRCUIT --world SCENARIO --seconds N` once per length, each in a
fresh process, and reads that process's peak resident set (getrusage of the child:
`ru_maxrss`).  Target: the longest run's peak within 10% of the shortest's.  With
`--outputs` each run also writes its trajectory CSV (kept in memory to be written), to
show what the rows cost when they are asked for.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def peak_rss(cmd: list[str]) -> tuple[float, float]:
    """(peak RSS in MB, wall seconds) of one command run in a child process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=REPO)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode() if proc.stderr else ""
    if proc.returncode:
        raise SystemExit(f"{' '.join(cmd)}: exit {proc.returncode}\n{err[-2000:]}")
    return usage.ru_maxrss / 1024, wall  # Linux reports KiB


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", default="60,600", help="simulated lengths, comma-separated")
    ap.add_argument("--backend", default="c")
    ap.add_argument("--circuit", default="circuits/navigation.hb")
    ap.add_argument("--scenario", default="world/scenarios/course.toml")
    ap.add_argument("--outputs", action="store_true", help="also a row per length with --trajectory written")
    a = ap.parse_args(argv)
    lengths = [float(x) for x in a.seconds.split(",")]
    base = [sys.executable, "-m", "herbertc", "simulate", a.circuit, "--world", a.scenario, "--backend", a.backend]
    print(f"`herbertc simulate {a.circuit} --world {a.scenario} --backend {a.backend} --seconds N`, "
          "each run in a fresh process\n")
    print("| outputs | seconds | peak RSS MB | wall s | peak vs shortest |\n|---|---:|---:|---:|---:|")
    kinds = [("none", [])]
    with tempfile.TemporaryDirectory(prefix="hb-memory-") as tmp:
        if a.outputs:
            kinds.append(("--trajectory", ["--trajectory", str(Path(tmp) / "run.csv")]))
        for label, extra in kinds:
            first = None
            for n in lengths:
                mb, wall = peak_rss(base + ["--seconds", f"{n:g}"] + extra)
                first = first or mb
                print(f"| {label} | {n:g} | {mb:.1f} | {wall:.1f} | {mb / first:.3f}x |")
                sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
