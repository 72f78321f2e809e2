"""The C tick split into parts (backend_c/emit.py, CPrinter.tick): a body longer than
CHUNK statements becomes several not-inlined functions passing values through a frame
struct, so gcc's time stays linear in the circuit.  Forced here on the small circuits
(CHUNK = 17): the traces must be the ones of the Python backend, the C warning-clean,
and NAME_run (no wires stored but on the last tick) must agree with NAME_step."""
from __future__ import annotations

import subprocess

import pytest

from herbertc.backend_c import emit
from herbertc.backend_c.build import WARN_FLAGS, find_compiler
from herbertc.backend_c.loader import CController
from herbertc.backend_c.names import c_prefix
from herbertc.lower import lower
from herbertc.runtime.stimulus import Stimulus
from helpers import compile_path
from strategies import CIRCUITS, HAVE_CC, run_backend, synthetic_changes

pytestmark = pytest.mark.skipif(not HAVE_CC, reason="no C compiler on this machine (install gcc)")


@pytest.mark.parametrize("circuit_path", CIRCUITS, ids=[c.stem for c in CIRCUITS])
def test_parts_give_the_same_traces(circuit_path, monkeypatch, tmp_path):
    c = compile_path(circuit_path)
    monkeypatch.setattr(emit, "CHUNK", 17)
    files = emit.generate(lower(c), [circuit_path.name])
    src = files[f"{c_prefix(c.name)}.c"]  # `strategic` is reserved by C (str[a-z]): hb_...
    assert src.count("HB_NOINLINE static void") >= 3 and "_frame *f" in src
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    r = subprocess.run([find_compiler(), *WARN_FLAGS, "-c", "-o", "step.o", f"{c_prefix(c.name)}.c"], cwd=tmp_path,
                       capture_output=True, text=True)
    assert r.returncode == 0 and not r.stderr, r.stderr
    ticks = [dict(d) for d in Stimulus("synthetic", synthetic_changes(c, 400)).ticks(400)]
    want = run_backend(c, "py", ticks)
    assert run_backend(c, "c", ticks) == want  # NAME_step, tick by tick (the parts are rebuilt)
    ctl = CController(c)
    outs, rows = ctl.run_many(ticks)  # NAME_run_traced
    assert (outs, rows) == want
    ctl.reset()
    outs, _ = ctl.run_many(ticks, trace=False)  # NAME_run: the wires only on the last tick
    assert outs == want[0] and ctl.probe() == want[1][-1]
