"""Front-end speed: `herbertc check` against bare imports, and check time against circuit size.

    python bench/frontend.py [--repeat 7] [--modules 1000,5000] [--against REV] [--cpu]

start-up  best-of-R wall time of `herbertc check circuits/hand.hb` and of
          `python -c "import lark, numpy, networkx"`, interleaved; their ratio
          (target <= 1.2x; the parser's tables come from the cache, parser.py grammar()).
scaling   `herbertc check` of synthetic circuits (bench/cbuild.py's generator) of each
          size, best of 2; the last column is time per module relative to the first size.
          With --against REV, the same checks by commit REV's herbertc (its tree unpacked
          from git into a temporary directory and put first on PYTHONPATH), interleaved
          with this one's, and the speed-up (target: 5000 modules >= 4x 733a478's).
broken    the largest circuit with every module reading an undeclared sensor: the default
          error limit (20 errors shown, checking stops after that pass) against
          --max-errors 0 (every error rendered).
"""
from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))


CPU = {"on": False}  # --cpu: time the child's user+sys CPU seconds instead of wall time


def _best(cmd: list[str], repeat: int, env: dict | None = None, ok: tuple[int, ...] = (0,)) -> float:
    cwd = env.get("PYTHONPATH") if env else None  # python -m puts the working directory first
    best = float("inf")
    for _ in range(repeat):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, env=env, cwd=cwd)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if r.returncode not in ok:
            raise SystemExit(f"{' '.join(cmd)}: exit {r.returncode}\n{r.stderr.decode()[-2000:]}")
        cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
        best = min(best, cpu if CPU["on"] else wall)
    return best


def _unpack(rev: str, into: Path) -> dict:
    """REV's tree in `into`; the environment that runs its herbertc."""
    into.mkdir()
    archive = subprocess.run(["git", "-C", str(REPO), "archive", rev], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return {**os.environ, "PYTHONPATH": str(into)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--modules", default="1000,5000")
    ap.add_argument("--against", metavar="REV", help="also time commit REV's herbertc, interleaved (e.g. 733a478)")
    ap.add_argument("--cpu", action="store_true",
                    help="time each command's CPU seconds (user+sys), not wall time: steadier on a busy machine")
    a = ap.parse_args(argv)
    CPU["on"] = a.cpu
    from cbuild import circuit
    check = [sys.executable, "-m", "herbertc", "check", str(REPO / "circuits" / "hand.hb")]
    imports = [sys.executable, "-c", "import lark, numpy, networkx"]
    subprocess.run(check, check=True, capture_output=True)  # fill the parser cache
    t = {"check": float("inf"), "imports": float("inf")}
    for _ in range(a.repeat):
        t["check"] = min(t["check"], _best(check, 1))
        t["imports"] = min(t["imports"], _best(imports, 1))
    unit = "CPU s" if a.cpu else "s"
    print(f"| start-up (best of {a.repeat}, interleaved) | {unit} |\n|---|---:|")
    print(f"| herbertc check circuits/hand.hb | {t['check']:.3f} |")
    print(f"| python -c \"import lark, numpy, networkx\" | {t['imports']:.3f} |")
    print(f"| ratio | {t['check'] / t['imports']:.2f}x |\n")
    with tempfile.TemporaryDirectory(prefix="hb-frontend-") as tmp:
        base = _unpack(a.against, Path(tmp) / "base") if a.against else None
        if base is not None:
            print(f"| modules | file KB | check {unit} | per module vs first | {a.against} {unit} | speed-up |\n"
                  "|---:|---:|---:|---:|---:|---:|")
        else:
            print(f"| modules | file KB | check {unit} | per module vs first |\n|---:|---:|---:|---:|")
        first = None
        sizes = [int(x) for x in a.modules.split(",")]
        for n in sizes:
            p = Path(tmp) / f"big{n}.hb"
            p.write_text(circuit(n))
            cmd = [sys.executable, "-m", "herbertc", "check", str(p)]
            s = then = float("inf")
            for _ in range(2):  # interleaved, best of 2 each
                s = min(s, _best(cmd, 1))
                if base is not None:
                    then = min(then, _best(cmd, 1, env=base))
            first = first or s / n
            row = f"| {n} | {p.stat().st_size / 1024:.0f} | {s:.2f} | {s / n / first:.2f}x |"
            if base is not None:
                row += f" {then:.2f} | **{then / s:.2f}x** |"
            print(row)
            sys.stdout.flush()
        n = sizes[-1]
        p = Path(tmp) / f"broken{n}.hb"
        p.write_text(circuit(n).replace("when s0 >", "when undeclared >"))
        cmd = [sys.executable, "-m", "herbertc", "check", str(p)]
        limited = _best(cmd, 2, ok=(1,))
        unlimited = _best(cmd + ["--max-errors", "0"], 2, ok=(1,))
        print(f"\n| broken, {n} modules ({n // 2} errors) | check {unit} |\n|---|---:|")
        print(f"| default limit (20 shown) | {limited:.2f} |\n| --max-errors 0 | {unlimited:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
