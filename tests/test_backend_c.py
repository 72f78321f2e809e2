"""The C backend on the circuits in circuits/: identical traces to the reference evaluator
and the Python backend, warning-clean C, sanitizer-clean runs, the standalone program,
the cache and the no-compiler path."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from herbertc.backend_c.build import WARN_FLAGS, build_shared, cache_dir, find_compiler
from herbertc.backend_c.emit import generate, write_c
from herbertc.backend_c.names import c_prefix
from herbertc.backend_c.loader import CController
from herbertc.driver import compile_file
from herbertc.interface_of import interface
from herbertc.lower import lower
from herbertc.runtime.backends import BACKENDS
from herbertc.errors import UserError
from herbertc.runtime.stimulus import fields_of, load_stimulus
from strategies import (CIRCUITS, HAVE_CC, REPO, csv_text, first_difference, run_backend, stimuli_of,
                        stimulus_csv, synthetic_changes)

pytestmark = pytest.mark.skipif(not HAVE_CC, reason="no C compiler on this machine (install gcc)")

SYNTHETIC = Path("synthetic")  # a seeded random stimulus (strategies.synthetic_changes), for every circuit
SYNTHETIC_TICKS = 600
CASES = [(c, s) for c in CIRCUITS for s in [*stimuli_of(c), SYNTHETIC]]
CASE_IDS = [f"{c.stem}-synthetic" if s == SYNTHETIC else s.name for c, s in CASES]
# vision.hb's pixel agents make C ~10x the others' and herbert.hb contains vision: the
# costly C checks (sanitizers, warnings) build vision's code once, inside herbert, in the
# regular run; `pytest --long` builds every case
COVERED_BY_HERBERT = {"vision"}
LONG = pytest.mark.long


def _once(cases: list, ids: list[str]) -> list:
    """`cases` with the big circuits' extra cases marked long: vision (inside herbert) and
    every herbert stimulus but the synthetic one."""
    out = []
    for case, cid in zip(cases, ids):
        stem = case[0].stem
        extra = stem in COVERED_BY_HERBERT or (stem == "herbert" and len(case) > 1 and case[1] != SYNTHETIC)
        out.append(pytest.param(*case, id=cid, marks=LONG) if extra else pytest.param(*case, id=cid))
    return out


C_CASES = _once(CASES, CASE_IDS)
C_CIRCUITS = _once([(c,) for c in CIRCUITS], [c.name for c in CIRCUITS])


def _circuit(path: Path):
    res = compile_file(str(path))
    assert res.ok, res.diags.render()
    return res.circuit


def _ticks(circuit, stim_path: Path) -> list[dict[str, int]]:
    if stim_path == SYNTHETIC:
        from herbertc.runtime.stimulus import Stimulus
        stim = Stimulus("synthetic", synthetic_changes(circuit, SYNTHETIC_TICKS))
        return [dict(d) for d in stim.ticks(SYNTHETIC_TICKS)]
    stim = load_stimulus(str(stim_path), interface(circuit))
    return [dict(d) for d in stim.ticks(stim.length)]


def test_the_hand_written_stimuli_are_used():
    assert CIRCUITS and len([s for _, s in CASES if s != SYNTHETIC]) >= 5


@pytest.mark.parametrize("circuit_path,stim_path", CASES, ids=CASE_IDS)
def test_traces_identical_on_every_backend(circuit_path, stim_path):
    c = _circuit(circuit_path)
    ticks = _ticks(c, stim_path)
    runs = {b: run_backend(c, b, ticks) for b in BACKENDS}
    cols = CController(c).columns
    ref_outs, ref_rows = runs["ref"]
    for b in ("py", "c"):
        outs, rows = runs[b]
        assert first_difference(cols, ref_rows, rows, ("ref", b)) is None
        assert outs == ref_outs
    texts = {b: csv_text(cols, runs[b][1]) for b in BACKENDS}
    assert texts["c"] == texts["py"] == texts["ref"]
    assert texts["c"].count("\n") == len(ticks) + 1


@pytest.mark.parametrize("circuit_path,stim_path", CASES, ids=CASE_IDS)
def test_run_many_matches_single_steps(circuit_path, stim_path):
    c = _circuit(circuit_path)
    ticks = _ticks(c, stim_path)
    ctl = CController(c)
    steps = [(ctl.step(t), ctl.probe()) for t in ticks]
    ctl.reset()
    outs, rows = ctl.run_many(ticks)
    assert outs == [o for o, _ in steps]
    assert rows == [r for _, r in steps]
    assert ctl.probe() == steps[-1][1]  # the state's wires are the last tick's
    ctl.reset()
    outs2, rows2 = ctl.run_many(ticks, trace=False)
    assert outs2 == outs and rows2 == []


REF_TICKS = 200  # the reference evaluator is ~50x slower than py: it checks each variant's first ticks


@pytest.mark.parametrize("circuit_path", CIRCUITS, ids=[c.name for c in CIRCUITS])
def test_params_and_disabled_modules_match_python(circuit_path, request):
    """C and py agree on every tick with modules killed, levels disabled and every
    parameter changed, and the reference evaluator with them on the first REF_TICKS ticks
    (on all of them under --long).  The regular run disables at most four levels, spread
    over the circuit (herbert.hb has 20); --long disables each."""
    from helpers import long_run
    long = long_run(request.config)
    c = _circuit(circuit_path)
    ticks = _ticks(c, ([*stimuli_of(circuit_path), SYNTHETIC])[0])
    mods = sorted(c.modules)
    levels = sorted(c.levels)
    if not long and len(levels) > 4:
        levels = [levels[round(i * (len(levels) - 1) / 3)] for i in range(4)]
    variants = [((), None), ((mods[0],), None), ((mods[-1],), None)] + [((lv,), None) for lv in levels]
    params = {n: max(1, v // 2) for n, v in c.param_values.items()}
    variants.append(((), params))
    for disabled, prm in variants:
        want = run_backend(c, "py", ticks, prm, disabled)
        got = run_backend(c, "c", ticks, prm, disabled)
        assert got == want, (disabled, prm)
        n = len(ticks) if long else REF_TICKS
        ref = run_backend(c, "ref", ticks[:n], prm, disabled)
        assert ref == (want[0][:n], want[1][:n]), (disabled, prm)


def test_unknown_param_and_module_are_rejected():
    c = _circuit(CIRCUITS[0])
    with pytest.raises(KeyError):
        CController(c, {"no.such": 1})
    with pytest.raises(KeyError):
        CController(c, None, {"no_such_module"})


def _cc(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([find_compiler(), *args], cwd=cwd, capture_output=True, text=True)


def _compilers() -> list[str]:
    """The system compiler, and clang as well where it is installed (gcc and clang warn differently)."""
    import shutil
    found = [find_compiler()] if HAVE_CC else []
    clang = shutil.which("clang")
    if clang and os.path.realpath(clang) not in map(os.path.realpath, found):
        found.append(clang)
    return found


@pytest.mark.parametrize("circuit_path", C_CIRCUITS)
def test_generated_c_is_warning_clean(circuit_path, tmp_path):
    c = _circuit(circuit_path)
    paths = write_c(lower(c), str(tmp_path), standalone=True, sources=[circuit_path.name])
    x = c_prefix(c.name)  # the files' prefix (`strategic` is reserved by C: str[a-z]...)
    assert [Path(p).name for p in paths] == [f"{x}.h", f"{x}.c", "main.c"]
    step_c = tmp_path / f"{x}.c"
    for cc in _compilers():
        r = subprocess.run([cc, *WARN_FLAGS, "-c", "-o", "step.o", str(step_c)], cwd=tmp_path, capture_output=True, text=True)
        assert r.returncode == 0 and not r.stderr, (cc, r.stderr)
        r = subprocess.run([cc, *WARN_FLAGS, "-o", "prog", *[str(p) for p in sorted(tmp_path.glob("*.c"))]],
                           cwd=tmp_path, capture_output=True, text=True)
        assert r.returncode == 0 and not r.stderr, (cc, r.stderr)


def test_not_inside_a_comparison_is_warning_clean(tmp_path):
    """`(not s) != s` once printed as `!(s != 0) != s` (gcc: -Wlogical-not-parentheses); found by
    the differential test's warning check."""
    from helpers import compile_text
    c = compile_text("circuit ln\nsensor s : bit\nactuator a : bit idle 0\n"
                     "module x -> a {\n  when (not s) != s\n  output not (not s)\n}\n")
    write_c(lower(c), str(tmp_path), standalone=True, sources=["ln.hb"])
    for cc in _compilers():
        r = subprocess.run([cc, *WARN_FLAGS, "-o", "prog", *[str(p) for p in sorted(tmp_path.glob("*.c"))]],
                           cwd=tmp_path, capture_output=True, text=True)
        assert r.returncode == 0 and not r.stderr, (cc, r.stderr)


