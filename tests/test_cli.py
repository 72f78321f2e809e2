"""The command line: check is clean on circuits/, simulate writes byte-identical
trace/VCD/plot twice, bad stimuli and flags get clear messages and the right exit codes."""
from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from herbertc.cli import main

ROOT = Path(__file__).resolve().parents[1]
STIMULI = sorted((ROOT / "circuits" / "stimuli").glob("*-*.*"))


def run_cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(argv))
    return rc, out.getvalue(), err.getvalue()


def test_check_circuits_clean():
    files = [str(p) for p in sorted((ROOT / "circuits").glob("*.hb"))]
    rc, out, err = run_cli("check", *files)
    assert rc == 0 and err == "", err


@pytest.mark.parametrize("stim", STIMULI, ids=lambda p: p.name)
def test_simulate_outputs_are_deterministic(stim: Path, tmp_path: Path, backend, request):
    circuit = ROOT / "circuits" / (stim.name.split("-")[0] + ".hb")
    from conftest import long_run
    if backend == "ref" and circuit.stem == "herbert" and not long_run(request.config):
        pytest.skip("the reference evaluator on the whole creature (~1 min): run with `pytest --long`")
    outs = []
    for k in range(2):
        d = tmp_path / str(k)
        d.mkdir()
        rc, out, err = run_cli("simulate", str(circuit), "--stimulus", str(stim), "--backend", backend,
                               "--trace", str(d / "t.csv"), "--vcd", str(d / "t.vcd"), "--plot", str(d / "t.png"))
        assert rc == 0, err
        outs.append([(d / n).read_bytes() for n in ("t.csv", "t.vcd", "t.png")])
    assert outs[0] == outs[1]
    csv = outs[0][0].decode().splitlines()
    assert csv[0].startswith("tick,")
    assert len(csv) > 10
    assert b"$enddefinitions" in outs[0][1]
    assert outs[0][2][:8] == b"\x89PNG\r\n\x1a\n"


def test_traces_agree_across_backends(tmp_path: Path):
    stim = ROOT / "circuits" / "stimuli" / "hand-grasp.toml"
    files = {}
    for b in ("ref", "py"):
        rc, _, err = run_cli("simulate", str(ROOT / "circuits" / "hand.hb"), "--stimulus", str(stim), "--backend", b,
                             "--trace", str(tmp_path / f"{b}.csv"))
        assert rc == 0, err
        files[b] = (tmp_path / f"{b}.csv").read_bytes()
    assert files["ref"] == files["py"]


@pytest.mark.parametrize("content,ext,expect", [
    ('[[phase]]\nname = "a"\nduration = "1 s"\nbeem = 1\n', "toml", "'beem' is not a sensor of hand"),
    ('[[phase]]\nname = "a"\nbeam = 1\n', "toml", "missing `duration`"),
    ('[[phase]]\nname = "a"\nduration = "1 s"\nforce = 300\n', "toml", "300 is out of range for s8"),
    ('[[phase]\nname = "a"\n', "toml", "TOML syntax error"),
    ('tick,beam\n0,1\n0,0\n', "csv", "is not after the previous row"),
    ('tick,beam\n0,x\n', "csv", "'x' is not an integer"),
    ('time,beam\n0,1\n', "csv", "the first column must be 'tick'"),
])
def test_bad_stimulus_messages(tmp_path: Path, content: str, ext: str, expect: str):
    p = tmp_path / f"bad.{ext}"
    p.write_text(content)
    rc, out, err = run_cli("simulate", str(ROOT / "circuits" / "hand.hb"), "--stimulus", str(p))
    assert rc == 1
    assert expect in err, err
    assert "Traceback" not in err
    assert err.startswith(str(p) + ":")


@pytest.mark.parametrize("argv,expect", [
    (["simulate", "circuits/hand.hb"], "one of the arguments --stimulus --world is required"),
    (["simulate", "circuits/hand.hb", "--stimulus", "circuits/stimuli/hand-grasp.toml", "--kill", "grib"], "did you mean 'grab'"),
    (["simulate", "circuits/hand.hb", "--stimulus", "circuits/stimuli/hand-grasp.toml", "--disable-level", "grip"], "did you mean 'Grip'"),
    (["compile", "circuits/hand.hb", "--backend", "fortran"], "invalid choice"),
    (["frobnicate"], "invalid choice"),
])
def test_usage_errors(argv, expect, monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, out, err = run_cli(*argv)
    assert rc == 2 and expect in err, err


def test_bad_parameter_override(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, _, err = run_cli("simulate", "circuits/hand.hb", "--stimulus", "circuits/stimuli/hand-grasp.toml", "-P", "deposit.hold=1.5 m")
    assert rc == 2 and "deposit.hold is a duration" in err  # a flag error, like --kill's
    rc, _, err = run_cli("simulate", "circuits/hand.hb", "--stimulus", "circuits/stimuli/hand-grasp.toml", "-P", "deposit.hodl=1s")
    assert rc == 2 and "did you mean 'deposit.hold'" in err


def test_compile_python_is_standalone(tmp_path: Path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "hand.py"
    rc, _, err = run_cli("compile", "circuits/hand.hb", "--backend", "py", "-o", str(out))
    assert rc == 0, err
    import subprocess, sys
    code = ("import importlib.util,sys; sys.modules.pop('herbertc', None); "
            f"spec=importlib.util.spec_from_file_location('hand', {str(out)!r}); m=importlib.util.module_from_spec(spec); "
            "spec.loader.exec_module(m); c=m.Circuit(); "
            "print([c.step({'beam': 1})['hand'] for _ in range(3)]); print('herbertc' in sys.modules)")
    r = subprocess.run([sys.executable, "-S", "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == ["['close', 'close', 'close']", "False"]  # plain values; no herbertc import needed


def test_dump_ir(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, out, _ = run_cli("compile", "circuits/hand.hb", "--dump-ir")
    assert rc == 0 and "node hand.P_crush: partial(dominant=crush, inferior=hand.P_spread)" in out


def test_striper_command_finds_the_can_on_the_bench(tmp_path: Path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "bench.png"
    rc, text, err = run_cli("striper", "world/scenarios/bench.toml", "--pose", "0,0,0", "-o", str(out))
    assert rc == 0, err
    assert "can at x=" in text and "rejected" in text
    assert out.read_bytes()[:4] == b"\x89PNG"
    rc, _, err = run_cli("striper", "world/scenarios/bench.toml", "--pose", "0,0", "-o", str(out))
    assert rc == 2 and "X,Y,HEADING" in err
