"""Front-end speed: `herbertc check` against bare imports, and check time against circuit size.

    python bench/frontend.py [--repeat 7] [--modules 1000,5000]

start-up  best-of-R wall time of `herbertc check circuits/hand.hb` and of
          `python -c "import lark, numpy, networkx"`, interleaved; their ratio
          (target <= 1.2x; the parser's tables come from the cache, parser.py grammar()).
scaling   `herbertc check` of synthetic circuits (bench/cbuild.py's generator) of each
          size, best of 2; the last column is time per module relative to the first size.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))


def _best(cmd: list[str], repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--modules", default="1000,5000")
    a = ap.parse_args(argv)
    from cbuild import circuit
    check = [sys.executable, "-m", "herbertc", "check", str(REPO / "circuits" / "hand.hb")]
    imports = [sys.executable, "-c", "import lark, numpy, networkx"]
    subprocess.run(check, check=True, capture_output=True)  # fill the parser cache
    t = {"check": float("inf"), "imports": float("inf")}
    for _ in range(a.repeat):
        t["check"] = min(t["check"], _best(check, 1))
        t["imports"] = min(t["imports"], _best(imports, 1))
    print(f"| start-up (best of {a.repeat}, interleaved) | s |\n|---|---:|")
    print(f"| herbertc check circuits/hand.hb | {t['check']:.3f} |")
    print(f"| python -c \"import lark, numpy, networkx\" | {t['imports']:.3f} |")
    print(f"| ratio | {t['check'] / t['imports']:.2f}x |\n")
    print("| modules | file KB | check s | per module vs first |\n|---:|---:|---:|---:|")
    first = None
    with tempfile.TemporaryDirectory(prefix="hb-frontend-") as tmp:
        for n in [int(x) for x in a.modules.split(",")]:
            p = Path(tmp) / f"big{n}.hb"
            p.write_text(circuit(n))
            s = _best([sys.executable, "-m", "herbertc", "check", str(p)], 2)
            first = first or s / n
            print(f"| {n} | {p.stat().st_size / 1024:.0f} | {s:.2f} | {s / n / first:.2f}x |")
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
