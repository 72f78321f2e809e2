"""Re-measure every table of docs/performance.md in one run on one machine.

    python bench/all.py [--quick] [--only NAME,...] [-o OUT.md]

Runs each benchmark below in turn (one after another, never in parallel, so they do not
compete for the cores) and writes their tables as one Markdown report, stamped with the
commit (`git describe --always --dirty`), the machine (CPU model, cores, memory, OS,
Python, C compiler) and the load average before and after each benchmark: copy the
tables into docs/performance.md.  --quick runs smaller sizes (a smoke run, minutes not
tens of minutes); a benchmark that fails is reported as failed and the rest still run.
"""
from __future__ import annotations

import argparse
import os
import platform
import shutil
import subprocess
import sys
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent
REPO = BENCH.parent

# (name, docs/performance.md section, full arguments, --quick arguments)
BENCHMARKS = [
    ("step", "Step functions", [], ["--ticks", "5000", "--repeat", "2"]),
    ("cinstr", "The C step at scale", ["--entry", "both"], ["--ticks", "5000"]),
    ("simulate", "simulate --backend c", [], ["--ticks", "20000", "--repeat", "1"]),
    ("frontend", "Front end", [], ["--repeat", "3", "--modules", "200,1000"]),
    ("cbuild", "C build time", [], ["--modules", "10,100"]),
    ("realtime", "Co-simulation", ["--repeat", "3", "--backends", "ref,py,c"],
     ["--repeat", "1", "--duration", "30", "--backends", "py,c"]),
    ("world", "Co-simulation (world only)", [], ["--repeat", "1", "--duration", "30"]),
    ("creature", "The whole robot: herbert.hb in office.toml", ["--seeds", "7,1"],
     ["--seconds", "10", "--no-command"]),
    ("striper", "Striper, LOVP chain and arm", ["--repeat", "5"], ["--repeat", "1"]),
    ("experiment", "Experiments", [], ["--trials", "4", "--seconds", "20"]),
    ("viewer", "The HTML replay", [], ["--ticks", "20000"]),
    ("memory", "Memory of a long world run", ["--outputs"], ["--seconds", "10,60"]),
    ("pytrees", "Python backend vs py_trees", [], ["--ticks", "5000", "--repeat", "1"]),
]


def _out(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=REPO).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "?"


def machine() -> str:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = "?"
    try:
        kb = int(Path("/proc/meminfo").read_text().split()[1])
        mem = f"{kb / 2**20:.0f} GiB"
    except (OSError, ValueError, IndexError):
        pass
    cc = shutil.which("cc") or shutil.which("gcc")
    ccv = _out([cc, "--version"]).splitlines()[0] if cc else "no C compiler"
    return (f"{cpu}, {os.cpu_count()} cores, {mem}; {platform.system()} {platform.release()}; "
            f"{platform.python_implementation()} {platform.python_version()}; {ccv}")


def load() -> str:
    try:
        return " ".join(f"{x:.1f}" for x in os.getloadavg())
    except OSError:
        return "?"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", help="comma-separated benchmark names (default: all)")
    ap.add_argument("-o", "--output", help="also write the report here")
    a = ap.parse_args(argv)
    chosen = set(a.only.split(",")) if a.only else None
    unknown = (chosen or set()) - {b[0] for b in BENCHMARKS}
    if unknown:
        ap.error(f"unknown benchmarks {sorted(unknown)}; choose from {', '.join(b[0] for b in BENCHMARKS)}")
    lines = [f"# bench/all.py{' --quick' if a.quick else ''}",
             f"commit {_out(['git', 'describe', '--always', '--dirty'])}, "
             f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}",
             f"machine: {machine()}", ""]
    print("\n".join(lines), flush=True)
    status = 0
    for name, section, full, quick in BENCHMARKS:
        if chosen is not None and name not in chosen:
            continue
        args = quick if a.quick else full
        cmd = [sys.executable, str(BENCH / f"{name}.py"), *args]
        before = load()
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
        took = time.perf_counter() - t0
        part = [f"## {section}: `python bench/{name}.py {' '.join(args)}`".rstrip(),
                f"load average {before} -> {load()}, {took:.0f} s", ""]
        if r.returncode != 0:
            status = 1
            part += ["FAILED:", "```", (r.stdout + r.stderr)[-3000:], "```"]
        else:
            part.append(r.stdout.rstrip())
        part.append("")
        print("\n".join(part), flush=True)
        lines += part
    if a.output:
        Path(a.output).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return status


if __name__ == "__main__":
    sys.exit(main())
