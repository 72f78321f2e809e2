"""The batched paths of issue 16: `simulate --stimulus` runs the C backend in blocks
(runtime/stimulus_run.py) and writes traces from distinct rows (runtime/trace.Rows,
CsvTraceWriter); both must give exactly what stepping tick by tick and formatting every
cell gives."""
from __future__ import annotations

import io

import pytest

from herbertc.interface_of import interface
from herbertc.runtime import stimulus_run
from herbertc.runtime.backends import make_controller
from herbertc.runtime.stimulus import Stimulus, load_stimulus
from herbertc.runtime.trace import CsvTraceWriter, Rows
from herbertc.wires import format_cell
from strategies import CIRCUITS, HAVE_CC, stimuli_of, synthetic_changes
from helpers import compile_path

CASES = [(c, s) for c in CIRCUITS for s in stimuli_of(c)]


def _naive_csv(columns, rows) -> str:
    out = ["tick," + ",".join(c.name for c in columns) + "\n"]
    for t, row in enumerate(rows):
        out.append(str(t) + "," + ",".join(format_cell(v, c.type) for v, c in zip(row, columns)) + "\n")
    return "".join(out)


def _stepwise(ctl, stim, n):
    outs, rows = {}, []
    for inputs in stim.ticks(n):
        outs = ctl.step(inputs)
        rows.append(tuple(ctl.probe()))
    return outs, rows


@pytest.mark.parametrize("circuit_path,stim_path", CASES, ids=[s.name for _, s in CASES])
def test_matrix_is_the_ticks(circuit_path, stim_path):
    c = compile_path(circuit_path)
    stim = load_stimulus(str(stim_path), interface(c))
    fields = sorted({f for _, vals in stim.changes for f in vals}) + ["not.a.field"]
    n = stim.length + 7  # held after the last phase
    m = stim.matrix(fields, n)
    assert m.tolist() == [[d.get(f, 0) for f in fields] for d in stim.ticks(n)]
    assert stim.matrix(fields, 5, start=3).tolist() == m[3:8].tolist()


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler")
@pytest.mark.parametrize("circuit_path", CIRCUITS, ids=[c.stem for c in CIRCUITS])
def test_c_blocks_match_single_steps(circuit_path, monkeypatch):
    c = compile_path(circuit_path)
    stim = Stimulus("synthetic", synthetic_changes(c, 500))
    monkeypatch.setattr(stimulus_run, "BLOCK", 64)  # several blocks, one partial
    ctl = make_controller(c, "c")
    want_outs, want_rows = _stepwise(ctl, stim, 500)
    ctl.reset()
    outs, rows = stimulus_run.run_stimulus(ctl, stim, 500, trace=True)
    assert outs == want_outs
    assert list(rows) == want_rows
    assert len(rows.distinct) == len(set(want_rows))
    ctl.reset()
    outs, rows = stimulus_run.run_stimulus(ctl, stim, 500, trace=False)
    assert outs == want_outs and len(rows) == 0


@pytest.mark.parametrize("circuit_path,stim_path", CASES, ids=[s.name for _, s in CASES])
def test_csv_writer_matches_cell_by_cell(circuit_path, stim_path):
    c = compile_path(circuit_path)
    stim = load_stimulus(str(stim_path), interface(c))
    ctl = make_controller(c, "py")
    _, rows = _stepwise(ctl, stim, stim.length)
    want = _naive_csv(ctl.columns, rows)
    for given in (rows, Rows.of(rows), iter(rows)):
        f = io.StringIO()
        CsvTraceWriter(f, ctl.columns).write(given)
        assert f.getvalue() == want
    f = io.StringIO()  # streamed in two pieces: ticks continue
    w = CsvTraceWriter(f, ctl.columns)
    w.write(Rows.of(rows[:10]))
    w.write(rows[10:])
    assert f.getvalue() == want


def test_rows_is_a_sequence_of_rows():
    rows = [(1, None), (2, 3), (1, None), (1, None)]
    r = Rows.of(rows)
    assert len(r.distinct) == 2 and len(r) == 4
    assert list(r) == rows and r[1] == (2, 3) and r[-1] == (1, None) and r[1:3] == rows[1:3]


def test_world_controller_without_rows_runs_the_same(monkeypatch):
    """keep_rows=False (simulate --world with no trace output): no per-tick rows are kept,
    and the run (trajectory, drivers read from the winner wires) is the same."""
    from herbertc.runtime.cosim import run
    from herbertc.runtime.world_run import WorldController
    from herbertc.world.scenario import load_scenario
    from helpers import CIRCUITS as CIRCUIT_DIR, ROOT
    c = compile_path(CIRCUIT_DIR / "navigation.hb")
    sc = ROOT / "world" / "scenarios" / "course.toml"
    results = []
    for keep in (True, False):
        ctl = WorldController(c, "py", set(), keep_rows=keep)
        results.append(run(load_scenario(sc, 2), ctl, duration=8.0, progress=False))
        assert len(ctl.rows) == (len(results[-1].rows) if keep else 0)
    assert results[0].rows == results[1].rows
    drivers = {row[results[0].columns.index("driver_translate")] for row in results[0].rows}
    assert len(drivers - {""}) >= 1
