"""`herbertc experiment`: seeding, determinism across executors, the store (resume,
concurrency, bad files), sweeps, ablation, the report and the JSON summary.

Trials here are short (`--seconds 2`, a few simulated seconds) so the file stays fast;
the full 20-trial runs are docs/experiments.md's command.
"""
from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from herbertc.cli import main
from herbertc.experiment import registry, trial
from herbertc.experiment.registry import Variant
from herbertc.experiment.seeding import trial_seed
from herbertc.experiment.stats import compatible, fisher_exact, wilson
from herbertc.experiment.store import Store
from herbertc.experiment.sweep import expand
from helpers import sigint_default

ROOT = Path(__file__).resolve().parents[1]
SHORT = ["--seconds", "2", "--quiet"]


def run_cli(*args: str) -> int:
    return main(["experiment", *args])


def cli_proc(*args: str, **kw) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "herbertc.cli", "experiment", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, preexec_fn=sigint_default, **kw)


def rows_of(path) -> list[tuple]:
    with Store(path) as s:
        return s.outcome_rows()


# ------------------------------------------------------------------------------ seeding, statistics
def test_trial_seed_is_pinned_and_depends_on_every_part():
    # Pinned: a stored trial's seed must not change between herbertc versions.
    assert trial_seed(0, "course", 0) == 3448677694
    assert trial_seed(0, "course", 1) == 1991539925
    assert trial_seed(1, "course", 0) == 289723724
    assert trial_seed(0, "door", 0) == 2510433566
    seeds = {trial_seed(s, n, i) for s in range(3) for n in ("course", "door", "cours", "e") for i in range(20)}
    assert len(seeds) == 3 * 4 * 20


def test_wilson_and_fisher_known_values():
    lo, hi = wilson(4, 5)
    assert (round(lo, 4), round(hi, 4)) == (0.3755, 0.9638)
    assert wilson(0, 20)[0] == 0.0 and round(wilson(0, 20)[1], 4) == 0.1611
    assert round(fisher_exact(3, 10, 9, 10), 4) == 0.0198   # R: fisher.test(matrix(c(3,7,9,1),2))
    assert fisher_exact(4, 5, 15, 20) == 1.0
    assert compatible(4, 5, 15, 20)[0] and not compatible(5, 5, 0, 20)[0]


def test_registry_lists_the_paper_figures(capsys):
    assert run_cli("list") == 0
    out = capsys.readouterr().out
    for name in ("course", "corridor", "wall-following", "door", "door-graze"):
        assert name in out
    assert "4/5" in out and "5/5" in out
    door = registry.get("door")
    assert (door.paper.successes, door.paper.trials) == (4, 5) and "4 out of 5 trials" in door.paper.quote
    # every quote is verbatim from TR 1151 (the stored text)
    seed_text = " ".join(Path("/work/shared/seeds/000_64f51238f99355bb.txt").read_text().split()) \
        if Path("/work/shared/seeds/000_64f51238f99355bb.txt").exists() else None
    if seed_text:
        for n in registry.names():
            assert registry.get(n).paper.quote in seed_text, n


def test_a_worker_compiles_each_circuit_once(monkeypatch):
    import herbertc.driver
    calls = []
    real = herbertc.driver.compile_file
    monkeypatch.setattr(herbertc.driver, "compile_file", lambda *a, **k: calls.append(a) or real(*a, **k))
    trial._compiled.cache_clear()
    trial._sync_controller.cache_clear()
    v = Variant.make({"veer.hold": "0.75s"}, seconds=0.5)
    for seed in (1, 2, 3):
        trial.execute(trial.TrialSpec("course", -1, -1, seed, v, "py", None))
    assert len(calls) == 1


# ------------------------------------------------------------------------------ determinism
def test_same_rows_on_1_and_2_workers_and_a_dask_local_cluster(tmp_path):
    """The stored outcome of every trial (success, measures, the trajectory's SHA-256) is
    identical whoever ran it: one local worker, two, or a LocalCluster of two processes;
    and running 2 trials then 4 gives the rows of running 4."""
    common = ["course", "door", "--trials", "4", *SHORT]
    assert run_cli("run", *common, "--workers", "1", "--store", str(tmp_path / "one.sqlite")) == 0
    assert run_cli("run", *common, "--workers", "2", "--store", str(tmp_path / "two.sqlite")) == 0
    assert run_cli("run", *common, "--dask-local", "2", "--store", str(tmp_path / "dask.sqlite")) == 0
    part = str(tmp_path / "part.sqlite")
    assert run_cli("run", "course", "door", "--trials", "2", *SHORT, "--workers", "2", "--store", part) == 0
    assert run_cli("run", *common, "--workers", "2", "--store", part) == 0
    one = rows_of(tmp_path / "one.sqlite")
    assert len(one) == 8 and all(r[9] for r in one)  # every row has its trajectory digest
    assert rows_of(tmp_path / "two.sqlite") == one
    assert rows_of(tmp_path / "dask.sqlite") == one
    assert rows_of(part) == one


