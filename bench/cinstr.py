"""Instructions per tick of the generated C's multi-step entry NAME_run, under valgrind's
callgrind (instruction counts are stable on a loaded machine; wall clocks are not).

    python bench/cinstr.py [--ticks 20000] [--circuit circuits/hand.hb ...] [--c-dir DIR ...]
                           [--entry run|step|both]

For each circuit: generate its C (or take NAME.c/NAME.h from --c-dir, e.g. another
commit's `herbertc compile --backend c` output, to compare), compile it with the
simulation flags (gcc -O2) into a small host program that runs NAME_run over the
circuit's first stimulus cycled to --ticks (bench/step.py's inputs), and count the
instructions executed inside NAME_run (callgrind --toggle-collect).  `--entry step`
counts NAME_step instead, called once per tick (what `simulate` and the co-simulation
call; it also stores every wire into s.wires).  Needs valgrind.
"""
from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from array import array
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))

HOST = r"""
#include <stdio.h>
#include <stdlib.h>
#include "%(X)s.h"
int main(int argc, char **argv)
{
    FILE *f = fopen(argv[1], "rb");
    long n = atol(argv[2]);
    %(X)s_inputs *in = malloc(sizeof *in * (size_t)n);
    %(X)s_outputs *out = malloc(sizeof *out * (size_t)n);
    static %(X)s_state s;
    long k, sum = 0;
    if (!f || fread(in, sizeof *in, (size_t)n, f) != (size_t)n) return 2;
    %(X)s_reset(&s);
#ifdef HB_STEP
    for (k = 0; k < n; k++) %(X)s_step(&s, &in[k], &out[k]);
#else
    %(X)s_run(&s, (uint32_t)n, in, out);
#endif
    for (k = 0; k < n; k++) sum += ((int64_t *)&out[k])[0];
    printf("%%ld\n", sum);
    return 0;
}
"""


def instructions(path: Path, ticks: int, c_dir: Path | None, entry: str = "run") -> tuple[float, str]:
    """(instructions per tick inside NAME_run or NAME_step, checksum of the commands)."""
    from step import bench_inputs
    from herbertc.backend_c.build import SIM_FLAGS, find_compiler
    from herbertc.backend_c.emit import generate
    from herbertc.backend_c.layout import layout_of
    from herbertc.driver import compile_file
    from herbertc.lower import lower
    res = compile_file(str(path))
    if not res.ok:
        raise SystemExit(res.diags.render())
    c = res.circuit
    prog = lower(c)
    L = layout_of(prog)
    flat = array("q")
    for d in bench_inputs(c, ticks):
        flat.extend([d.get(f, 0) for f, _ in L.inputs] or [0])
    work = Path(tempfile.mkdtemp(prefix="hb-cinstr-"))
    try:
        if c_dir is not None:
            for name in (f"{L.prefix}.c", f"{L.prefix}.h"):
                shutil.copy(c_dir / name, work / name)
        else:
            for name, text in generate(prog, [path.name]).items():
                (work / name).write_text(text)
        (work / "host.c").write_text(HOST % {"X": L.prefix})
        (work / "in.bin").write_bytes(flat.tobytes())
        flags = [f for f in SIM_FLAGS if f not in ("-shared", "-fPIC")]
        if entry == "step":
            flags.append("-DHB_STEP")
        subprocess.run([find_compiler(), *flags, "-o", "host", "host.c", f"{L.prefix}.c"], cwd=work, check=True)
        r = subprocess.run(["valgrind", "--tool=callgrind", f"--toggle-collect={L.prefix}_{entry}",
                            "--callgrind-out-file=cg.out", "./host", "in.bin", str(ticks)],
                           cwd=work, capture_output=True, text=True, check=True)
        m = re.search(r"Collected\s*:\s*(\d+)", r.stderr)
        if not m:
            raise SystemExit(r.stderr)
        return int(m.group(1)) / ticks, r.stdout.strip()
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ticks", type=int, default=20000)
    ap.add_argument("--circuit", action="append", type=Path)
    ap.add_argument("--c-dir", action="append", type=Path, help="take the C from here (one per --circuit)")
    ap.add_argument("--entry", choices=("run", "step", "both"), default="run",
                    help="count NAME_run (one call for all ticks), NAME_step (one call per tick) or both")
    a = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        print("valgrind not found (apt-get install valgrind)")
        return 1
    circuits = a.circuit or [REPO / "circuits" / "hand.hb", REPO / "circuits" / "navigation.hb"]
    dirs = a.c_dir or [None] * len(circuits)
    if len(dirs) != len(circuits):
        ap.error("give one --c-dir per --circuit")
    for entry in ("run", "step") if a.entry == "both" else (a.entry,):
        print(f"| circuit | instructions/tick (NAME_{entry}, callgrind, {a.ticks} ticks) | command checksum |")
        print("|---|---:|---|")
        for path, d in zip(circuits, dirs):
            per, check = instructions(path, a.ticks, d, entry)
            print(f"| {path.stem}{' (' + str(d) + ')' if d else ''} | {per:,.0f} | {check} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
