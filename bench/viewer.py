"""How big and how fast the HTML replay is on long runs.

    python bench/viewer.py [--ticks 100000] [--circuit circuits/snail.hb --stimulus circuits/stimuli/snail-shore.toml]
    python bench/viewer.py --circuit circuits/navigation.hb --world world/scenarios/course.toml [--ticks 100000]

Simulates the circuit for --ticks ticks (a stimulus' last phase held; a world run for
ticks / clock seconds, seed 8, its map and trajectory in the page too), builds the page
(`herbertc view`), and reports the trace CSV's and the page's size, the wall time of
building it, and — in headless Chromium, when Playwright and chromium are installed —
the time to load the page and to redraw one tick (diagram, tables, waveforms of the
default wires) with the waveform window at 1000 ticks and at the whole run.
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

REDRAW = """(zoom) => { document.getElementById('zoom').value = String(zoom); const v = window.herbertcView;
  const n = v.data.ticks, t0 = performance.now();
  for (let k = 0; k < 50; k++) { v.seek(Math.floor(k * (n - 1) / 49)); v.drawNow(); }
  return (performance.now() - t0) / 50; }"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=100_000)
    ap.add_argument("--circuit", default=str(ROOT / "circuits" / "snail.hb"))
    ap.add_argument("--stimulus", default=str(ROOT / "circuits" / "stimuli" / "snail-shore.toml"))
    ap.add_argument("--world", metavar="SCENARIO")
    a = ap.parse_args()
    from herbertc.cli import main as cli
    from herbertc.viewer.screenshot import browser, open_page, unavailable
    with tempfile.TemporaryDirectory() as tmp:
        csv, html = Path(tmp) / "run.csv", Path(tmp) / "run.html"
        view = ["view", str(csv), "--circuit", a.circuit, "-o", str(html)]
        if a.world:
            from herbertc.driver import compile_file
            hz = float(compile_file(a.circuit).circuit.clock_hz)
            traj = Path(tmp) / "traj.csv"
            assert cli(["simulate", a.circuit, "--world", a.world, "--seed", "8", "--seconds", str((a.ticks - 1) / hz),
                        "--trace", str(csv), "--trajectory", str(traj)]) == 0
            view += ["--world", a.world, "--seed", "8", "--trajectory", str(traj)]
        else:
            assert cli(["simulate", a.circuit, "--stimulus", a.stimulus, "--ticks", str(a.ticks), "--trace", str(csv)]) == 0
        t0 = time.perf_counter()
        assert cli(view) == 0
        build = time.perf_counter() - t0
        print(f"{Path(a.circuit).name}, {a.ticks} ticks: trace {csv.stat().st_size / 1e6:.2f} MB, "
              f"page {html.stat().st_size / 1e6:.3f} MB, built in {build:.2f} s")
        why = unavailable()
        if why:
            print(f"browser timings skipped: {why}")
            return
        with browser() as b:
            t0 = time.perf_counter()
            page, console, _ = open_page(b, html)
            load = time.perf_counter() - t0
            w1000 = page.evaluate(REDRAW, 1000)
            wall = page.evaluate(REDRAW, 0)
            print(f"chromium: load {load:.2f} s; redraw one tick {w1000:.1f} ms (1000-tick window), "
                  f"{wall:.1f} ms (whole-run window); console errors: {[m for m in console if m[0] == 'error']}")


if __name__ == "__main__":
    main()
