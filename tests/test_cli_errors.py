"""A user mistake on the command line gets a clear message and the documented exit code
(herbertc.errors.Exit, docs/cli.md), never "internal error" or a traceback: output paths
(issue 17 point 1), run lengths (3), Ctrl-C (4), CSV stimuli (5), the exit-code
convention (8)."""
from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from herbertc.cli import MAX_TICKS, main
from herbertc.errors import Exit
from helpers import sigint_default

ROOT = Path(__file__).resolve().parents[1]
SNAIL = str(ROOT / "circuits" / "snail.hb")
HAND = str(ROOT / "circuits" / "hand.hb")
NAV = str(ROOT / "circuits" / "navigation.hb")
SHORE = str(ROOT / "circuits" / "stimuli" / "snail-shore.csv")
DOOR = str(ROOT / "world" / "scenarios" / "door.toml")
BENCH = str(ROOT / "world" / "scenarios" / "bench.toml")


def run_cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(argv))
    return rc, out.getvalue(), err.getvalue()


def assert_clean(err: str) -> None:
    assert "internal error" not in err and "Traceback" not in err and "bug in herbertc" not in err, err


# ---------------------------------------------------------------- point 1: output paths
# (command line with {out} for the output, the output's extension); each writer once
WRITERS = [
    (["simulate", SNAIL, "--stimulus", SHORE, "--trace", "{out}"], ".csv"),
    (["simulate", SNAIL, "--stimulus", SHORE, "--vcd", "{out}"], ".vcd"),
    (["simulate", SNAIL, "--stimulus", SHORE, "--plot", "{out}"], ".png"),
    (["simulate", NAV, "--world", DOOR, "--seconds", "0.5", "--trajectory", "{out}"], ".csv"),
    (["simulate", NAV, "--world", DOOR, "--seconds", "0.5", "--animate", "{out}"], ".gif"),
    (["simulate", NAV, "--world", DOOR, "--seconds", "0.5", "--plot", "{out}"], ".png"),
    (["simulate", NAV, "--world", DOOR, "--seconds", "0.5", "--trace", "{out}"], ".csv"),
    (["plot", "RUN", "--world", DOOR, "-o", "{out}"], ".png"),
    (["striper", BENCH, "--pose", "0,0,0", "-o", "{out}"], ".png"),
    (["compile", SNAIL, "-o", "{out}"], ".py"),
    (["compile", SNAIL, "--backend", "c", "-o", "{out}"], ""),
    (["diagram", SNAIL, "-o", "{out}"], ".dot"),
    (["diff", SNAIL, HAND, "-o", "{out}"], ".dot"),
]
IDS = [f"{w[0][0]}-{w[0][-2]}{w[1]}" for w in WRITERS]


@pytest.fixture(scope="module")
def run_csv(tmp_path_factory) -> str:
    p = tmp_path_factory.mktemp("run") / "run.csv"
    assert main(["simulate", NAV, "--world", DOOR, "--seconds", "1", "--trajectory", str(p)]) == 0
    return str(p)


def _argv(argv: list[str], out: str, run_csv: str) -> list[str]:
    return [out if a == "{out}" else run_csv if a == "RUN" else a for a in argv]


@pytest.mark.parametrize("place", ["missing-dir", "a-directory", "a-file-as-directory"])
@pytest.mark.parametrize("argv,ext", WRITERS, ids=IDS)
def test_bad_output_place_is_a_usage_error(argv, ext, place, tmp_path: Path, run_csv: str):
    (tmp_path / "file").write_text("x")
    out = {"missing-dir": tmp_path / "nope" / f"out{ext}", "a-directory": tmp_path,
           "a-file-as-directory": tmp_path / "file" / f"out{ext}"}[place]
    if ext == "" and place == "a-directory":
        out = tmp_path / "file"  # compile --backend c writes into a directory: give it a file
    before = sorted(p.name for p in tmp_path.iterdir())
    rc, _, err = run_cli(*_argv(argv, str(out), run_csv))
    if ext == "" and place == "missing-dir":  # compile --backend c -o DIR creates DIR (documented)
        assert rc == Exit.OK and (out / "snail.c").exists(), err
        return
    assert rc == Exit.USAGE, err
    assert_clean(err)
    assert str(out) in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before  # nothing written, no temp left


