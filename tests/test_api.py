"""The public Python API (herbertc/__init__.py): load, Circuit, Run, WorldRun, Diagram.

Every result is compared with what the command line writes for the same run, so the two
cannot drift (the CLI is built on the API; these tests would catch a second code path)."""
from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

import herbertc
from herbertc.cli import main

from helpers import ROOT, c_backend_available

HAND = str(ROOT / "circuits/hand.hb")
SNAIL = str(ROOT / "circuits/snail.hb")
GRASP = str(ROOT / "circuits/stimuli/hand-grasp.toml")
SHORE = str(ROOT / "circuits/stimuli/snail-shore.toml")

BACKENDS = [pytest.param("ref"), pytest.param("py"),
            pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                       reason=str(c_backend_available())))]


def cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(argv))
    return rc, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def hand():
    return herbertc.load(HAND)


# ---------------------------------------------------------------- load and errors
def test_load_gives_name_clock_sensors_actuators_params(hand):
    assert (hand.name, hand.clock_hz) == ("hand", 100.0)
    assert hand.sensors == ["beam", "force", "tips", "wrist"] and hand.actuators == ["hand"]
    assert hand.params == {"deposit.hold": 100, "excess.hold": 10}
    assert herbertc.load(HAND, params={"deposit.hold": "1.5s"}).params["deposit.hold"] == 150


def test_errors_are_one_exception_with_every_diagnostic_located():
    src = "circuit x\nclock 10 Hz\nsensor a : bit\nmodule m -> b { when a output 1 }\n"
    with pytest.raises(herbertc.CircuitError) as e:
        herbertc.load(src)
    [p] = e.value.errors
    assert (p.file, p.line, p.column, p.code) == ("<string>", 4, 13, "E0101") and "unknown actuator 'b'" in p.message
    assert "<string>:4:13: error[E0101]" in str(e.value) and "^" in str(e.value) and e.value.status == 1


def test_a_broken_file_reports_its_path(tmp_path):
    f = tmp_path / "bad.hb"
    f.write_text("circuit bad\nclock 10 Hz\nsensor s : u8\nsensor s : u8\n")
    with pytest.raises(herbertc.CircuitError) as e:
        herbertc.load(f)
    assert any(p.code == "E0102" and p.file == str(f) and p.line == 4 for p in e.value.problems)


def test_problems_carry_the_span_end_notes_and_help():
    src = "circuit x\nclock 10 Hz\nsensor beam : bit\nsensor beam : u8\n"
    with pytest.raises(herbertc.CircuitError) as e:
        herbertc.load(src)
    [p] = e.value.errors
    assert (p.code, p.line, p.column, p.end_line, p.end_column) == ("E0102", 4, 8, 4, 12)
    assert p.notes == (herbertc.Note("first declared here", "<string>", 3, 8, 3, 12),)  # renamed like the text
    assert p.help and p.help in str(e.value) and "note: <string>:3:8: first declared here" in str(e.value)


def test_check_json_is_built_on_load():
    from herbertc.check_json import problem_dict
    bad = str(ROOT / "tests/bad/09-two-drivers.hb")
    with pytest.raises(herbertc.CircuitError) as e:
        herbertc.load(bad)
    rc, out, _ = cli("check", "--format", "json", bad)
    assert json.loads(out) == [problem_dict(p) for p in e.value.problems] and rc == e.value.status
    assert any(d["notes"] and d["end"] for d in json.loads(out))


@pytest.mark.parametrize("kw, text", [({"kill": ["grib"]}, "did you mean 'grab'"),
                                      ({"disable_levels": ["grip"]}, "did you mean 'Grip'"),
                                      ({"params": {"deposit.hold": "3"}}, "deposit.hold is a duration"),
                                      ({"params": {"nope": "1"}}, "no parameter 'nope'")])
def test_arguments_that_do_not_fit_the_circuit_raise_circuit_error_status_2(kw, text):
    with pytest.raises(herbertc.CircuitError) as e:
        herbertc.load(HAND, **kw)
    assert text in str(e.value) and e.value.status == 2


def test_warnings_are_kept_not_raised(tmp_path):
    c = herbertc.load("circuit w\nclock 10 Hz\nsensor a : bit\nsensor unused : bit\n"
                      "type C = enum { x, y }\nactuator o : C idle x\nmodule m -> o { when a output y }\n")
    assert [w.code for w in c.warnings] == ["W0001"] and "unused" in c.warnings_text


