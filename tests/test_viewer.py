"""`herbertc view` / `simulate --html`: the page's data round-trips the trace, the page
is self-contained, bad input gets clear messages; and, in headless Chromium, stepping
to given ticks shows the trace's values, the winner and its lit path, with no network
request and no console error.

The browser tests skip with a reason when no browser can be driven here, except under
CI (CI=true), where that is a failure: .ci/run installs chromium.
"""
from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from herbertc import ir
from herbertc.driver import compile_file
from herbertc.viewer import WINNER, page_data, read_trace
from herbertc.viewer.screenshot import unavailable
from herbertc.viewer.trace import rle, unrle
from tests.test_cli import run_cli

ROOT = Path(__file__).resolve().parents[1]
HAND = ROOT / "circuits" / "hand.hb"
SNAIL = ROOT / "circuits" / "snail.hb"
NAV = ROOT / "circuits" / "navigation.hb"


@given(st.lists(st.sampled_from(["", "0", "1", "open", "close"]), min_size=1, max_size=200))
def test_rle_round_trips(cells):
    col = rle(cells)
    assert unrle(col, len(cells)) == cells
    assert len(col["s"]) == 1 + sum(a != b for a, b in zip(cells, cells[1:]))


def _simulate(tmp: Path, circuit: Path, stim: str, *extra: str) -> Path:
    rc, _, err = run_cli("simulate", str(circuit), "--stimulus", str(ROOT / "circuits" / "stimuli" / stim),
                         "--trace", str(tmp / "raw.csv"), *extra)
    assert rc == 0, err
    return tmp / "raw.csv"


@pytest.fixture(scope="module")
def hand_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("hand")
    c = compile_file(str(HAND)).circuit
    trace = _simulate(tmp, HAND, "hand-crush.csv")  # with its `hand.winner` column
    rc, _, err = run_cli("view", str(trace), "--circuit", str(HAND), "-o", str(tmp / "hand.html"))
    assert rc == 0, err
    return c, read_trace(trace), tmp / "hand.html"


# ---- without a browser ---------------------------------------------------------------------

def test_page_data_round_trips_the_trace(hand_run):
    c, trace, _ = hand_run
    d = page_data(c, trace)
    assert d["ticks"] == trace.ticks == 400
    for h in trace.header[1:]:
        assert unrle(d["runs"][h], d["ticks"]) == trace.columns[h]
    (hand,) = d["actuators"]
    assert hand["winner"] == "hand.winner"
    assert set(hand["routes"]) == {"claw", "grab", "deposit", "excess", "crush", "spread"}
    # GRAB enters its own suppressor from the dominant side and reaches the hand through the bundle's split
    grab = hand["routes"]["grab"]
    assert len(grab["d"]) == 1 and len(grab["e"]) >= 6


def test_page_is_self_contained(hand_run):
    html = hand_run[2].read_text()
    assert "default-src 'none'" in html  # the CSP forbids every fetch, so a mistake cannot phone home
    body = re.sub(r'xmlns(:xlink)?="[^"]*"', "", html)
    assert not re.search(r"""(src|href)\s*=\s*["'](?!#|data:)""", body)
    assert not re.search(r"https?://(?!www\.w3\.org/)", body)
    assert "<svg" in html and 'id=\\"v0\\"' in html  # the diagram, inside the JSON data


def test_simulate_html_is_deterministic(tmp_path: Path):
    pages = []
    for k in range(2):
        out = tmp_path / f"{k}.html"
        rc, _, err = run_cli("simulate", str(SNAIL), "--stimulus", str(ROOT / "circuits/stimuli/snail-shore.toml"),
                             "--html", str(out))
        assert rc == 0, err
        pages.append(out.read_bytes())
    assert pages[0] == pages[1]


