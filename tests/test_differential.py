"""Differential testing: random valid circuits (tests/strategies.py) with random stimuli,
every wire compared on every tick across the reference evaluator, the Python backend
and the C backend.  About a third of the circuits are composed of two files: dev.hb, a
subsystem that checks alone, and the root that imports it, reads its signals (a name
both declare is `dev::NAME`), adds devices and modules and inserts levels into dev.hb's
chains with `<+`.  Without a C compiler, ref and py are still compared; the C side
skips (test_the_c_backend_is_compared says so), as do the C-only tests.

Regular run: 120 circuits x 1000 ticks, in four shards that pytest-xdist runs in
parallel (~0.7 CPU s a circuit); `pytest --long` runs 2,000; any size:

    HERBERTC_DIFF_EXAMPLES=10000 python -m pytest tests/test_differential.py -k agree -x

(HERBERTC_DIFF_TICKS changes the ticks per circuit.)  A failure is shrunk by hypothesis
and the shrunk case is saved as tests/regressions/NNN.hb + NNN.csv (stimulus) and, for a
composed case, tests/regressions/lib/NNN-dev.hb (what it imports), which test_regressions
replays forever after.
"""
from __future__ import annotations

import hashlib
import os
import re
import subprocess
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, find, given, settings
from hypothesis.control import current_build_context

from herbertc.backend_c.build import WARN_FLAGS, find_compiler
from herbertc.backend_c.emit import write_c
from herbertc.backend_c.loader import CController, load_programs
from herbertc.driver import compile_file
from herbertc.interface_of import interface
from herbertc.lower import lower
from herbertc.runtime.backends import make_controller
from herbertc.runtime.stimulus import fields_of, load_stimulus
from herbertc.types import ThetaT
from helpers import campaign
from strategies import HAVE_CC, REPO, Case, cases, compile_text, csv_text, first_difference

NO_CC = "no C compiler on this machine (install gcc): C not compared"
needs_cc = pytest.mark.skipif(not HAVE_CC, reason=NO_CC)

EXAMPLES = campaign(120, 2000, "HERBERTC_DIFF_EXAMPLES")  # circuits in all, over SHARDS tests
SHARDS = 4
TICKS = int(os.environ.get("HERBERTC_DIFF_TICKS", "1000"))
REGRESSIONS = REPO / "tests" / "regressions"
TEST_FLAGS = ("-std=c99", "-O1", "-fPIC", "-shared")  # -O1: half the build time of -O2, same code paths
# The regular run draws the same circuits every time (reproducible, so CI does not flake
# on a generator gap: the campaign has found random circuits it writes invalid, E0407 and
# E0408, not fixed yet); `pytest --long` draws new ones (HERBERTC_DIFF_DERANDOMIZE=0/1
# overrides).
DERANDOMIZE = campaign(1, 0, "HERBERTC_DIFF_DERANDOMIZE") == 1
SETTINGS = dict(deadline=None, derandomize=DERANDOMIZE,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
                **({"database": None} if DERANDOMIZE else {}))


@pytest.fixture(scope="module", autouse=True)
def private_cache(tmp_path_factory):
    """Random circuits are built once: keep their libraries out of the user's cache."""
    old = os.environ.get("HERBERTC_CACHE")
    os.environ["HERBERTC_CACHE"] = str(tmp_path_factory.mktemp("herbertc-cache"))
    yield
    if old is None:
        os.environ.pop("HERBERTC_CACHE", None)
    else:
        os.environ["HERBERTC_CACHE"] = old