# ---------------------------------------------------------------- simulate
@pytest.mark.parametrize("backend", BACKENDS)
def test_simulate_trace_is_the_clis_byte_for_byte(hand, backend, tmp_path):
    run = hand.simulate(GRASP, backend=backend)
    run.to_csv(tmp_path / "api.csv")
    rc, _, err = cli("simulate", HAND, "--stimulus", GRASP, "--backend", backend, "--trace", str(tmp_path / "cli.csv"))
    assert rc == 0, err
    assert (tmp_path / "api.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert len(run) == 500 and run["hand"].dtype == np.int64


def test_wires_labels_and_winners(hand):
    run = hand.simulate(GRASP)
    lines = (run.rows or [])
    assert len(lines) == run.ticks == len(run.time)
    i = run.names.index("hand.winner")
    assert list(run.winner("hand")) == [run.columns[i].type.labels[r[i]] for r in lines]
    assert set(run.winner("hand")) >= {"grab", "crush+grab", "excess"}
    labels = run.labels("hand")
    assert {str(v) for v in labels} <= {"none", "open", "close", "stay"}
    assert run.final == {"hand": labels[-1]}
    crush = run["crush"]  # a module output: masked where CRUSH is silent
    assert np.ma.isMaskedArray(crush) and run.present("crush").any() and not run.present("crush").all()
    assert (run.labels("crush")[~run.present("crush")] == "").all()


def test_unknown_wire_says_what_it_might_be(hand):
    run = hand.simulate(GRASP, ticks=3)
    with pytest.raises(KeyError, match="did you mean 'hand'"):
        run["hnad"]
    with pytest.raises(KeyError, match="no actuator"):
        run.winner("crush")


def test_kill_switches_a_module_off():
    snail = herbertc.load(SNAIL)
    assert "stop" in set(snail.simulate(SHORE).winner("crawl"))
    assert "stop" not in set(herbertc.load(SNAIL, kill=["stop"]).simulate(SHORE).winner("crawl"))


def test_every_stimulus_form_gives_the_same_run(hand):
    ref = hand.simulate(GRASP)
    sensors = {s: ref[s] for s in hand.sensors}  # the per-tick sensor values the TOML produced
    pd = pytest.importorskip("pandas")
    for form in (sensors, {k: v.tolist() for k, v in sensors.items()}, pd.DataFrame(sensors)):
        got = hand.simulate(form)
        assert got.ticks == ref.ticks and all(np.array_equal(np.ma.getdata(got[n]), np.ma.getdata(ref[n]))
                                              for n in ref.names)
    import tomllib
    phases = tomllib.loads((ROOT / "circuits/stimuli/hand-grasp.toml").read_text())["phase"]
    for form in (phases, {"phase": phases}, {p["name"]: {k: v for k, v in p.items() if k != "name"} for p in phases}):
        got = hand.simulate(form)
        assert got.rows == ref.rows and got.phases == ref.phases


def test_bad_stimulus_values_are_user_errors(hand):
    with pytest.raises(herbertc.UserError, match="'bem' is not a sensor.*"):
        hand.simulate({"bem": [0, 1]})
    with pytest.raises(herbertc.UserError, match="out of range"):
        hand.simulate({"beam": [0, 2]})
    with pytest.raises(herbertc.UserError, match="differ in length"):
        hand.simulate({"beam": [0, 1], "tips": [0]})
    with pytest.raises(TypeError):
        hand.simulate(42)


def test_to_pandas_has_labels_and_missing_packets(hand):
    pytest.importorskip("pandas")
    df = hand.simulate(GRASP).to_pandas()
    assert df.index.name == "tick" and len(df) == 500
    assert set(df["hand.winner"].dropna()) >= {"grab", "excess"} and df["crush"].isna().any()


def test_writers_and_plot(hand, tmp_path):
    run = hand.simulate(GRASP)
    run.to_vcd(tmp_path / "r.vcd")
    rc, _, _ = cli("simulate", HAND, "--stimulus", GRASP, "--vcd", str(tmp_path / "c.vcd"))
    assert rc == 0 and (tmp_path / "r.vcd").read_bytes() == (tmp_path / "c.vcd").read_bytes()
    run.timing_diagram(tmp_path / "t.png", wires=["hand", "hand.winner", "beam"])
    assert (tmp_path / "t.png").read_bytes()[:4] == b"\x89PNG"
    ax = run.plot("hand", "force")
    assert [line.get_label() for line in ax.get_lines()[:2]] == ["hand", "force"]
    run.to_html(tmp_path / "r.html")
    assert "<html" in (tmp_path / "r.html").read_text()[:200].lower()


# ---------------------------------------------------------------- info, diagram, code
def test_info_is_what_info_json_prints(hand, monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, out, _ = cli("info", "circuits/hand.hb", "--json")
    assert rc == 0 and json.loads(out) == herbertc.load("circuits/hand.hb").info.as_dict()
    info = hand.info
    assert [lv.name for lv in info.levels] == ["Grip", "Cradle"]
    assert [m.name for m in info.modules] == ["claw", "grab", "deposit", "excess", "crush", "spread"]


def test_diagram_is_the_clis_and_renders_inline(hand, tmp_path):
    d = hand.diagram()
    rc, out, _ = cli("diagram", HAND)
    assert rc == 0 and d.dot == out
    d.save(tmp_path / "h.dot")
    assert (tmp_path / "h.dot").read_text() == out
    with pytest.raises(KeyError, match="did you mean 'Grip'"):
        hand.diagram(level="grip")
    from herbertc.diagram import have_dot
    if have_dot():
        assert d._repr_svg_().lstrip().startswith(("<?xml", "<svg"))


def test_python_source_is_what_compile_writes(hand):
    rc, out, _ = cli("compile", HAND, "--backend", "py")
    assert rc == 0 and hand.python_source() == out


# ---------------------------------------------------------------- the world
def test_run_world_gives_trajectory_contacts_and_every_wire(tmp_path):
    nav = herbertc.load(ROOT / "circuits/navigation.hb")
    run = nav.run_world(ROOT / "world/scenarios/course.toml", seconds=3, seed=8)
    assert run.ticks == len(run.x) == len(run.y) == len(run.rows or []) >= round(3 * nav.clock_hz)
    assert run.contacts == run.result.contacts == int(run.trajectory("contacts")[-1])
    assert run.x.dtype.kind == "f" and np.ptp(run.x) + np.ptp(run.y) > 0  # it moved
    assert set(run.winner(nav.actuators[0])) - {""}
    run.to_csv(tmp_path / "api.csv")
    rc, _, err = cli("simulate", str(ROOT / "circuits/navigation.hb"), "--world", str(ROOT / "world/scenarios/course.toml"),
                     "--seconds", "3", "--seed", "8", "--trace", str(tmp_path / "cli.csv"))
    assert rc == 0, err
    assert (tmp_path / "api.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()


# ---------------------------------------------------------------- experiments
def test_experiment_run_is_the_clis(tmp_path):
    import herbertc.experiment as hx
    res = hx.run("door", trials=2, seconds=2, sweep={"veer.hold": ["0.5s", "1s"]}, workers=1, backend="py")
    assert [f.variant.params for f in res.figures] == [(("veer.hold", "0.5s"),), (("veer.hold", "1s"),)]
    assert all(f.trials == 2 for f in res.figures) and res.planned == 4 and "door" in hx.names()
    out = tmp_path / "s.json"
    rc, _, _ = cli("experiment", "run", "door", "--trials", "2", "--seconds", "2", "-P", "veer.hold=0.5s",
                   "--workers", "1", "--backend", "py", "--quiet", "--store", str(tmp_path / "s.sqlite"),
                   "--json", str(out))
    [cli_variant] = json.loads(out.read_text())["experiments"]["door"]["variants"]
    api_variant = res.summary()["experiments"]["door"]["variants"][0]
    assert rc == 0 and {k: v for k, v in cli_variant.items() if k != "ran"} == {k: v for k, v in api_variant.items() if k != "ran"}
    with pytest.raises(herbertc.UsageError, match="did you mean 'door'"):
        hx.run("dor", trials=1)


def test_a_loaded_scenario_runs_like_its_file():
    from herbertc.world import load_scenario
    nav = herbertc.load(ROOT / "circuits/navigation.hb")
    sc = load_scenario(ROOT / "world/scenarios/course.toml", 8)
    a = nav.run_world(sc, seconds=1)
    b = nav.run_world(ROOT / "world/scenarios/course.toml", seconds=1, seed=8)
    assert a.rows == b.rows and a.result.csv_text() == b.result.csv_text()
    with pytest.raises(ValueError, match="seed"):
        nav.run_world(sc, seconds=1, seed=3)