@pytest.mark.parametrize("circuit_path", CIRCUITS, ids=[c.name for c in CIRCUITS])
def test_step_code_is_freestanding(circuit_path):
    c = _circuit(circuit_path)
    files = generate(lower(c), [circuit_path.name])
    for name, text in files.items():
        includes = {ln.split()[1] for ln in text.splitlines() if ln.startswith("#include")}
        assert includes <= {"<stdint.h>", "<stdbool.h>", "<string.h>", f'"{c_prefix(c.name)}.h"'}, (name, includes)
        for banned in ("malloc", "printf", "FILE", "stdio"):
            assert banned not in text, (name, banned)


def _sanitizer_works(tmp_path: Path) -> str | None:
    tmp_path = tmp_path / "sanitizer-probe"
    tmp_path.mkdir()
    (tmp_path / "probe.c").write_text("int main(void) { return 0; }\n")
    r = _cc(["-fsanitize=address,undefined", "-o", "probe", "probe.c"], tmp_path)
    if r.returncode != 0:
        return f"the compiler cannot build with -fsanitize=address,undefined: {r.stderr.strip()[:200]}"
    r2 = subprocess.run([str(tmp_path / "probe")], capture_output=True, text=True)
    if r2.returncode != 0:
        return f"sanitizer runtime does not run here: {r2.stderr.strip()[:200]}"
    return None