def test_view_of_a_trace_equals_simulate_html(tmp_path: Path):
    stim = str(ROOT / "circuits/stimuli/snail-shore.toml")
    run_cli("simulate", str(SNAIL), "--stimulus", stim, "--trace", str(tmp_path / "t.csv"), "--html", str(tmp_path / "a.html"))
    rc, _, err = run_cli("view", str(tmp_path / "t.csv"), "--circuit", str(SNAIL), "-o", str(tmp_path / "b.html"))
    assert rc == 0, err
    title = re.compile(r"<title>.*?</title>|\"title\":\"[^\"]*\"")
    assert title.sub("", (tmp_path / "a.html").read_text()) == title.sub("", (tmp_path / "b.html").read_text())


@pytest.mark.parametrize("argv,expect", [
    (["view", "{trace}", "--circuit", str(SNAIL), "-o", "{tmp}/x.png"], "supported: .html"),
    (["view", "{tmp}/nope.csv", "--circuit", str(HAND), "-o", "{tmp}/x.html"], "cannot read the trace"),
    (["view", str(ROOT / "circuits/stimuli/hand-crush.csv"), "--circuit", str(HAND), "-o", "{tmp}/x.html"],
     "not written by circuit 'hand'"),
    (["view", "{trace}", "--circuit", str(SNAIL), "-o", "{tmp}/x.html"], "not written by circuit 'snail'"),
    (["view", str(ROOT / "circuits/snail.hb"), "--circuit", str(HAND), "-o", "{tmp}/x.html"], "not a trace"),
    (["view", "{trace}", "--circuit", str(HAND), "--world", "w.toml", "-o", "{tmp}/x.html"], "go together"),
    (["view", "{trace}", "--circuit", str(HAND), "-o", "{tmp}/no/x.html"], "does not exist"),
    (["simulate", str(HAND), "--stimulus", str(ROOT / "circuits/stimuli/hand-crush.csv"), "--html", "{tmp}/no/x.html"],
     "does not exist"),
])
def test_view_bad_input(hand_run, tmp_path: Path, argv, expect):
    trace = hand_run[2].with_name("raw.csv")
    argv = [a.format(trace=trace, tmp=tmp_path) for a in argv]
    rc, _, err = run_cli(*argv)
    assert rc in (1, 2) and expect in err and "Traceback" not in err and "internal error" not in err, err


# ---- in a real browser ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def chromium():
    why = unavailable()
    if why:
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
            pytest.fail(f"CI must run the browser tests: {why}")
        pytest.skip(why)
    from herbertc.viewer.screenshot import browser
    with browser() as b:
        yield b


def _shown(page) -> dict:
    return page.evaluate("""() => ({
      values: Object.fromEntries([...document.querySelectorAll('#values tr')].map(tr => [tr.dataset.wire, tr.cells[2].textContent])),
      winners: Object.fromEntries([...document.querySelectorAll('#winners tr[data-actuator]')].map(tr => [tr.dataset.actuator,
                 [tr.cells[1].textContent, tr.cells[2].textContent]])),
      win: [...document.querySelectorAll('#diagram g.node.win')].map(g => g.id).sort(),
      winTitles: [...document.querySelectorAll('#diagram g.node.win > title')].map(t => t.textContent),
      domTitles: [...document.querySelectorAll('#diagram g.node.dom > title')].map(t => t.textContent).sort(),
      winEdges: [...document.querySelectorAll('#diagram g.edge.win')].map(g => g.id).sort(),
      dom: [...document.querySelectorAll('#diagram g.node.dom')].map(g => g.id).sort(),
      packet: [...document.querySelectorAll('#modules tr.packet')].map(tr => tr.dataset.module).sort(),
      mode: [...document.querySelectorAll('#modules tr.mode-on')].map(tr => tr.dataset.module).sort(),
      tick: document.getElementById('tick').value,
    })""")


def _clean(console) -> list:
    return [m for m in console if m[0] in ("error", "pageerror", "warning")]