def test_the_c_build_cache_is_safe_under_concurrent_workers(tmp_path):
    """Four processes build the same (new) library into an empty cache at once: all get
    the same file, it loads, and no half-written build is left behind."""
    from herbertc.backend_c.build import unavailable
    if unavailable():
        pytest.skip(unavailable())
    code = ("import sys, ctypes; from herbertc.backend_c.build import build_shared; "
            "p = build_shared({'x.c': 'int answer(void) { return %d; }\\n'}); "
            "print(p, ctypes.CDLL(str(p)).answer())" % (os.getpid() % 1000))
    env = {**os.environ, "HERBERTC_CACHE": str(tmp_path / "cache")}
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=env) for _ in range(4)]
    outs = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 for p in procs), [o[1] for o in outs]
    assert len({o[0] for o in outs}) == 1 and outs[0][0].split()[1] == str(os.getpid() % 1000)
    assert [f.name for f in (tmp_path / "cache").iterdir()] == [Path(outs[0][0].split()[0]).name]


# ------------------------------------------------------------------------------ the store
def _wait_rows(path: Path, n: int, proc: subprocess.Popen, timeout: float = 120) -> int:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if path.exists():
            try:
                con = sqlite3.connect(path, timeout=5)
                k = con.execute("SELECT count(*) FROM trials").fetchone()[0]
                con.close()
                if k >= n:
                    return k
            except sqlite3.OperationalError:
                pass
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    raise AssertionError("the run stored too few trials in time")


def test_a_killed_sweep_resumes_without_losing_or_repeating_a_trial(tmp_path):
    store = tmp_path / "s.sqlite"
    args = ["run", "door", "-P", "veer.hold=0.5s:1s:0.5s", "--trials", "4", "--seconds", "3", "--workers", "1",
            "--quiet", "--store", str(store)]
    p = cli_proc(*args)
    _wait_rows(store, 2, p)
    os.killpg(p.pid, signal.SIGKILL)  # the whole sweep, workers included, mid-way
    p.wait()
    with Store(store) as s:
        before = {(r.params, r.seed): r.finished_at + r.worker for r in s.rows()}
    assert 2 <= len(before) < 8
    out = tmp_path / "s.json"
    assert run_cli(*args[:-2], "--store", str(store), "--json", str(out)) == 0
    summary = json.loads(out.read_text())["experiments"]["door"]
    assert summary["trials"] == 8 and summary["ran"] == 8 - len(before)
    with Store(store) as s:
        after = {(r.params, r.seed): r.finished_at + r.worker for r in s.rows()}
    assert len(after) == 8
    assert {k: after[k] for k in before} == before  # the first run's trials were not run again
    assert rows_of(store) == rows_of(_fresh_copy(tmp_path, args))


def _fresh_copy(tmp_path: Path, args: list[str]) -> Path:
    other = tmp_path / "uninterrupted.sqlite"
    assert run_cli(*args[:-2], "--workers", "2", "--store", str(other)) == 0
    return other