def _standalone(c, circuit_path: Path, tmp_path: Path, flags: list[str]) -> Path:
    write_c(lower(c), str(tmp_path), standalone=True, sources=[circuit_path.name])
    r = _cc([*flags, "-o", "prog", *[p.name for p in sorted(tmp_path.glob("*.c"))]], tmp_path)
    assert r.returncode == 0, r.stderr
    return tmp_path / "prog"


def _stdin_of(c, stim_path: Path) -> str:
    if stim_path == SYNTHETIC:
        changes = synthetic_changes(c, SYNTHETIC_TICKS)
        if changes[-1][0] != SYNTHETIC_TICKS - 1:  # the CSV runs to its last row's tick
            changes = [*changes, (SYNTHETIC_TICKS - 1, {})]
        return stimulus_csv(changes, fields_of(interface(c)))
    if stim_path.suffix == ".csv":
        return stim_path.read_text()
    stim = load_stimulus(str(stim_path), interface(c))
    text = stimulus_csv(stim.changes, {f: t for f, t in fields_of(interface(c)).items()})
    last = stim.length - 1
    if stim.changes[-1][0] != last:  # a TOML stimulus lasts to the end of its last phase
        text += f"{last}," + "," * (len(fields_of(interface(c))) - 1) + "\n"
    return text