def test_browser_steps_and_shows_the_trace(chromium, hand_run, tmp_path: Path):
    from herbertc.viewer.screenshot import open_page
    c, trace, html = hand_run
    d = page_data(c, trace)
    routes = d["actuators"][0]["routes"]
    mods = {m["name"]: m for m in d["modules"]}
    page, console, requests = open_page(chromium, html)
    # keyboard: → one tick, shift+→ one second (100 ticks at 100 Hz), ← back
    page.keyboard.press("ArrowRight")
    page.wait_for_selector("body[data-tick='1']")
    page.keyboard.press("Shift+ArrowRight")
    page.wait_for_selector("body[data-tick='101']")
    page.keyboard.press("ArrowLeft")
    page.wait_for_selector("body[data-tick='100']")
    from herbertc.viewer.screenshot import seek
    winners_seen = set()
    win_col = trace.columns["hand.winner"]
    for t in (0, 5, 37, 100, 180, 250, 320, 399):
        seek(page, t)
        s = _shown(page)
        assert s["tick"] == str(t)
        assert s["values"] == {h: trace.columns[h][t] for h in trace.header[1:]}, t
        w = trace.columns["hand.winner"][t]
        winners_seen.add(w)
        assert s["winners"]["hand"] == [trace.columns["hand"][t], w or "none (idle)"]
        lit = {v for name in w.split("+") if name for v in routes[name]["v"]}
        dom = {v for name in w.split("+") if name for v in routes[name]["d"]}
        edges = {e for name in w.split("+") if name for e in routes[name]["e"]}
        assert set(s["win"]) == lit and set(s["dom"]) == dom and set(s["winEdges"]) == edges, t
        names = [n for n in w.split("+") if n]
        for name in names:  # checked against the SVG and the IR, not the page's own data
            assert mods[name]["v"] in s["win"] and f"module:{name}" in s["winTitles"]
        assert s["domTitles"] == sorted(n.key for n in c.nodes.values() for p in n.ports
                                        if p.role == "dominant" and isinstance(p.source, ir.Output)
                                        and p.source.module.name in names)
        assert s["packet"] == sorted(m.name for m in c.modules.values()
                                     if any(trace.columns[o.label][t] for o in m.outputs))
        assert s["mode"] == sorted(m.name for m in c.modules.values() if m.mode and trace.columns[m.mode.name][t] == "1")
    assert len(winners_seen) >= 3  # the ticks chosen see several winners
    # waveforms: the command and winner rows are labelled with the trace's names for the runs in the window
    labels = page.evaluate("window.herbertcView.waveLabels")
    runs = lambda col: {v for k, v in enumerate(col) if v and (k == 0 or col[k - 1] != v)}  # noqa: E731
    assert set(labels["hand"]) == runs(trace.columns["hand"]) and set(labels["hand.winner"]) == runs(win_col)
    page.fill("#addwire", "force")
    page.press("#addwire", "Enter")
    assert "force" in page.evaluate("window.herbertcView.wires")
    # play advances the run, pause stops it
    seek(page, 0)
    page.click("#play")
    page.wait_for_function("() => window.herbertcView.tick >= 20")
    page.click("#play")
    stopped = page.evaluate("window.herbertcView.tick")
    page.wait_for_timeout(200)
    assert page.evaluate("window.herbertcView.tick") == stopped
    page.screenshot(path=str(tmp_path / "hand.png"))
    assert (tmp_path / "hand.png").read_bytes()[:4] == b"\x89PNG"
    assert requests == [html.resolve().as_uri()]
    assert _clean(console) == []