def compare(circuit, ticks: list[dict[str, int]], disabled=()) -> str | None:
    """None if ref, py and C (when a compiler is here) agree on every wire and command of every tick,
    else the first difference."""
    prog = lower(circuit)
    runs = {}
    for b in ("ref", "py"):
        ctl = make_controller(circuit, b, None, disabled)
        outs, rows = [], []
        for t in ticks:
            outs.append(dict(ctl.step(t)))
            rows.append(tuple(ctl.probe()))
        runs[b] = (outs, rows)
    if HAVE_CC:
        (ct,) = load_programs([prog], circuit.files[-1:], TEST_FLAGS)
        c_ctl = CController(circuit, None, disabled, prog=prog, ctypes_=ct)
        runs["c"] = c_ctl.run_many(ticks)
    cols = make_controller(circuit, "ref").columns
    for b in [b for b in ("py", "c") if b in runs]:
        diff = first_difference(cols, runs["ref"][1], runs[b][1], ("ref", b))
        if diff is None and runs[b][0] != runs["ref"][0]:
            diff = f"actuator commands differ between ref and {b}"
        if diff:
            return diff
    return None


def save_regression(case: Case, why: str) -> Path | None:
    """Write a shrunk failing case as tests/regressions/NNN.hb (+ .csv, + the files it imports
    as lib/NNN-NAME.hb); None if already saved."""
    REGRESSIONS.mkdir(exist_ok=True)
    src = case.source("regression")
    libs = {}
    if case.files:
        nums = [int(p.stem) for p in REGRESSIONS.glob("*.hb") if p.stem.isdigit()]
        stem = f"{max(nums, default=-1) + 1:03d}"
        for name, text in case.files.items():
            libs[f"lib/{stem}-{name}"] = text
            src = src.replace(f'import "{name}"', f'import "lib/{stem}-{name}"')
    header = f"# found by tests/test_differential.py: {why.splitlines()[0][:200]}\n# ticks: {case.ticks}\n"
    if case.disabled:
        header += f"# disabled: {' '.join(case.disabled)}\n"
    text = header + src
    digest = hashlib.sha1(text.encode()).hexdigest()
    for old in REGRESSIONS.glob("*.hb"):
        if hashlib.sha1(old.read_bytes()).hexdigest() == digest:
            return None
    nums = [int(p.stem) for p in REGRESSIONS.glob("*.hb") if p.stem.isdigit()]
    stem = f"{max(nums, default=-1) + 1:03d}"
    for rel, lib in libs.items():
        (REGRESSIONS / rel).parent.mkdir(exist_ok=True)
        (REGRESSIONS / rel).write_text(lib, encoding="utf-8")
    circuit = compile_text(case.source("regression"), "regression.hb", case.files)
    (REGRESSIONS / f"{stem}.csv").write_text(_stimulus_for(case, circuit), encoding="utf-8")
    (REGRESSIONS / f"{stem}.hb").write_text(text, encoding="utf-8")
    return REGRESSIONS / f"{stem}.hb"


def _stimulus_for(case: Case, circuit) -> str:
    """The case's stimulus as CSV, over the circuit's sensor fields, to its last tick."""
    only = set(fields_of(interface(circuit)))
    text = case.stimulus_csv(only)
    if case.changes[-1][0] != case.ticks - 1:  # the CSV runs to its last row's tick
        text += f"{case.ticks - 1}," + "," * (len([f for f in case.fields if f in only]) - 1) + "\n"
    return text