def test_ctrl_c_keeps_finished_trials_and_exits_cleanly(tmp_path):
    store = tmp_path / "s.sqlite"
    p = cli_proc("run", "course", "--trials", "30", "--seconds", "3", "--workers", "1", "--store", str(store))
    _wait_rows(store, 1, p)
    os.killpg(p.pid, signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err and "rerun the same command" in err
    with Store(store) as s:
        assert 1 <= len(s.rows()) < 30


def test_concurrent_sweeps_into_one_store(tmp_path):
    store = str(tmp_path / "shared.sqlite")
    a = cli_proc("run", "course", "-P", "veer.hold=0.5s:1.5s:0.5s", "--trials", "2", *SHORT, "--workers", "1",
                 "--store", store)
    b = cli_proc("run", "door", "-P", "retrace.backup=0.5s:1s:0.5s", "--trials", "3", *SHORT, "--workers", "1",
                 "--store", store)
    for p in (a, b):
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    with Store(store) as s:
        rows = s.rows()
        assert sum(r.experiment == "course" for r in rows) == 6 and sum(r.experiment == "door" for r in rows) == 6
        assert len({(r.experiment, r.params, r.seed) for r in rows}) == 12


def _open_store(path: str) -> list[str]:
    with Store(path) as s:
        return sorted(s._tables())


def test_many_commands_opening_one_new_store_at_once(tmp_path):
    """A CI run caught two sweeps starting together: the second saw the first's empty, half-made
    file and refused it as foreign. Every opener must get the store, made exactly once."""
    import multiprocessing
    for attempt in range(5):
        path = str(tmp_path / f"new{attempt}.sqlite")
        with multiprocessing.get_context("spawn").Pool(6) as pool:
            got = pool.map(_open_store, [path] * 12)
        assert got == [["meta", "trials"]] * 12
        with Store(path) as s:
            assert s.db.execute("SELECT COUNT(*) FROM meta").fetchone()[0] == 2


def test_an_empty_sqlite_file_becomes_a_store(tmp_path):
    path = tmp_path / "empty.sqlite"
    sqlite3.connect(path).close()  # a database without a table: nothing in it to overwrite
    with Store(path) as s:
        assert s._tables() == {"meta", "trials"}


def test_fresh_runs_every_trial_again(tmp_path, capsys):
    store = str(tmp_path / "s.sqlite")
    out = tmp_path / "s.json"
    assert run_cli("run", "door", "--trials", "2", *SHORT, "--store", store) == 0
    assert run_cli("run", "door", "--trials", "2", *SHORT, "--store", store, "--json", str(out)) == 0
    assert json.loads(out.read_text())["experiments"]["door"]["ran"] == 0
    assert run_cli("run", "door", "--trials", "2", *SHORT, "--store", store, "--fresh", "--json", str(out)) == 0
    assert json.loads(out.read_text())["experiments"]["door"]["ran"] == 2


@pytest.mark.parametrize("content, message", [
    (b"this is not a database at all\n" * 10, "not a SQLite database"),
    (b"SQLite format 3\x00" + b"\xff" * 4000, "not a usable experiment store"),
    (None, "not an experiment store (tables: results)"),
])
def test_a_corrupt_or_foreign_store_is_refused(tmp_path, capsys, content, message):
    path = tmp_path / "bad.sqlite"
    if content is None:
        con = sqlite3.connect(path)
        con.execute("CREATE TABLE results (x)")
        con.commit()
        con.close()
    else:
        path.write_bytes(content)
    before = path.read_bytes()
    assert run_cli("run", "door", "--trials", "1", *SHORT, "--store", str(path)) == 1
    err = capsys.readouterr().err
    assert message in err and str(path) in err and "Traceback" not in err and "internal error" not in err
    assert path.read_bytes() == before  # never touched
    assert run_cli("report", "--store", str(path)) == 1


# ------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("args, message, status", [
    (["run", "corse"], "no experiment named 'corse'", 2),
    (["run", "door", "--kill", "vere"], "has no module 'vere'", 2),
    (["run", "door", "--disable-level", "Avoidance"], "has no level 'Avoidance'", 2),
    (["run", "door", "-P", "veer.hold=2s:1s:0.5s"], "HI (1s) is below LO (2s)", 2),
    (["run", "door", "-P", "veer.hold=1s:2s"], "a range has three parts", 2),
    (["run", "door", "-P", "veer.hold=1s:2ms:1s"], "must share one unit", 2),
    (["run", "door", "-P", "veer.hold=0.5s:1s:0s"], "STEP must be positive", 2),
    (["run", "door", "-P", "veer.hodl=0.5s:1s:0.5s"], "has no parameter 'veer.hodl'", 2),
    (["run", "door", "--trials", "0"], "argument --trials: 0 is not positive", 2),
    (["run", "door", "--json", "{tmp}/no/such/dir/s.json"], "does not exist", 2),
    (["ablate", "dor"], "did you mean 'door'", 2),
    (["report", "corse", "--store", "{tmp}/none.sqlite"], "no such store", 1),
])
def test_bad_input_gives_a_clear_error(tmp_path, capsys, args, message, status):
    """Flags naming what does not exist are usage errors (exit 2, docs/cli.md); files are input errors (1)."""
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    extra = [] if args[0] == "report" else [*SHORT, "--store", str(tmp_path / "s.sqlite")]
    assert run_cli(*args, *extra) == status
    err = capsys.readouterr().err
    assert message in err, err
    assert "Traceback" not in err and "internal error" not in err
    if "corse" in args:
        assert "did you mean 'course'" in err or "no such store" in err