def test_browser_search_jumps_to_the_next_win_and_change(chromium, hand_run):
    from herbertc.viewer.screenshot import open_page, seek
    _, trace, html = hand_run
    page, console, _ = open_page(chromium, html)
    win = trace.columns["hand.winner"]

    def onset(name, after):
        return next(t for t in range(after + 1, len(win)) if name in win[t].split("+") and name not in win[t - 1].split("+"))

    for name in ("deposit", "crush"):
        seek(page, 0)
        page.fill("#search", name)
        page.press("#search", "Enter")
        want = onset(name, 0)
        page.wait_for_selector(f"body[data-tick='{want}']")
        assert f"{name} wins at tick {want}" in page.inner_text("#status")
    seek(page, 0)
    hand = trace.columns["hand"]
    want = next(t for t in range(1, len(hand)) if hand[t] == "open" and hand[t - 1] != "open")
    page.fill("#search", "hand=open")
    page.click("#next")
    page.wait_for_selector(f"body[data-tick='{want}']")
    page.fill("#search", "nosuch")
    page.click("#next")
    assert "no module or wire 'nosuch'" in page.inner_text("#status")
    assert _clean(console) == []


def test_browser_page_without_winner_columns_says_unknown(chromium, tmp_path: Path):
    """A trace written before traces had `.winner` columns still replays; it lights no path."""
    from herbertc.viewer.screenshot import open_page
    raw = _simulate(tmp_path, HAND, "hand-grasp.toml").read_text().splitlines()
    keep = [k for k, h in enumerate(raw[0].split(",")) if not h.endswith(WINNER)]
    old = tmp_path / "old.csv"
    old.write_text("".join(",".join(r.split(",")[k] for k in keep) + "\n" for r in raw))
    rc, _, err = run_cli("view", str(old), "--circuit", str(HAND), "-o", str(tmp_path / "old.html"))
    assert rc == 0, err
    page, console, requests = open_page(chromium, tmp_path / "old.html")
    assert page.inner_text("#winners td.winner") == "winner unknown"
    assert page.eval_on_selector_all("#diagram g.win", "gs => gs.length") == 0
    assert page.eval_on_selector_all("#diagram g.packet", "gs => gs.length") > 0
    page.fill("#search", "grab")
    page.press("#search", "Enter")
    assert "winner unknown" in page.inner_text("#status")
    assert _clean(console) == [] and len(requests) == 1


def test_browser_world_run_draws_the_map(chromium, tmp_path: Path):
    from herbertc.viewer.screenshot import open_page, seek
    traj = tmp_path / "traj.csv"
    rc, _, err = run_cli("simulate", str(NAV), "--world", str(ROOT / "world/scenarios/course.toml"), "--seconds", "8",
                         "--seed", "8", "--trajectory", str(traj), "--trace", str(tmp_path / "t.csv"),
                         "--html", str(tmp_path / "course.html"))
    assert rc == 0, err
    page, console, requests = open_page(chromium, tmp_path / "course.html")
    assert page.is_visible("#map")
    rows = traj.read_text().splitlines()
    head = rows[0].split(",")
    for t in (0, 80, 160):
        seek(page, t)
        r = dict(zip(head, rows[1 + t].split(",")))
        pose = page.inner_text("#pose")
        assert f"x {float(r['x_m']):.3f} m, y {float(r['y_m']):.3f} m" in pose, (t, pose)
        assert f"contacts {r['contacts']}" in pose
    # the robot is drawn where the trajectory says: the map's pixel there is the body's yellow
    data = json.loads(page.evaluate("JSON.stringify(window.herbertcView.data.world.bounds)"))
    colour = page.evaluate("""([x, y, h, b, R]) => { const cv = document.getElementById('map');
      const sc = Math.min(cv.width / (b[2] - b[0]), cv.height / (b[3] - b[1]));
      const bx = x - 0.5 * R * Math.cos(h), by = y - 0.5 * R * Math.sin(h);  // behind the centre, off the nose line
      return [...cv.getContext('2d').getImageData((bx - b[0]) * sc, cv.height - (by - b[1]) * sc, 1, 1).data]; }""",
                           [float(r["x_m"]), float(r["y_m"]), math.radians(float(r["heading_deg"])), data,
                            page.evaluate("window.herbertcView.data.world.radius")])
    assert colour[:3] == [0xf4, 0xd0, 0x3f]
    assert requests == [(tmp_path / "course.html").resolve().as_uri()]
    assert _clean(console) == []