@pytest.mark.parametrize("shard", range(SHARDS))
@settings(max_examples=-(-EXAMPLES // SHARDS), **SETTINGS)
@given(case=cases(TICKS))
def test_random_circuits_agree_on_every_wire(shard: int, case: Case):
    circuit = compile_text(case.source("rnd"), "rnd.hb", case.files)  # the strategy only writes valid circuits
    diff = compare(circuit, case.inputs(), case.disabled)
    if diff is not None:
        ctx = current_build_context()
        saved = save_regression(case, diff) if getattr(ctx, "is_final", True) else None
        raise AssertionError(f"{diff}\n(saved as {saved})\n--- circuit ---\n{case.source('rnd')}")


def _regressions() -> list[Path]:
    return sorted(REGRESSIONS.glob("*.hb"))


@pytest.mark.parametrize("path", _regressions(), ids=lambda p: p.name)
def test_regressions(path: Path):
    text = path.read_text(encoding="utf-8")
    res = compile_file(str(path))  # in place: a composed case imports lib/NNN-*.hb
    assert res.ok, res.diags.render()
    circuit = res.circuit
    m = re.search(r"^# ticks: (\d+)", text, re.M)
    d = re.search(r"^# disabled: (.*)$", text, re.M)
    stim = load_stimulus(str(path.with_suffix(".csv")), interface(circuit))
    n = int(m.group(1)) if m else stim.length
    ticks = [dict(t) for t in stim.ticks(n)]
    assert compare(circuit, ticks, tuple(d.group(1).split()) if d else ()) is None


@needs_cc
def test_the_c_backend_is_compared():
    """Present so that a run without a C compiler reports, by this skip, that C went unchecked."""
    assert HAVE_CC


def test_regressions_exist():
    assert _regressions(), "tests/regressions/ holds hand-written seeds and shrunk failures"


@needs_cc
@settings(max_examples=25, **SETTINGS)
@given(case=cases(50))
def test_random_circuits_compile_warning_clean(case: Case, tmp_path_factory):
    d = tmp_path_factory.mktemp("warn")
    circuit = compile_text(case.source("rnd"), "rnd.hb", case.files)
    write_c(lower(circuit), str(d), standalone=True, sources=["rnd.hb"])
    r = subprocess.run([find_compiler(), *WARN_FLAGS, "-o", "prog", *sorted(str(p) for p in d.glob("*.c"))],
                       cwd=d, capture_output=True, text=True)
    assert r.returncode == 0 and not r.stderr, f"{r.stderr}\n--- circuit ---\n{case.source('rnd')}"


def _sanitizers_ok(d: Path) -> bool:
    (d / "probe.c").write_text("int main(void) { return 0; }\n")
    r = subprocess.run([find_compiler(), "-fsanitize=address,undefined", "-o", "probe", "probe.c"], cwd=d,
                       capture_output=True)
    return r.returncode == 0 and subprocess.run([str(d / "probe")], capture_output=True).returncode == 0


@needs_cc
@settings(max_examples=10, **SETTINGS)
@given(case=cases(300))
def test_random_circuits_under_sanitizers(case: Case, tmp_path_factory):
    """Standalone program + step code under ASan/UBSan on a random stimulus: no report,
    and the trace it prints is the Python backend's, byte for byte."""
    d = tmp_path_factory.mktemp("san")
    if not _sanitizers_ok(d):
        pytest.skip("the sanitizer runtime is missing (-fsanitize=address,undefined does not build or run)")
    (d / "probe.c").unlink()
    circuit = compile_text(case.source("rnd"), "rnd.hb", case.files)
    write_c(lower(circuit), str(d), standalone=True, sources=["rnd.hb"])
    flags = ["-std=c99", "-O0", "-g", "-fsanitize=address,undefined", "-fno-sanitize-recover=all"]
    r = subprocess.run([find_compiler(), *flags, "-o", "prog", *sorted(p.name for p in d.glob("*.c"))],
                       cwd=d, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    args = ["--trace", *[a for m in case.disabled for a in (("--kill", m) if m in case.modules else ("--disable-level", m))]]
    run = subprocess.run([str(d / "prog"), *args], input=_stimulus_for(case, circuit), capture_output=True, text=True)
    assert run.returncode == 0 and not run.stderr, run.stderr
    ctl = make_controller(circuit, "py", None, case.disabled)
    rows = []
    for t in case.inputs():
        ctl.step(t)
        rows.append(ctl.probe())
    assert run.stdout == csv_text(ctl.columns, rows)


def test_save_regression_writes_a_replayable_case(tmp_path, monkeypatch):
    import test_differential as me
    from strategies import T
    monkeypatch.setattr(me, "REGRESSIONS", tmp_path)
    src = ("circuit @NAME@\nclock 10 Hz\nsensor x : u4\nactuator a : u4 idle 0\n"
           "module m -> a {\n  when x > 3\n  output x + 1\n}\n")
    case = Case(src, {"x": T("u", 4)}, [(0, {"x": 2}), (5, {"x": 9})], 20, ("m",), ("m",))
    path = me.save_regression(case, "tick 5: example difference")
    assert path == tmp_path / "000.hb" and (tmp_path / "000.csv").exists()
    assert me.save_regression(case, "tick 5: example difference") is None  # not saved twice
    text = path.read_text()
    assert "# ticks: 20" in text and "# disabled: m" in text
    circuit = compile_text(text)
    stim = load_stimulus(str(tmp_path / "000.csv"), interface(circuit))
    assert stim.length == 20
    assert [dict(t) for t in stim.ticks(20)] == case.inputs()


def test_save_regression_keeps_the_imported_files(tmp_path, monkeypatch):
    import test_differential as me
    from strategies import T
    monkeypatch.setattr(me, "REGRESSIONS", tmp_path)
    dev = "circuit dev\nclock 10 Hz\nsensor x : u4\nsensor unread : u4\nsignal s : u4 = x\n"
    src = ('circuit @NAME@\nclock 10 Hz\nimport "dev.hb"\nsignal s : u4 = dev::s + 1\nactuator a : u4 idle 0\n'
           "module m -> a {\n  output s\n}\n")
    case = Case(src, {"x": T("u", 4), "unread": T("u", 4)}, [(0, {"x": 2, "unread": 1}), (5, {"x": 9})], 20,
                files={"dev.hb": dev})
    path = me.save_regression(case, "tick 5: example difference")
    assert (tmp_path / "lib" / "000-dev.hb").read_text() == dev
    assert 'import "lib/000-dev.hb"' in path.read_text()
    res = compile_file(str(path))  # as test_regressions replays it
    assert res.ok, res.diags.render()
    assert (tmp_path / "000.csv").read_text().splitlines()[0] == "tick,x"  # the dropped sensor is no column
    stim = load_stimulus(str(tmp_path / "000.csv"), interface(res.circuit))
    assert [dict(t) for t in stim.ticks(20)] == [{"x": v["x"]} for v in case.inputs()]
    assert compare(res.circuit, case.inputs()) is None


@settings(max_examples=60, **SETTINGS)
@given(case=cases(50))
def test_composed_cases_are_generated(case: Case):
    """The strategy's composed circuits compile, with their namespace twins qualified."""
    circuit = compile_text(case.source("rnd"), "rnd.hb", case.files)
    if case.files:
        assert "dev.hb" in [Path(f).name for f in circuit.files]


@pytest.mark.parametrize("kind, call", [("valve", " > "), ("vinhibit", "inhibit("), ("cluster", "augment("),
                                        ("peak", "mode peak"), ("oversampled", "oversample "),
                                        ("vsum", "vsum("), ("theta", "theta("), ("pattern", "theta[")])
def test_graded_networks_are_generated(kind, call):
    """The campaign covers graded arbitration (§6.4): each graded node kind (valves, clusters,
    vector fusion, theta-space) and the peak mode memory appear in some random circuit the
    strategy writes (and that circuit compiles)."""
    def has(case: Case) -> bool:
        if ("graded" not in case.src and "vector[" not in case.src and "theta[" not in case.src) \
                or call not in case.src:  # cheap filter before compiling
            return False
        circuit = compile_text(case.source("rnd"), "rnd.hb", case.files)
        if kind == "oversampled":
            return any(n.kind == "cluster" and n.oversample > 1 for n in circuit.nodes.values())
        if kind == "pattern":  # theta() summing theta[N] patterns pointwise (figure 6-6)
            return any(n.kind == "theta" and isinstance(n.type, ThetaT) for n in circuit.nodes.values())
        return any(n.kind == kind for n in circuit.nodes.values()) or \
            any(m.kind == kind for m in circuit.monostables.values())
    find(cases(50), has, settings=settings(max_examples=2000, database=None, deadline=None, phases=[Phase.generate],
                                           suppress_health_check=list(HealthCheck)))
