"""Step-function speed of every backend, for every circuit in circuits/, in one run.

    python bench/step.py [--ticks N] [--repeat R]

For each circuit the first stimulus in circuits/stimuli/ (CIRCUIT-*) is cycled to N
ticks (a seeded random one if it has none).  Columns (ticks per second, best of R):
  ref      reference evaluator, Evaluator.step
  py       generated Python, Circuit.step_codes (the code API the runtime uses)
  c step   generated C, one ctypes call per tick (CController.step)
  c run    generated C, NAME_run for all N ticks, including packing the input dicts
           and unpacking the commands in Python (CController.run_many(trace=False))
  c raw    NAME_run alone on pre-packed input arrays (the C code's own speed)
and the ratios between them.  Not a test: timings depend on the machine.
"""
from __future__ import annotations

import argparse
import ctypes
import platform
import subprocess
import sys
import time
from array import array
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def _best(fn, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def bench_circuit(path: Path, ticks: int, repeat: int) -> dict[str, float]:
    from herbertc.backend_c.loader import CController
    from herbertc.driver import compile_file
    from herbertc.runtime.backends import make_controller

    res = compile_file(str(path))
    if not res.ok:
        raise SystemExit(res.diags.render())
    c = res.circuit
    inputs = bench_inputs(c, ticks)
    rates: dict[str, float] = {}
    for backend in ("ref", "py"):
        ctl = make_controller(c, backend)

        def loop(ctl=ctl):
            ctl.reset()
            step = ctl.step
            for t in inputs:
                step(t)
        rates[backend] = ticks / _best(loop, repeat)
    cc = CController(c)

    def c_step():
        cc.reset()
        step = cc.step
        for t in inputs:
            step(t)
    rates["c step"] = ticks / _best(c_step, repeat)

    def c_run():
        cc.reset()
        cc.run_many(inputs, trace=False)
    rates["c run"] = ticks / _best(c_run, repeat)
    flat, _ = cc._pack_inputs(inputs)
    raw_ticks = ticks * 20  # the raw loop is fast: run longer for a stable clock reading
    flat_long = array("q", flat.tolist() * 20)
    outs_long = array("q", bytes(8 * max(len(c.actuators), 1) * raw_ticks))
    st = ctypes.byref(cc.state)

    def c_raw():
        cc.reset()
        cc.t.run(st, raw_ticks, flat_long.buffer_info()[0], outs_long.buffer_info()[0])
    rates["c raw"] = raw_ticks / _best(c_raw, repeat)
    return rates


def bench_inputs(c, ticks: int) -> list[dict[str, int]]:
    """The circuit's first stimulus in circuits/stimuli/ (CIRCUIT-*) cycled to `ticks` ticks
    (a seeded random one if it has none)."""
    from herbertc.interface_of import interface
    from herbertc.runtime.stimulus import load_stimulus
    stims = sorted((REPO / "circuits" / "stimuli").glob(f"{c.name}-*"))
    if stims:
        stim = load_stimulus(str(stims[0]), interface(c))
        base = [dict(t) for t in stim.ticks(stim.length)]
    else:
        base = _synthetic(c, 1000)
    return [base[k % len(base)] for k in range(ticks)]


def _synthetic(c, n: int) -> list[dict[str, int]]:
    """Seeded random sensor values (new values every 1..50 ticks) for a circuit without a stimulus."""
    import random
    from herbertc.interface_of import interface
    from herbertc.runtime.stimulus import _range, fields_of
    rnd = random.Random(c.name)
    fields = fields_of(interface(c))
    cur = {f: 0 for f in fields}
    out, hold = [], 0
    for _ in range(n):
        if hold == 0:
            f = rnd.choice(list(fields)) if fields else None
            if f is not None:
                cur[f] = rnd.randint(*_range(fields[f]))
            hold = rnd.randint(1, 50)
        hold -= 1
        out.append(dict(cur))
    return out


def _fmt(x: float) -> str:
    return f"{x:,.0f}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ticks", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    from herbertc.backend_c.build import SIM_FLAGS, find_compiler
    cc = find_compiler()
    version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    print(f"# {platform.python_implementation()} {platform.python_version()}, {platform.machine()}, "
          f"{version}, {' '.join(SIM_FLAGS)}; {args.ticks} ticks, best of {args.repeat}")
    cols = ["ref", "py", "c step", "c run", "c raw"]
    head = "| circuit | " + " | ".join(f"{c} (ticks/s)" for c in cols) + \
           " | py/ref | c step/py | c run/py | c raw/py | c raw/ref |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for path in sorted((REPO / "circuits").glob("*.hb")):
        r = bench_circuit(path, args.ticks, args.repeat)
        ratios = [r["py"] / r["ref"], r["c step"] / r["py"], r["c run"] / r["py"], r["c raw"] / r["py"], r["c raw"] / r["ref"]]
        print(f"| {path.stem} | " + " | ".join(_fmt(r[c]) for c in cols) + " | "
              + " | ".join(f"{x:,.1f}x" for x in ratios) + " |")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