def test_browser_page_is_usable_at_100k_ticks(chromium, tmp_path: Path):
    """A 100 000-tick run (snail, 10 000 s) loads, seeks and draws the whole-run waveform
    (how fast: bench/viewer.py, docs/performance.md)."""
    from herbertc.viewer.screenshot import open_page, seek
    out = tmp_path / "long.html"
    rc, _, err = run_cli("simulate", str(SNAIL), "--stimulus", str(ROOT / "circuits/stimuli/snail-shore.toml"),
                         "--ticks", "100000", "--html", str(out))
    assert rc == 0, err
    assert out.stat().st_size < 2_000_000
    page, console, _ = open_page(chromium, out)
    page.select_option("#zoom", "0")
    for t in (50_000, 99_999, 12_345):
        seek(page, t)
        assert page.input_value("#tick") == str(t)
    assert page.inner_text("#values tr[data-wire='crawl'] td.val") == page.evaluate("window.herbertcView.value('crawl', 12345)")
    assert _clean(console) == []


def test_view_world_run_checks_the_trajectory(tmp_path: Path):
    course = str(ROOT / "world/scenarios/course.toml")
    traj, trace = tmp_path / "traj.csv", tmp_path / "t.csv"
    rc, _, err = run_cli("simulate", str(NAV), "--world", course, "--seconds", "2", "--trajectory", str(traj),
                         "--trace", str(trace))
    assert rc == 0, err
    rc, _, err = run_cli("view", str(trace), "--circuit", str(NAV), "--world", course, "--trajectory", str(traj),
                         "-o", str(tmp_path / "ok.html"))
    assert rc == 0, err
    d = json.loads(re.search(r'<script type="application/json" id="data">(.*?)</script>',
                             (tmp_path / "ok.html").read_text(), re.S).group(1).replace("<\\/", "</"))
    assert len(d["world"]["x"]) == d["ticks"] == len(trace.read_text().splitlines()) - 1
    traj.write_text("".join(traj.read_text().splitlines(keepends=True)[:-3]))
    rc, _, err = run_cli("view", str(trace), "--circuit", str(NAV), "--world", course, "--trajectory", str(traj),
                         "-o", str(tmp_path / "x.html"))
    assert rc == 1 and "not one run" in err and "Traceback" not in err
    rc, _, err = run_cli("view", str(trace), "--circuit", str(NAV), "--world", course, "--trajectory", str(trace),
                         "-o", str(tmp_path / "x.html"))
    assert rc == 1 and "not a trajectory" in err


# ---- the body: the arm's side view and the striper's sweeps ------------------------------------

REACH = ROOT / "circuits" / "examples" / "reach.hb"
REACH_WORLD = ROOT / "tests" / "world_body" / "reach.toml"


@pytest.fixture(scope="module")
def reach_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("reach")
    rc, _, err = run_cli("simulate", str(REACH), "--world", str(REACH_WORLD), "--seconds", "40",
                         "--trajectory", str(tmp / "traj.csv"), "--trace", str(tmp / "t.csv"),
                         "--html", str(tmp / "reach.html"))
    assert rc == 0, err
    rows = (tmp / "traj.csv").read_text().splitlines()
    head = rows[0].split(",")
    return tmp, [dict(zip(head, r.split(","))) for r in rows[1:]]


def _data(path: Path) -> dict:
    m = re.search(r'<script type="application/json" id="data">(.*?)</script>', path.read_text(), re.S)
    assert m
    return json.loads(m.group(1).replace("<\\/", "</"))