@pytest.mark.parametrize("argv,ext", [w for w in WRITERS if w[1] in (".csv", ".py", ".dot", "")][:6])
def test_unwritable_place_is_a_usage_error(argv, ext, run_csv: str):
    """/proc accepts no new files, even for root (who passes every permission check)."""
    out = f"/proc/herbertc-test-out{ext}"
    rc, _, err = run_cli(*_argv(argv, out, run_csv))
    assert rc == Exit.USAGE, err
    assert_clean(err)
    assert out in err and not os.path.exists(out)


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root may write into a read-only directory")
def test_read_only_directory_is_refused_before_running(tmp_path: Path):
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o500)
    try:
        rc, _, err = run_cli("simulate", SNAIL, "--stimulus", SHORE, "--trace", str(d / "t.csv"))
    finally:
        d.chmod(0o700)
    assert rc == Exit.USAGE and "permission denied" in err
    assert_clean(err)


@pytest.mark.parametrize("argv", [
    ["simulate", SNAIL, "--stimulus", SHORE, "--plot", "x.jpg"],
    ["striper", BENCH, "--pose", "0,0,0", "-o", "x.jpg"],
    ["plot", "run.csv", "--world", DOOR, "-o", "x.bmp"],
    ["diagram", SNAIL, "-o", "x.jpg"],
])
def test_unsupported_image_format_lists_the_supported(argv):
    rc, _, err = run_cli(*argv)
    assert rc == Exit.USAGE and "supported:" in err and ".png" in err, err
    assert_clean(err)


@pytest.mark.parametrize("argv,expect", [
    (["simulate", NAV, "--world", DOOR, "--seed", "-1"], "a seed is an integer >= 0"),
    (["simulate", NAV, "--world", DOOR, "--seed", "x"], "'x' is not an integer"),
    (["striper", BENCH, "--pose", "0,0,0", "--seed", "-1", "-o", "s.png"], "a seed is an integer >= 0"),
    (["striper", BENCH, "--pose", "nan,0,0", "-o", "s.png"], "'nan' is not a finite number"),
    (["striper", BENCH, "--pose", "inf,0,0", "-o", "s.png"], "'inf' is not a finite number"),
    (["striper", BENCH, "--pose", "0,-inf,0", "-o", "s.png"], "'-inf' is not a finite number"),
    (["striper", BENCH, "--pose", "0,0,nan", "-o", "s.png"], "'nan' is not a finite number"),
    (["striper", BENCH, "--pose", "0,0,0", "--time", "nan", "-o", "s.png"], "not a finite number"),
])
def test_bad_numbers_are_usage_errors(argv, expect):
    rc, _, err = run_cli(*argv)
    assert rc == Exit.USAGE and expect in err, err
    assert_clean(err)


# ---------------------------------------------------------------- point 3: run length
@pytest.mark.parametrize("argv,expect", [
    (["--stimulus", SHORE, "--ticks", "0"], "0 is not positive"),
    (["--stimulus", SHORE, "--ticks", "-5"], "-5 is not positive"),
    (["--stimulus", SHORE, "--ticks", "10000000000"], f"more than the limit of {MAX_TICKS:,} ticks"),
    (["--stimulus", SHORE, "--ticks", "30", "--max-ticks", "20"], "more than the limit of 20 ticks"),
    (["--world", DOOR, "--seconds", "0"], "not a positive, finite number of seconds"),
    (["--world", DOOR, "--seconds", "-1"], "not a positive, finite number of seconds"),
    (["--world", DOOR, "--seconds", "nan"], "not a positive, finite number of seconds"),
    (["--world", DOOR, "--seconds", "inf"], "not a positive, finite number of seconds"),
    (["--world", DOOR, "--seconds", "1e9"], "--max-ticks"),
    (["--stimulus", SHORE, "--seconds", "5"], "need --world"),
    (["--world", DOOR, "--ticks", "5"], "--ticks is for --stimulus"),
])
def test_run_length_is_bounded(argv, expect):
    t0 = time.perf_counter()
    rc, _, err = run_cli("simulate", NAV if "--world" in argv else SNAIL, *argv)
    assert rc == Exit.USAGE and expect in err, err
    assert_clean(err)
    assert time.perf_counter() - t0 < 60  # refused up front, not after running


