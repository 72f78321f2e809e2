"""gcc time on the generated C of big circuits: is the C build linear in the circuit?

    python bench/cbuild.py [--modules 10,100,1000]

For each size, a synthetic circuit of that many modules (groups of 10 modules in a
suppression chain on one actuator, each module with an applicability and a transfer
function over two sensors) is compiled by herbertc to C, then by the C compiler with
the simulation flags (-O2 -fPIC -shared); the table gives the compiler's CPU time (user,
so a loaded machine inflates it less than wall time), its peak memory, the number of
parts the tick was split into (backend_c/emit.py, CHUNK) and the time relative to the
smallest row.
"""
from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
from pathlib import Path


def circuit(n: int, per: int = 10) -> str:
    o = ["circuit big", "clock 10 Hz", "sensor s0 : u8", "sensor s1 : u8", "sensor b0 : bit",
         "type Cmd = enum { a, b, c, halt }"]
    for g in range(0, n, per):
        k = g // per
        o.append(f"actuator act{k} : Cmd idle a")
        names = []
        for i in range(g, min(n, g + per)):
            o.append(f"module m{i} -> act{k} {{\n  when s{i % 2} > {i % 200} and not b0\n"
                     f"  output if s{(i + 1) % 2} > {(i * 7) % 250} then b else c\n}}")
            names.append(f"m{i}")
        o.append(f"act{k} <- " + " > ".join(names))
    return "\n".join(o) + "\n"


def build(n: int, work: Path) -> tuple[float, float, int, int]:
    """(compiler user s, peak MB, parts, lines of C) for an n-module circuit."""
    from herbertc.backend_c.build import SIM_FLAGS, find_compiler
    from herbertc.backend_c.emit import generate
    from herbertc.driver import compile_file
    from herbertc.lower import lower
    hb = work / f"big{n}.hb"
    hb.write_text(circuit(n))
    res = compile_file(str(hb))
    if not res.ok:
        raise SystemExit(res.diags.render())
    files = generate(lower(res.circuit), [hb.name])
    for name, text in files.items():
        (work / name).write_text(text)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([find_compiler(), *SIM_FLAGS, "-o", str(work / f"big{n}.so"), str(work / "big.c")], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    src = files["big.c"]
    return after.ru_utime - before.ru_utime, after.ru_maxrss / 1024, src.count("HB_NOINLINE static void") or 1, \
        src.count("\n")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--modules", default="10,100,1000")
    a = ap.parse_args(argv)
    sizes = [int(x) for x in a.modules.split(",")]
    print("| modules | lines of C | parts | gcc -O2 user s | peak MB (largest so far) | vs first row |")
    print("|---:|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory(prefix="hb-cbuild-") as tmp:
        first = None
        for n in sizes:
            user, mb, parts, lines = build(n, Path(tmp))
            first = first or user
            print(f"| {n} | {lines:,} | {parts} | {user:.2f} | {mb:.0f} | {user / first:.1f}x |")
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