def test_side_view_and_sweeps_come_from_the_run(reach_run):
    from herbertc.world.workspace import world_to_arm
    tmp, traj = reach_run
    w = _data(tmp / "reach.html")["world"]
    arm, striper = w["arm"], w["striper"]
    hand = unrle(arm["hand"], len(traj))
    for t in (0, 200, 500, len(traj) - 1):
        r = traj[t]
        pose = (float(r["x_m"]), float(r["y_m"]), math.radians(float(r["heading_deg"])))
        u, _ = world_to_arm(pose, (float(r["tip_x_m"]), float(r["tip_y_m"])))
        hu, hz = map(float, hand[t].split(","))
        assert abs(hu - u) < 2e-3 and abs(hz - float(r["tip_z_m"])) < 1e-3
    assert unrle(arm["holding"], len(traj)) == [r["holding"] for r in traj]
    assert any(r["holding"] != "-" for r in traj), "the reach circuit grasps the can"
    # the table the can stands on is cut by the hand's slab at the start (reach.toml: a 28" table)
    boxes = json.loads(unrle(arm["sections"], len(traj))[0])
    assert any(abs(b[3] - 28 * 0.0254) < 0.02 for b in boxes), boxes
    # one sweep per 32/30 s, each with the report the trajectory shows from its tick on
    scans = striper["scans"]
    assert abs(len(scans) - 40 / (32 / 30)) <= 1.5
    for s in scans:
        r = traj[s["t"]]
        assert s["report"] == [int(r["can_seen"]), int(r["can_x"]), int(r["can_y"]), int(r["can_disparity"])]
        assert s["img"].startswith("data:image/png;base64,")
    assert any(s["best"] for s in scans), "the striper sees the can at some sweep"


def test_view_of_the_csvs_draws_the_side_view_but_has_no_sweeps(reach_run):
    tmp, traj = reach_run
    rc, _, err = run_cli("view", str(tmp / "t.csv"), "--circuit", str(REACH), "--world", str(REACH_WORLD),
                         "--trajectory", str(tmp / "traj.csv"), "-o", str(tmp / "view.html"))
    assert rc == 0, err
    a, b = _data(tmp / "reach.html")["world"], _data(tmp / "view.html")["world"]
    assert a["arm"] == b["arm"]
    assert b["striper"] is None  # the images are not in the trajectory CSV (docs/viewer.md)


def test_browser_draws_the_arm_and_the_latest_sweep(chromium, reach_run):
    from herbertc.viewer.screenshot import open_page, seek
    tmp, traj = reach_run
    page, console, requests = open_page(chromium, tmp / "reach.html")
    assert page.is_visible("#arm") and page.is_visible("#striper")
    scans = json.loads(page.evaluate("JSON.stringify(window.herbertcView.data.world.striper.scans.map(s => s.t))"))
    seen = next(s for s in scans if traj[s]["can_seen"] == "1")
    for t in (0, seen, seen + 3, len(traj) - 1):
        seek(page, t)
        r = traj[t]
        k = max(j for j, s in enumerate(scans) if s <= t)
        text = page.inner_text("#stripertext")
        assert text.startswith(f"sweep {k + 1} of {len(scans)} at tick {scans[k]}"), (t, text)
        assert (f"can at x {r['can_x']}, y {r['can_y']}, disparity {r['can_disparity']}" in text) == \
            (r["can_seen"] == "1"), (t, text)
        arm = page.inner_text("#armtext")
        assert f"fingers {float(r['hand_sep_in']):.2f} in apart" in arm, (t, arm)
        assert ("holding " + r["holding"] in arm) == (r["holding"] != "-")
    # the image is drawn: the striper canvas is not blank where the sweep has returns
    seek(page, seen)
    dark = page.evaluate("""() => { const cv = document.getElementById('striper');
      const d = cv.getContext('2d').getImageData(0, 0, cv.width, cv.height - 12).data; let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] < 200) n++; return n; }""")
    assert dark > 100
    assert requests == [(tmp / "reach.html").resolve().as_uri()]
    assert _clean(console) == []