@pytest.mark.parametrize("circuit_path,stim_path", C_CASES)
def test_sanitizers_and_standalone_trace(circuit_path, stim_path, tmp_path):
    """main.c + the step code under ASan/UBSan (any report aborts): the full trace it
    prints equals the Python backend's `simulate --trace` CSV byte for byte."""
    why = _sanitizer_works(tmp_path)
    if why:
        pytest.skip(why)
    c = _circuit(circuit_path)
    # -O0: the sanitizers check as much, and herbert.hb's 1.3 MB of C builds in 7 s, not 46 s (-O1)
    prog = _standalone(c, circuit_path, tmp_path,
                       ["-std=c99", "-O0", "-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                        "-fno-omit-frame-pointer"])
    stdin = _stdin_of(c, stim_path)
    r = subprocess.run([str(prog), "--trace"], input=stdin, capture_output=True, text=True,
                       env={**os.environ, "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1"})
    assert r.returncode == 0 and not r.stderr, r.stderr
    ticks = _ticks(c, stim_path)
    _, rows = run_backend(c, "py", ticks)
    assert r.stdout == csv_text(CController(c).columns, rows)


@pytest.mark.parametrize("stim_path", [s for s in stimuli_of(REPO / "circuits" / "hand.hb")], ids=lambda p: p.name)
def test_standalone_hand_actuators_match_python(stim_path, tmp_path):
    """`cc *.c` alone builds the standalone program; its actuator rows equal the Python backend's."""
    circuit_path = REPO / "circuits" / "hand.hb"
    c = _circuit(circuit_path)
    write_c(lower(c), str(tmp_path), standalone=True, sources=["hand.hb"])
    r = subprocess.run(f"{find_compiler()} -o hand *.c", shell=True, cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    out = subprocess.run([str(tmp_path / "hand")], input=_stdin_of(c, stim_path), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    ticks = _ticks(c, stim_path)
    outs, _ = run_backend(c, "py", ticks)
    from herbertc.types import fmt_value
    want = "tick,hand\n" + "".join(f"{t},{fmt_value(o['hand'], c.actuators['hand'].type)}\n" for t, o in enumerate(outs))
    assert out.stdout == want


def test_standalone_flags_and_errors(tmp_path):
    circuit_path = REPO / "circuits" / "hand.hb"
    c = _circuit(circuit_path)
    prog = _standalone(c, circuit_path, tmp_path, ["-std=c99", "-O1"])
    stdin = "tick,beam,force\n0,1,10\n200,0,100\n"
    ticks = [{"beam": 1, "force": 10}] * 200 + [{"beam": 0, "force": 100}] * 100
    for args, disabled, prm in ([], (), None), (["--kill", "grab"], ("grab",), None), \
            (["--disable-level", "Cradle"], ("Cradle",), None), (["-P", "excess.hold=5"], (), {"excess.hold": 5}):
        r = subprocess.run([str(prog), "--ticks", "300", *args], input=stdin, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        outs, _ = run_backend(c, "py", ticks, prm, disabled)
        from herbertc.types import fmt_value
        assert r.stdout.splitlines()[1:] == [f"{t},{fmt_value(o['hand'], c.actuators['hand'].type)}" for t, o in enumerate(outs)]
    for bad_stdin, msg in (("tock,beam\n", "first column"), ("tick,bean\n", "not a sensor field"),
                           ("tick,force\n0,300\n", "out of range"), ("tick,force\n5,1\n3,1\n", "not after"),
                           ("tick,force\n0,x\n", "not an integer"), ("", "empty"),
                           ("tick,force\n", "header but no rows"), ("tick,force,beam\n0,1\n", "fewer cells"),
                           ("tick,force,force\n0,1,1\n", "appears twice")):
        r = subprocess.run([str(prog)], input=bad_stdin, capture_output=True, text=True)
        assert r.returncode == 1 and msg in r.stderr, (bad_stdin, r.stderr)
    r = subprocess.run([str(prog), "--kill", "nobody"], input="tick\n", capture_output=True, text=True)
    assert r.returncode == 2 and "no such module" in r.stderr


def test_no_compiler_is_a_clear_user_error(monkeypatch):
    monkeypatch.setenv("CC", "/nonexistent/herbertc-test-cc")
    with pytest.raises(UserError) as e:
        find_compiler()
    assert "no C compiler found" in e.value.message and "apt-get install gcc" in e.value.hint
    monkeypatch.delenv("CC")
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(UserError) as e:
        find_compiler()
    assert "no C compiler found" in e.value.message


def test_cli_without_compiler_exits_1(monkeypatch, capsys):
    from herbertc.cli import main
    monkeypatch.setenv("CC", "/nonexistent/herbertc-test-cc")
    stim = REPO / "circuits" / "stimuli" / "hand-crush.csv"
    assert main(["simulate", str(REPO / "circuits" / "hand.hb"), "--stimulus", str(stim), "--backend", "c"]) == 1
    err = capsys.readouterr().err
    assert "no C compiler found" in err and "help: install gcc or clang" in err


def test_cli_compile_c_writes_files(tmp_path, capsys):
    from herbertc.cli import main
    assert main(["compile", str(REPO / "circuits" / "snail.hb"), "--backend", "c", "-o", str(tmp_path / "out")]) == 0
    printed = capsys.readouterr().out.split()
    assert [Path(p).name for p in printed] == ["snail.h", "snail.c"]
    assert all(Path(p).exists() for p in printed)


def test_cli_simulate_c_trace_is_byte_identical_to_py(tmp_path):
    from herbertc.cli import main
    stim = REPO / "circuits" / "stimuli" / "hand-grasp.toml"
    for b in ("py", "c"):
        assert main(["simulate", str(REPO / "circuits" / "hand.hb"), "--stimulus", str(stim), "--backend", b,
                     "--trace", str(tmp_path / f"{b}.csv")]) == 0
    assert (tmp_path / "c.csv").read_bytes() == (tmp_path / "py.csv").read_bytes()


def test_cache_key_and_reuse(tmp_path, monkeypatch):
    monkeypatch.setenv("HERBERTC_CACHE", str(tmp_path / "cache"))
    assert cache_dir() == tmp_path / "cache"
    files = {"x.c": "int hb_test_x(void) { return 1; }\n"}
    a = build_shared(files)
    mtime = a.stat().st_mtime_ns
    assert build_shared(files) == a and a.stat().st_mtime_ns == mtime  # a hit: not rebuilt
    b = build_shared(files, ("-std=c99", "-O1", "-fPIC", "-shared"))
    c = build_shared({"x.c": files["x.c"] + "\n"})
    assert len({a, b, c}) == 3
    assert not [p for p in (tmp_path / "cache").iterdir() if p.name.startswith(".build-")]  # temp dirs cleaned up
    monkeypatch.delenv("HERBERTC_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "herbertc"


def test_concurrent_builds_are_safe(tmp_path):
    """Several processes building the same library at once all succeed and load it."""
    env = {**os.environ, "HERBERTC_CACHE": str(tmp_path / "cache")}
    code = ("import ctypes; from herbertc.backend_c.build import build_shared; "
            "p = build_shared({'y.c': 'int hb_test_y(void) { return 7; }\\n'}); "
            "print(ctypes.CDLL(str(p)).hb_test_y())")
    procs = [subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(4)]
    results = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 for p in procs), results
    assert [o.strip() for o, _ in results] == ["7"] * 4
    assert len(list((tmp_path / "cache").glob("*.so"))) == 1


def test_build_error_reports_compiler_message(tmp_path, monkeypatch):
    from herbertc.backend_c.build import BuildError
    monkeypatch.setenv("HERBERTC_CACHE", str(tmp_path / "cache"))
    with pytest.raises(BuildError, match="failed"):
        build_shared({"bad.c": "this is not C\n"})


# ---------------------------------------------------------------- names and strings in C

MANGLE_SEED = REPO / "tests" / "regressions" / "000.hb"


def test_mangling_stress_circuit_is_clean_and_identical(tmp_path):
    """C keywords and library names as entity names (`int`, `while`, `return`, `NULL`,
    `errno`, `strlen`), `a`/`A`, `x_y`/`xy`, a 200-character name: warning-clean C whose
    trace equals the Python backend's."""
    import re
    c = _circuit(MANGLE_SEED)
    assert c.name == "while"
    prog = lower(c)
    files = generate(prog, ["000.hb"], standalone=True)
    assert set(files) == {"hb_while.h", "hb_while.c", "main.c"}
    for text in files.values():
        for ident in re.findall(r"[A-Za-z_][A-Za-z0-9_]*", re.sub(r'"(\\.|[^"\\])*"|/\*.*?\*/', "", text, flags=re.S)):
            assert len(ident) <= 63, ident  # C99's guaranteed significant length
    write_c(prog, str(tmp_path), standalone=True, sources=["000.hb"])
    r = _cc([*WARN_FLAGS, "-o", "prog", "hb_while.c", "main.c"], tmp_path)
    assert r.returncode == 0 and not r.stderr, r.stderr
    stdin = (REPO / "tests" / "regressions" / "000.csv").read_text()
    out = subprocess.run([str(tmp_path / "prog"), "--trace"], input=stdin, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    stim = load_stimulus(str(MANGLE_SEED.with_suffix(".csv")), interface(c))
    _, rows = run_backend(c, "py", [dict(t) for t in stim.ticks(stim.length)])
    assert out.stdout == csv_text(CController(c).columns, rows)
    assert "x" * 199 in out.stdout.splitlines()[0]  # the long name survives in the trace header


def test_circuit_prefixes_cannot_collide_or_clash():
    from herbertc.backend_c.names import c_prefix
    assert c_prefix("hand") == "hand"
    for bad in ("int", "while", "main", "strlen", "memo", "isx", "EDOM", "INT_MAX", "hb_x", "tokens"):
        assert c_prefix(bad).startswith("hb_"), bad
    assert c_prefix("hb_int") != c_prefix("int")
    long_a, long_b = "n" + "x" * 199, "n" + "x" * 198 + "y"
    assert c_prefix(long_a) != c_prefix(long_b) and len(c_prefix(long_a)) <= 40
    assert c_prefix("a") != c_prefix("A")


def test_c_strings_and_comments_are_escaped(tmp_path):
    """Every byte of a string survives as a C literal (quotes, backslashes, trigraphs,
    non-ASCII, control characters), and comment text cannot end the comment."""
    from herbertc.backend_c.names import c_comment, c_string
    samples = ['plain', 'q"uote', 'back\\slash', 'tri??=graph??/', 'new\nline\ttab', 'caf\u00e9 \u2192', '*/ end', '\x01\x7f7']
    prog = ["#include <stdio.h>", "int main(void) {"]
    for s in samples:
        prog.append(f"    /* {c_comment(s)} */ fputs({c_string(s)}, stdout); putchar(0);")
    prog.append("    return 0;\n}\n")
    (tmp_path / "s.c").write_text("\n".join(prog))
    r = _cc([*WARN_FLAGS, "-trigraphs", "-o", "s", "s.c"], tmp_path)
    assert r.returncode == 0 and not r.stderr, r.stderr
    out = subprocess.run([str(tmp_path / "s")], capture_output=True).stdout
    assert out.split(b"\0")[:-1] == [s.encode() for s in samples]


TICK_WRAP = """
circuit wrap
clock 100 Hz
sensor go : bit
type Mode = enum { idle, a, b }
actuator m : Mode idle idle
module fast -> m {
  param period = 70 ms
  packets every period phase 20 ms
  when go
  output a
}
module slow -> m {
  packets every 30 ms phase 10 ms
  output b
}
m <- fast > slow
"""


def test_tick_counter_wraps_at_64_bits_like_python():
    """`packets every` reads the 64-bit tick counter (StateVar.wide): near 2**64 the C
    uint64_t and Python's masked integer must agree through the wrap."""
    from strategies import compile_text
    from herbertc.runtime.backends import make_controller
    c = compile_text(TICK_WRAP)
    start = (1 << 64) - 11
    ctls = {b: make_controller(c, b) for b in BACKENDS}
    ctls["ref"].ev.t = start
    ctls["py"].impl.S.tick = start
    ctls["c"].state.tick = start
    rows = {b: [] for b in BACKENDS}
    for k in range(40):
        for b, ctl in ctls.items():
            ctl.step({"go": k % 7 != 0})
            rows[b].append(ctl.probe())
    assert rows["c"] == rows["py"], first_difference(ctls["c"].columns, rows["py"], rows["c"], ("py", "c"))
    assert ctls["c"].state.tick == ctls["py"].impl.S.tick == 29
    # the reference evaluator's counter is unbounded: it agrees until the wrap only
    assert rows["ref"][:11] == rows["c"][:11]


def test_unwritable_cache_is_a_user_error(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("HERBERTC_CACHE", str(blocker / "cache"))
    with pytest.raises(UserError, match="cannot write the C build cache"):
        build_shared({"z.c": "int hb_test_z(void) { return 0; }\n"})