def test_a_long_stimulus_is_bounded_too(tmp_path: Path):
    p = tmp_path / "long.toml"
    p.write_text('[[phase]]\nname = "forever"\nduration = "1000000000 s"\nslope = 20\n')
    rc, _, err = run_cli("simulate", SNAIL, "--stimulus", str(p))
    assert rc == Exit.USAGE and "--max-ticks" in err, err


def test_max_ticks_raises_the_limit():
    rc, out, err = run_cli("simulate", SNAIL, "--stimulus", SHORE, "--ticks", "30", "--max-ticks", "30")
    assert rc == Exit.OK and "30 ticks" in out, err


# ---------------------------------------------------------------- point 4: Ctrl-C
def _interrupting(real):
    """A writer that writes half its output, then is interrupted (as by Ctrl-C)."""
    def writer(*args, **kwargs):
        out = next(a for a in args if isinstance(a, (str, Path)) and Path(a).suffix in (".gif", ".vcd", ".csv"))
        Path(out).write_bytes(b"GIF89a partial")
        raise KeyboardInterrupt
    return writer


@pytest.mark.parametrize("argv,target", [
    (["simulate", NAV, "--world", DOOR, "--seconds", "0.5", "--animate", "{out}.gif"], "herbertc.world.plot.animate"),
    (["simulate", SNAIL, "--stimulus", SHORE, "--vcd", "{out}.vcd"], "herbertc.runtime.trace.write_vcd"),
    (["simulate", SNAIL, "--stimulus", SHORE, "--trace", "{out}.csv"], "herbertc.runtime.trace.write_csv"),
])
def test_interrupted_writer_leaves_nothing(argv, target, tmp_path: Path, monkeypatch):
    mod, _, name = target.rpartition(".")
    monkeypatch.setattr(sys.modules.get(mod) or __import__(mod, fromlist=[name]), name,
                        _interrupting(getattr(__import__(mod, fromlist=[name]), name)))
    out = str(tmp_path / "out")
    rc, _, err = run_cli(*[a.replace("{out}", out) for a in argv])
    assert rc == Exit.INTERRUPTED and "interrupted" in err, err
    assert list(tmp_path.iterdir()) == []  # neither the output nor its temporary file


def test_ctrl_c_during_animate(tmp_path: Path):
    """A real SIGINT part-way: either the GIF is complete (the run had finished) or absent."""
    gif = tmp_path / "run.gif"
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "herbertc", "simulate", NAV, "--world", DOOR, "--seconds", "20",
                             "--animate", str(gif)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            preexec_fn=sigint_default)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None and not any(tmp_path.iterdir()):
        time.sleep(0.05)  # until the GIF's temporary file appears: the writer is busy
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert_clean(err)
    if proc.returncode == Exit.INTERRUPTED:
        assert "interrupted" in err
        assert list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())
    else:
        assert proc.returncode == 0, err
        from PIL import Image
        with Image.open(gif) as im:
            assert im.n_frames > 100  # 20 s at 10 Hz, subsampled to at most 200 frames


# ---------------------------------------------------------------- point 5: CSV stimuli
@pytest.mark.parametrize("content,expect,where", [
    ("tick,beam,force\n0,1\n", "row has 2 cells but the header has 3", ":2:4:"),
    ("tick,beam,force\n0,1,2,3\n", "row has 4 cells but the header has 3", ":2:7:"),
    ("tick,beam,beam\n0,1,0\n", "column 'beam' appears twice (first at column 6)", ":1:11:"),
    ("tick,beam\n", "the stimulus has a header but no rows", ":1:1:"),
    ("tick,beam\n\n\n", "the stimulus has a header but no rows", ":"),
])
def test_bad_csv_rows(content, expect, where, tmp_path: Path):
    p = tmp_path / "s.csv"
    p.write_text(content)
    rc, _, err = run_cli("simulate", HAND, "--stimulus", str(p))
    assert rc == Exit.INPUT and expect in err, err
    assert err.startswith(f"{p}{where}"), err
    assert_clean(err)


