"""Random valid circuits for the differential tests (hypothesis), and the harness that
runs them: compile .hb text, run every backend, compare traces.

Not a test module; tests/test_backend_c*.py and tests/test_differential*.py import it.
"""
from __future__ import annotations

import io
import shutil
import tempfile
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from herbertc.driver import compile_file
from herbertc.runtime.backends import make_controller
from herbertc.types import BitsT
from herbertc.wires import format_cell

REPO = Path(__file__).resolve().parent.parent
CIRCUITS = sorted((REPO / "circuits").glob("*.hb"))
STIMULI = sorted(p for p in (REPO / "circuits" / "stimuli").iterdir() if p.suffix in (".toml", ".csv"))
HAVE_CC = shutil.which("cc") is not None or shutil.which("gcc") is not None or shutil.which("clang") is not None


def compile_text(src: str, name: str = "t.hb"):
    """The circuit of .hb source text; AssertionError with the diagnostics if it does not compile."""
    d = Path(tempfile.mkdtemp(prefix="hb-"))
    try:
        path = d / name
        path.write_text(src, encoding="utf-8")
        res = compile_file(str(path))
        if not res.ok:
            raise AssertionError(f"circuit does not compile:\n{res.diags.render()}\n--- source ---\n{src}")
        return res.circuit
    finally:
        shutil.rmtree(d, ignore_errors=True)


def run_backend(circuit, backend: str, ticks: Iterable[Mapping[str, int]], params=None, disabled=()):
    ctl = make_controller(circuit, backend, params, disabled)
    outs, rows = [], []
    for inputs in ticks:
        outs.append(dict(ctl.step(inputs)))
        rows.append(tuple(ctl.probe()))
    return outs, rows


def first_difference(columns, a: Sequence[Sequence], b: Sequence[Sequence], names=("a", "b")) -> str | None:
    """A readable description of the first tick/wire where two traces differ, or None."""
    if len(a) != len(b):
        return f"{names[0]} has {len(a)} rows, {names[1]} {len(b)}"
    for t, (ra, rb) in enumerate(zip(a, b)):
        if tuple(ra) != tuple(rb):
            diffs = [f"{c.name}: {names[0]}={va!r} {names[1]}={vb!r}" for c, va, vb in zip(columns, ra, rb) if va != vb]
            return f"tick {t}: " + "; ".join(diffs[:6])
    return None


def csv_text(columns, rows) -> str:
    """What runtime/trace.write_csv writes (same code path: it is called on a temp file)."""
    from herbertc.runtime.trace import write_csv
    d = Path(tempfile.mkdtemp(prefix="hbtrace-"))
    try:
        write_csv(str(d / "t.csv"), columns, rows)
        return (d / "t.csv").read_text(encoding="utf-8")
    finally:
        shutil.rmtree(d, ignore_errors=True)


def stimulus_csv(changes: Sequence[tuple[int, Mapping[str, int]]], fields: Mapping[str, object]) -> str:
    """A CSV stimulus (runtime/stimulus.py format, also main.c's stdin) for a list of changes."""
    names = list(fields)
    out = io.StringIO()
    out.write("tick," + ",".join(names) + "\n")
    for tick, vals in changes:
        cells = []
        for n in names:
            if n not in vals:
                cells.append("")
            elif isinstance(fields[n], BitsT) or getattr(fields[n], "kind", None) == "bits":
                cells.append(f"0b{vals[n]:b}")  # bare 0/1 strings would be read as binary anyway
            else:
                cells.append(str(vals[n]))
        out.write(f"{tick}," + ",".join(cells) + "\n")
    return out.getvalue()


def stimuli_of(circuit_path: Path) -> list[Path]:
    stem = circuit_path.stem
    return [s for s in STIMULI if s.name.startswith(stem + "-")]


def fmt_row(values, types) -> str:
    return ",".join(format_cell(v, t) for v, t in zip(values, types))