def test_bad_grid_files(tmp_path, capsys):
    bad = tmp_path / "grid.toml"
    store = str(tmp_path / "s.sqlite")
    for text, message in (('[grid]\n"veer.hold" = [\n', "grid.toml:"),
                          ('[grid]\n"veer.hold" = []\n', "non-empty list"),
                          ('[sweep]\nx = 1\n', "exactly one table, [grid]"),
                          ('[grid]\n"veer.hold" = "2s:1s:1s"\n', "grid.toml:2: grid.veer.hold: HI")):
        bad.write_text(text)
        assert run_cli("run", "door", "--grid", str(bad), *SHORT, "--store", store) != 0
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err, err


def test_sweep_ranges():
    assert expand("veer.hold", "0.5s:2s:0.25s") == ["0.5s", "0.75s", "1s", "1.25s", "1.5s", "1.75s", "2s"]
    assert expand("n", "1:10:4") == ["1", "5", "9"]
    assert expand("veer.hold", "1.5s") == ["1.5s"]


# ------------------------------------------------------------------------------ sweeps, ablation, report, JSON
def test_sweep_ablation_report_and_json_schema(tmp_path, capsys):
    import jsonschema
    store = str(tmp_path / "s.sqlite")
    grid = tmp_path / "grid.toml"
    grid.write_text('[grid]\n"veer.hold" = ["0.5s", "1s", "1.5s"]\n')
    summary = tmp_path / "sweep.json"
    assert run_cli("run", "door", "--grid", str(grid), "--trials", "2", *SHORT, "--store", store,
                   "--json", str(summary)) == 0
    assert run_cli("run", "door", "course", "--trials", "2", *SHORT, "--store", store) == 0
    chart, table = tmp_path / "ablation.png", tmp_path / "ablation.md"
    assert run_cli("ablate", "door", "--disable-each-level", "--trials", "2", *SHORT, "--store", store,
                   "-o", str(chart), "--markdown", str(table)) == 0
    assert chart.stat().st_size > 1000
    md = table.read_text()
    for level in ("Stall", "Avoid", "Thigmo"):
        assert f"level {level} disabled" in md

    schema = json.loads((ROOT / "docs" / "experiment-summary.schema.json").read_text())
    data = json.loads(summary.read_text())
    jsonschema.validate(data, schema)
    door = data["experiments"]["door"]
    assert door["trials"] == 6 and len(door["variants"]) == 3 and door["paper"]["successes"] == 4
    assert [v["variant"]["params"]["veer.hold"] for v in door["variants"]] == ["0.5s", "1s", "1.5s"]

    # the report groups the short runs (--seconds 2) by run length: the sweep and the
    # ablation appear with their plots; the markdown keeps what lies outside its markers
    doc = tmp_path / "doc.md"
    doc.write_text("# Title\n\nhand-written\n\n<!-- BEGIN generated by `herbertc experiment report --markdown` -->\n"
                   "old\n<!-- END generated -->\n\ntail\n")
    html = tmp_path / "r.html"
    assert run_cli("report", "--store", store, "--markdown", str(doc), "-o", str(html)) == 0
    text = doc.read_text()
    assert text.startswith("# Title\n\nhand-written\n") and text.endswith("<!-- END generated -->\n\ntail\n")
    assert "old\n" not in text and "`door`" in text
    assert "Sweep of `veer.hold (2 s runs)`" in text and "| 1.5s | " in text
    assert "### Ablation: door" in text and "level Thigmo disabled" in text
    page = html.read_text()
    assert "Sweep of veer.hold (2 s runs)" in page and "<h3>Ablation</h3>" in page
    assert (tmp_path / "r_files" / "door-sweep-veer_hold__2_s_runs_.png").exists()
    assert (tmp_path / "r_files" / "door-ablation-0.png").exists()


def test_report_table_with_paper_figures_and_worst_trial(tmp_path, capsys):
    """The as-committed variant (no --seconds) fills the main table: paper beside simulation."""
    store = str(tmp_path / "s.sqlite")
    assert run_cli("run", "door", "--trials", "2", "--quiet", "--store", store) == 0
    md, html = tmp_path / "r.md", tmp_path / "r.html"
    assert run_cli("report", "--store", store, "--markdown", str(md), "-o", str(html)) == 0
    text = md.read_text()
    line = next(ln for ln in text.splitlines() if ln.startswith("| `door`"))
    assert "4/5 (80%)" in line and "/2 |" in line and "(p = " in line
    page = html.read_text()
    assert "worst trial: seed" in page and "typical trial: seed" in page and ".csv'" in page
    assert (tmp_path / "r_files" / "door-composite.png").exists()
