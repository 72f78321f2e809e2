"""simulate's default run limit (herbertc/runlimit.py): 1,000,000 ticks, fewer when the
trace a run keeps would not fit in half the available memory; the row-size bound it uses
holds for real circuits."""
from __future__ import annotations

import contextlib
import io
import tracemalloc
from pathlib import Path

import pytest

from herbertc import runlimit
from herbertc.cli import main
from herbertc.interface_of import interface
from herbertc.runtime.backends import make_controller
from herbertc.runtime.stimulus import load_stimulus
from helpers import compile_path

ROOT = Path(__file__).resolve().parents[1]
HAND, CRUSH = ROOT / "circuits" / "hand.hb", ROOT / "circuits" / "stimuli" / "hand-crush.csv"


def test_memory_bounds_the_limit_only_for_runs_that_keep_rows():
    gib = 2 ** 30
    lim = runlimit.default_limit(119, True, available=gib)
    assert lim.ticks == (gib // 2) // (56 + 40 * 119) and "memory" in lim.reason
    assert runlimit.default_limit(119, False, available=gib).ticks == runlimit.TIME_LIMIT  # keeps nothing
    assert runlimit.default_limit(23, True, available=64 * gib).ticks == runlimit.TIME_LIMIT  # time first


def test_unknown_memory_leaves_the_time_limit(monkeypatch):
    monkeypatch.setattr(runlimit, "available_memory", lambda: None)
    assert runlimit.default_limit(23, True) == runlimit.RunLimit(runlimit.TIME_LIMIT, "")


def test_available_memory_is_read_on_linux():
    if not Path("/proc/meminfo").exists():
        pytest.skip("no /proc/meminfo: the time limit alone applies here")
    assert runlimit.available_memory() > 0


@pytest.mark.parametrize("name", ["hand", "navigation"])
def test_rows_take_no_more_than_the_bound(name):
    c = compile_path(ROOT / "circuits" / f"{name}.hb")
    stim = load_stimulus(str(next((ROOT / "circuits" / "stimuli").glob(f"{name}-*"))), interface(c))
    ctl = make_controller(c, "py", c.param_values, set())
    ticks = list(stim.ticks(1000))  # under tracemalloc (~10x slower); fewer rows only make the mean stricter
    tracemalloc.start()
    base = tracemalloc.get_traced_memory()[0]
    rows = []
    for t in ticks:
        ctl.step(t)
        rows.append(ctl.probe())
    used = tracemalloc.get_traced_memory()[0] - base
    tracemalloc.stop()
    assert used / len(rows) <= runlimit.row_bytes(len(ctl.columns))


def _simulate(*args: str) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main(["simulate", str(HAND), "--stimulus", str(CRUSH), *args])
    return rc, err.getvalue()


def test_simulate_refuses_a_trace_that_would_not_fit(monkeypatch, tmp_path):
    monkeypatch.setattr(runlimit, "available_memory", lambda: 4 * 2 ** 20)  # 4 MiB: about 2,000 rows of hand.hb
    rc, err = _simulate("--ticks", "3000", "--trace", str(tmp_path / "t.csv"))
    assert rc == 2 and "must fit in half of the" in err and "--max-ticks 3000" in err and "internal error" not in err
    assert not (tmp_path / "t.csv").exists()
    assert _simulate("--ticks", "3000")[0] == 0  # no trace kept: only the time limit
    assert _simulate("--ticks", "3000", "--trace", str(tmp_path / "t.csv"), "--max-ticks", "3000")[0] == 0