# ---------------------------------------------------------------- point 8: one convention
@pytest.mark.parametrize("argv", [
    ["simulate", HAND, "--stimulus", SHORE, "-P", "deposit.hodl=1s"],
    ["simulate", HAND, "--stimulus", SHORE, "-P", "deposit.hold=1.5 m"],
    ["simulate", HAND, "--stimulus", SHORE, "-P", "nonsense"],
    ["simulate", HAND, "--stimulus", SHORE, "--kill", "grib"],
    ["simulate", HAND, "--stimulus", SHORE, "--disable-level", "grip"],
    ["compile", SNAIL, "--standalone"],
    ["compile", SNAIL, "--backend", "py", "--standalone", "-o", "x.py"],
    ["compile", SNAIL, "--dump-ir", "-o", "x.py"],
])
def test_flag_errors_all_exit_2(argv):
    rc, _, err = run_cli(*argv)
    assert rc == Exit.USAGE, err
    assert_clean(err)


def test_standalone_says_it_needs_c():
    rc, _, err = run_cli("compile", SNAIL, "--standalone")
    assert "--backend c" in err


def test_help_documents_the_exit_codes(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for code in Exit:
        assert f"  {int(code):<4} " in out, (code, out)
    assert (ROOT / "docs" / "cli.md").read_text().count("| `130` |") == 1


def test_a_circuit_the_default_binding_cannot_drive_mentions_robot():
    rc, _, err = run_cli("simulate", SNAIL, "--world", DOOR, "--seconds", "1")
    assert rc == Exit.INPUT, err
    assert "--robot" in err and "your own" in err
    assert_clean(err)


def test_demo_outputs_are_ignored_by_git():
    names = ["snail.csv", "snail.vcd", "snail.png", "course.png", "course.gif", "hand.svg", "diff.svg", "up.csv"]
    r = subprocess.run(["git", "check-ignore", "--no-index", *names], cwd=ROOT, capture_output=True, text=True)
    if r.returncode == 128:
        pytest.skip(f"git cannot run here: {r.stderr.strip()}")
    assert sorted(r.stdout.split()) == sorted(names)


def test_negative_durations_say_negative(tmp_path: Path):
    p = tmp_path / "neg.toml"
    p.write_text('[[phase]]\nname = "back"\nduration = "-1 s"\nslope = 20\n')
    rc, _, err = run_cli("simulate", SNAIL, "--stimulus", str(p))
    assert rc == Exit.INPUT and "-1 s is not positive" in err and "shorter than one tick" not in err, err
    rc, _, err = run_cli("simulate", HAND, "--stimulus", SHORE, "-P", "deposit.hold=-1s")
    assert rc == Exit.USAGE and "cannot be negative" in err, err


@pytest.mark.parametrize("content", [None, "tick,beam\n0,1\n", b"\xff\xfe",
                                     "time_s,x_m,y_m,heading_deg,stalled,contacts\n0,1\n",
                                     "time_s,x_m,y_m,heading_deg,stalled,contacts\n0,1,x,0,0,0\n",
                                     "time_s,x_m,y_m,heading_deg,stalled,contacts\n0,1,nan,0,0,0\n"])
def test_plot_of_a_bad_run_is_an_input_error(content, tmp_path: Path):
    run = tmp_path / "run.csv"
    if content is not None:
        run.write_bytes(content if isinstance(content, bytes) else content.encode())
    rc, _, err = run_cli("plot", str(run), "--world", DOOR, "-o", str(tmp_path / "map.png"))
    assert rc == Exit.INPUT and err.startswith(str(run)), err
    assert_clean(err)
    assert not (tmp_path / "map.png").exists()


def test_a_device_is_written_through_not_replaced():
    """Renaming a temporary file over /dev/null would replace the device (as root)."""
    rc, _, err = run_cli("simulate", SNAIL, "--stimulus", SHORE, "--trace", "/dev/null")
    assert rc == Exit.OK, err
    assert Path("/dev/null").is_char_device()


def test_docs_cli_md_lists_every_command_and_flag():
    """docs/cli.md is the CLI reference: a new subcommand or flag must be documented there."""
    from herbertc.cli import build_parser
    doc = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    ap = build_parser()
    sub = next(a for a in ap._actions if a.__class__.__name__ == "_SubParsersAction")
    missing = []
    for name, p in sub.choices.items():
        if f"## {name}" not in doc:
            missing.append(name)
        for action in p._actions:
            for opt in action.option_strings:
                if opt not in ("-h", "--help") and opt not in doc:
                    missing.append(f"{name} {opt}")
    assert not missing, f"not in docs/cli.md: {missing}"


@pytest.mark.parametrize("module,argv", [
    ("herbertc.runtime.cosim", [DOOR, "-o", "/nope/run.csv"]),
    ("herbertc.world.plot", [DOOR, "--plot", "/nope/map.png"]),
    ("herbertc.world.plot", [DOOR, "--plot", "map.jpg"]),
])
def test_developer_tools_check_their_outputs_too(module, argv, capsys):
    import importlib
    with pytest.raises(SystemExit) as e:
        importlib.import_module(module).main(argv)
    assert e.value.code == Exit.USAGE
    assert_clean(capsys.readouterr().err)


def test_developer_tools_report_input_errors_cleanly(tmp_path: Path, capsys):
    from herbertc.world.plot import main as plot_main
    assert plot_main([str(tmp_path / "missing.toml"), "--plot", str(tmp_path / "m.png")]) == Exit.INPUT
    err = capsys.readouterr().err
    assert "cannot read scenario" in err
    assert_clean(err)


def test_ctrl_c_that_surfaces_as_another_error_is_still_ctrl_c(tmp_path: Path, monkeypatch):
    """A SIGINT during a C extension's import comes out as ImportError('initialization
    failed'); it is still an interruption (130), not a bug."""
    import herbertc.world.plot as P
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:  # the run was started with Ctrl-C ignored (nohup)
        signal.signal(signal.SIGINT, signal.default_int_handler)

    def animate(sc, run, out, *a, **k):
        Path(out).write_bytes(b"GIF89a partial")
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1)
        except KeyboardInterrupt:
            raise ImportError("initialization failed") from None
    monkeypatch.setattr(P, "animate", animate)
    rc, _, err = run_cli("simulate", NAV, "--world", DOOR, "--seconds", "0.5", "--animate", str(tmp_path / "a.gif"))
    assert rc == Exit.INTERRUPTED and "interrupted" in err, err
    assert list(tmp_path.iterdir()) == []
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # put back


# ---------------------------------------------------------------- a device file has nothing to run
DEVICES = str(ROOT / "circuits" / "devices" / "herbert.hb")


@pytest.mark.parametrize("backend", ["ref", "py", "c"])
def test_a_device_file_checks_but_is_not_simulated(backend, tmp_path: Path):
    stim = tmp_path / "s.toml"
    stim.write_text("[[phase]]\nticks = 3\n")
    assert run_cli("check", DEVICES)[0] == 0
    rc, _, err = run_cli("simulate", DEVICES, "--backend", backend, "--stimulus", str(stim))
    assert rc == Exit.INPUT and "error[E0410]: circuit 'devices' has no modules" in err, err
    assert err.startswith(f"{DEVICES}:6:9:") and "^^^^^^^" in err, err
    assert_clean(err)


def test_a_device_file_is_not_compiled(tmp_path: Path):
    for argv in (["--backend", "py", "-o", str(tmp_path / "d.py")], ["--backend", "c", "-o", str(tmp_path / "c")]):
        rc, _, err = run_cli("compile", DEVICES, *argv)
        assert rc == Exit.INPUT and "E0410" in err, err
        assert_clean(err)
    assert not (tmp_path / "d.py").exists()
