"""`herbertc experiment report --pages`: a replay page per trial, made by running the trial
again and linked only when the replay's trajectory is the stored one."""
from __future__ import annotations

import json
import re
import sqlite3

from herbertc.cli import main
from herbertc.experiment import registry, trial
from herbertc.experiment.registry import Variant
from herbertc.runtime.trace import write_csv
from herbertc.viewer import read_trace, read_trajectory
from herbertc.viewer.trace import unrle

SHORT = ["--quiet"]  # the as-committed variant: the report details it


def _page_data(path) -> dict:
    text = path.read_text()
    m = re.search(r"<script type=\"application/json\" id=\"data\">(.*?)</script>", text, re.S)
    assert m, "the page carries its data"
    return json.loads(m.group(1).replace("<\\/", "</"))


def test_every_trial_gets_a_page_that_is_the_stored_run(tmp_path, capsys):
    store = str(tmp_path / "s.sqlite")
    assert main(["experiment", "run", "course", "--trials", "2", *SHORT, "--store", store]) == 0
    html = tmp_path / "r.html"
    assert main(["experiment", "report", "--store", store, "-o", str(html), "--pages", "all"]) == 0
    report = html.read_text()
    links = re.findall(r"href='(r_files/trials/course-\d{10}\.html)'", report)
    assert len(set(links)) == 2, report
    # the page shows the stored trial: the replay's trajectory is the one the store hashed,
    # and the page's map path and winner wires are the replay's
    with sqlite3.connect(store) as db:
        seed, digest, files = db.execute(
            "SELECT seed, trajectory_sha256, files FROM trials ORDER BY trial LIMIT 1").fetchone()
    rep = trial.replay(registry.get("course"), seed, Variant.make(), "py")
    assert rep.trajectory_sha256 == digest
    data = _page_data(tmp_path / f"r_files/trials/course-{seed:010d}.html")
    stored = read_trajectory(json.loads(files)["trajectory"])
    assert data["world"]["x"] == [round(float(v), 3) for v in stored.columns["x_m"]]
    trace_csv = tmp_path / "t.csv"
    write_csv(str(trace_csv), rep.controller.columns, rep.controller.rows)
    trace = read_trace(trace_csv)
    winners = [h for h in trace.header if h.endswith(".winner")]
    assert winners
    for col in winners:
        assert unrle(data["runs"][col], data["ticks"]) == trace.columns[col]


def test_a_replay_that_differs_from_the_store_is_not_linked(tmp_path):
    store = str(tmp_path / "s.sqlite")
    assert main(["experiment", "run", "course", "--trials", "1", *SHORT, "--store", store]) == 0
    with sqlite3.connect(store) as db:
        db.execute("UPDATE trials SET trajectory_sha256 = ?", ("0" * 64,))
    html = tmp_path / "r.html"
    assert main(["experiment", "report", "--store", store, "-o", str(html), "--pages", "key"]) == 0
    report = html.read_text()
    assert "r_files/trials/" not in report
    assert "no replay: the replay&#x27;s trajectory differs from the stored trial&#x27;s (" in report


def test_no_pages(tmp_path):
    store = str(tmp_path / "s.sqlite")
    assert main(["experiment", "run", "course", "--trials", "1", *SHORT, "--store", store]) == 0
    assert main(["experiment", "report", "--store", store, "-o", str(tmp_path / "r.html"), "--pages", "none"]) == 0
    assert not (tmp_path / "r_files" / "trials").exists()
    assert "every trial (1)" in (tmp_path / "r.html").read_text()
