"""The multiprocessor of TR 1151 §2.3 (herbertc/hardware): the partition onto boards,
the budgets, the packet protocol's timing, hardware suppressors, and the simulator's
limit case and determinism."""
from __future__ import annotations

import contextlib
import io
import json
import math
from pathlib import Path

import pytest

from herbertc.cli import main
from herbertc.hardware import partition
from herbertc.hardware.budget import budgets
from herbertc.hardware.link import LinkTiming
from herbertc.hardware.partition import BoardType, Hw, Sw
from herbertc.hardware.sim import HardwareConfig, HardwareController, Packet
from herbertc.interface_of import interface
from herbertc.runtime.backends import make_controller
from herbertc.runtime.stimulus import load_stimulus

from helpers import ROOT, c_backend_available, compile_path, compile_text


def load_stimulus_columns(c, columns):
    from herbertc.runtime.stimulus import from_columns
    return from_columns(columns, interface(c))


def cli(*args: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(args))
    return rc, out.getvalue(), err.getvalue()


# The partition's figures and the synchronous limit are pinned on a frozen copy of
# navigation.hb (tests/hardware/): the shipped one has taps that close a loop between boards
# (Avoid reads translate, which Avoid helps drive), heard one tick late on boards, so its
# limit run is not the synchronous run (docs/multiprocessor.md, "Taps across boards").  The
# firmware tests run on the shipped one too.
NAV = "tests/hardware/navigation.hb"


@pytest.fixture(scope="module")
def nav():
    return compile_path(ROOT / NAV)


# ------------------------------------------------------------------ partition
def test_navigation_is_one_board_per_level_with_hardware_suppressors_where_levels_meet(nav):
    p = partition(nav)
    assert sorted(p.boards) == ["Avoid", "Stall", "Thigmo"]
    assert p.boards["Stall"].modules == ["trek", "stuck", "twist"]
    heads = {h.node: (h.board, len(h.members), p.lines[h.inferior].name) for h in p.hardware()}
    # VEER and SHY arbitrate in Avoid's software; one hardware suppressor takes THIGMO's rotate stream
    assert heads["rotate.S_veer[15]"] == ("Avoid", 19, "rotate.S_hug[12]")
    assert heads["translate.S_seek_stop"] == ("Thigmo", 1, "trek")
    assert heads["translate.S_stuck"] == ("Stall", 1, "translate.S_retrace")
    assert len(heads) == 6
    # software nodes stay on their board: HUG's and SEEK's chain is all Thigmo
    assert isinstance(p.loc[nav.nodes["rotate.S_hug[12]"].key], Sw)
    assert isinstance(p.loc[nav.nodes["rotate.S_veer[0]"].key], Hw)
    assert p.order()[0] in ("Avoid", "Stall", "Thigmo")


def test_one_board_has_no_links_but_the_actuators(nav):
    p = partition(nav, assign={m: "all" for m in nav.modules})
    assert list(p.boards) == ["all"] and p.hardware() == []
    assert sorted(ln.name for ln in p.lines.values()) == ["rotate.S_twist", "translate.S_stuck"]


# ------------------------------------------------------------------ boards in the language
DECLARED = """
board type big6301 { ram = 512, serial_in = 4, serial_out = 4, suppressors = 3 }
board reflexes : big6301 { levels Stall, Avoid }
board wall { levels Thigmo modules trek }
"""


def declared_nav(tmp_path):
    f = tmp_path / "navigation.hb"
    text = (ROOT / NAV).read_text().replace('import "../../circuits/', f'import "{ROOT / "circuits"}/')
    f.write_text(text + DECLARED)
    return f


def test_board_declarations_place_levels_and_modules_with_their_types_limits(tmp_path):
    c = compile_path(declared_nav(tmp_path))
    p = partition(c)
    assert sorted(p.boards) == ["reflexes", "wall"]
    assert "trek" in p.boards["wall"].modules and "stuck" in p.boards["reflexes"].modules  # trek left Stall
    assert set(p.boards["reflexes"].modules) >= set(c.levels["Avoid"])
    t = p.boards["reflexes"].type
    assert (t.name, t.ram_bytes, t.serial_in, t.suppressors, t.ops_per_packet) == ("big6301", 512, 4, 3, 6000)
    assert p.boards["wall"].type == BoardType()
    b = {x.board: x for x in budgets(p)}
    assert b["reflexes"].over(p.boards["reflexes"]) == []  # its type's limits, not 6301's


def test_declared_boards_in_info_diagram_and_fmt(tmp_path, monkeypatch):
    f = declared_nav(tmp_path)
    rc, out, _ = cli("info", "--json", str(f))
    boards = {b["name"]: b for b in json.loads(out)["boards"]["boards"]}
    assert rc == 0 and boards["reflexes"]["declared"] and boards["reflexes"]["type"] == "big6301"
    rc, out, _ = cli("info", str(f))
    assert "boards (as declared; one per other level)" in out and "board reflexes     big6301:" in out
    rc, _, _ = cli("diagram", "--boards", str(f), "-o", str(tmp_path / "b.dot"))
    dot = (tmp_path / "b.dot").read_text()
    assert rc == 0 and 'label="board reflexes (big6301)"' in dot and "cluster_level:wall" in dot
    from herbertc.fmt import format_text
    assert "board reflexes : big6301 {\n  levels Stall, Avoid\n}\n" in format_text(f.read_text())


def test_budgets_report_numbers_and_warn_over_a_board_types_limits(nav):
    b = {x.board: x for x in budgets(partition(nav))}
    assert b["Avoid"].modules == 21 and b["Avoid"].suppressors == 2
    assert 0 < b["Stall"].state_bytes < b["Avoid"].state_bytes
    assert b["Stall"].ops_per_packet < b["Thigmo"].ops_per_packet < b["Avoid"].ops_per_packet
    small = partition(nav, board_type=BoardType(ram_bytes=64, ops_per_packet=1000, suppressors=2))
    over = {x.board: x.over(small.boards[x.board]) for x in budgets(small)}
    assert over["Stall"] == []
    assert f"{b['Avoid'].state_bytes} bytes of state > 64 bytes of RAM" in over["Avoid"]
    assert any("operations per packet > 1000" in s for s in over["Avoid"])


def test_check_hardware_warns_with_the_numbers(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, _, err = cli("check", "--hardware", NAV)
    assert rc == 0
    assert "warning[W0901]: board Avoid (6301) is over budget: 2 hardware suppressor nodes > 1" in err
    # like every diagnostic: the source line and a caret under the board's first module
    first = err.splitlines()[:3]
    line_no = int(first[0].split(":")[1])
    assert first[1].strip().startswith(f"{line_no} | ") and first[1].split("| ", 1)[1] == \
        (ROOT / NAV).read_text().splitlines()[line_no - 1]
    assert first[2].strip().startswith("| ") and "^" in first[2]
    rc, _, err = cli("check", NAV)
    assert "W0901" not in err


def test_minus_p_sets_a_board_types_limits(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    # the built-in 6301 (every board no declaration types): three suppressors clear every board ...
    rc, _, err = cli("check", "--hardware", "-P", "board.6301.suppressors=3", NAV)
    assert rc == 0 and cli("check", "--hardware", NAV)[2].count("W0901") == 3 and "W0901" not in err
    # ... and 60 bytes of RAM puts Avoid and Thigmo over (Stall needs fewer)
    rc, _, err = cli("check", "--hardware", "-P", "board.6301.suppressors=3", "-P", "board.6301.ram=60", NAV)
    over = [ln.split("warning[W0901]: ")[1] for ln in err.splitlines() if "W0901" in ln]
    assert [o.split(" is over")[0] for o in over] == ["board Avoid (6301)", "board Thigmo (6301)"]
    assert all(o.endswith("bytes of state > 60 bytes of RAM") for o in over)
    # a declared type's limit, over its declaration's: reflexes (big6301) now over 1 byte of RAM
    f = declared_nav(tmp_path)
    rc, _, err = cli("check", "--hardware", "-P", "board.big6301.ram=1", str(f))
    assert "board reflexes (big6301) is over budget: " in err and "bytes of state > 1 bytes of RAM" in err
    import herbertc
    c = herbertc.load(f, params={"board.big6301.ram": 1, "board.6301.ops": 7})
    t = partition(c.ir).boards["reflexes"].type
    assert (t.ram_bytes, t.serial_in) == (1, 4)  # -P over the declaration, the declaration over §2.3
    assert partition(c.ir).boards["wall"].type.ops_per_packet == 7
    assert herbertc.load(f).params == c.params  # no run-time parameter changed


@pytest.mark.parametrize("flag, message", [
    ("board.big6031.ram=1", "-P board.big6031.ram: the circuit has no board type 'big6031'\n"
                            "  help: did you mean 'big6301'?"),
    ("board.big6301.rma=1", "-P board.big6301.rma: a board type has no limit 'rma'\n  help: did you mean 'ram'?"),
    ("board.big6301.ram=0", "-P board.big6301.ram=0: a board's limit is a positive integer"),
    ("board.big6301.ram=lots", "-P board.big6301.ram=lots: a board's limit is a positive integer"),
])
def test_minus_p_on_a_board_limit_rejects_mistakes_clearly(tmp_path, flag, message):
    rc, _, err = cli("check", "--hardware", "-P", flag, str(declared_nav(tmp_path)))
    assert rc == 2 and err.startswith("error[E0601]: " + message) and "Traceback" not in err


def test_budget_warnings_of_a_circuit_given_as_text_show_its_line_and_caret():
    import herbertc
    text = (ROOT / "tests/bad/board-01-unknown-level.hb").read_text().replace("Wandr", "Wander")
    text += "board type tiny { ram = 1 }\nboard back : tiny { modules back }\n"
    problems, rendered = herbertc.api.board_warnings(herbertc.load(text))
    assert [p.code for p in problems] == ["W0901"] and problems[0].file == "<string>"
    assert rendered.startswith("<string>:10:1: warning[W0901]: board back (tiny) is over budget: ")
    assert "    10 | board back : tiny { modules back }\n       | ^" in rendered


def test_info_shows_the_partition_and_diagram_draws_boards(monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, out, _ = cli("info", NAV)
    assert rc == 0 and "board Avoid" in out and "hardware suppress rotate.S_veer[15]" in out
    rc, out, _ = cli("info", "--json", NAV)
    d = json.loads(out)["boards"]
    assert [b["name"] for b in d["boards"]] == ["Avoid", "Stall", "Thigmo"]
    assert {"name": "trek", "width": 2, "from": "Stall", "to": ["Thigmo/translate.S_seek_stop (S)"]} in d["lines"]
    rc, out, _ = cli("diagram", "--boards", NAV)
    assert rc == 0 and '"cluster_level:Thigmo"' in out and 'label="board Thigmo (6301)"' in out
    assert out.count('penwidth="3"') >= 8  # the cables between boards and to the actuators


# ------------------------------------------------------------------ protocol
def test_a_packets_duration_follows_its_ones():
    t = LinkTiming(300)
    assert t.unit_s == pytest.approx(1 / 900)
    assert t.duration(0) == pytest.approx((2 + 24 * 2) / 900)  # 55.6 ms
    assert t.duration(0xFFFFFF) == pytest.approx((2 + 24 * 4) / 900)  # 108.9 ms
    assert t.duration(0b1011) == pytest.approx((2 + 3 * 4 + 21 * 2) / 900)
    assert LinkTiming(1200).duration(5) == pytest.approx(t.duration(5) / 4)
    assert LinkTiming(math.inf).duration(0xFFFFFF) == 0


def test_a_suppressor_switching_mid_packet_drops_it(nav):
    hw = HardwareController(nav, HardwareConfig(seed=0, suppressor_s=0.1), nav.param_values)
    h = next(x for x in hw.p.hardware() if x.node == "translate.S_seek_stop")
    dom, inf = hw.tx[h.dominant], hw.tx[h.inferior]
    dom.packets = [Packet(1.00, 1.08, 1, ("seek_stop",)), Packet(2.00, 2.15, 1, ("seek_stop",))]
    inf.packets = [Packet(0.90, 0.96, 2, ("trek",)),   # whole, before the strobe: passes
                   Packet(0.95, 1.05, 2, ("trek",)),   # the dominant strobe at 1.00 cuts it: dropped
                   Packet(1.06, 1.09, 2, ("trek",)),   # inside the time constant: blocked
                   Packet(1.30, 1.38, 2, ("trek",)),   # after it (1.10): passes
                   Packet(2.05, 2.12, 2, ("trek",))]   # under a dominant packet: blocked
    got = [(q.start, q.value) for q in hw.packets(nav.nodes[h.node].key, 0.0, 3.0)]
    # the second dominant packet outlasts the 0.1 s time constant: the switch falls back mid-packet
    assert got == [(0.90, 2), (1.00, 1), (1.30, 2)]


# ------------------------------------------------------------------ the simulator
LIMIT_RUNS = [(NAV, "circuits/stimuli/navigation-space.toml", None),
              ("circuits/snail.hb", "circuits/stimuli/snail-shore.toml", None),
              ("circuits/hand.hb", "circuits/stimuli/hand-grasp.toml", None),
              ("circuits/hand.hb", "circuits/stimuli/hand-deposit.toml", None),
              ("circuits/herbert.hb", "circuits/stimuli/herbert-door.toml", 150)]


@pytest.mark.parametrize("circuit,stim,ticks", LIMIT_RUNS)
def test_no_skew_infinite_baud_is_the_synchronous_run(circuit, stim, ticks):
    c = compile_path(ROOT / circuit)
    s = load_stimulus(str(ROOT / stim), interface(c))
    ref = make_controller(c, "ref", c.param_values)
    tick = 1 / float(c.clock_hz)
    hw = HardwareController(c, HardwareConfig(skew=0, phase=False, baud=math.inf, suppressor_s=tick / 2),
                            c.param_values)
    n = ticks or s.length
    for i, inp in enumerate(s.ticks(n)):
        assert hw.step(inp) == ref.step(inp), f"tick {i}"


def test_the_shipped_navigations_limit_run_departs_first_where_a_board_hears_its_own_chain():
    """The shipped navigation.hb's PERSIST reads `rotate`, whose chain its own board Avoid
    feeds: Avoid hears this tick's command only after it has sent its part of it, so in the
    limit the first wire to differ from the synchronous run is a tap reader's, at tick 61
    (docs/multiprocessor.md, "Taps that close a loop"); every module and monostable agrees before."""
    c = compile_path(ROOT / "circuits/navigation.hb")
    s = load_stimulus(str(ROOT / "circuits/stimuli/navigation-space.toml"), interface(c))
    ref = make_controller(c, "ref", c.param_values)
    hw = HardwareController(c, HardwareConfig(skew=0, phase=False, baud=math.inf, suppressor_s=0.025), c.param_values)
    at = {col.name: i for i, col in enumerate(hw.columns)}
    wires = [(i, col.name) for i, col in enumerate(ref.columns) if col.group in ("module", "mono")]
    first = None
    for t, inp in enumerate(s.ticks(70)):
        ref.step(inp), hw.step(inp)
        a, b = ref.probe(), hw.probe()
        differ = [name for i, name in wires if (a[i] or 0) != (b[at[name]] or 0)]
        if differ:
            first = (t, differ)
            break
    assert first == (61, ["persist_right.mode"])
    assert c.graph.has_edge(c.actuators["rotate"].key, c.monostables["persist_right.mode"].key)  # a tap
    assert partition(c).board_of_module("persist_right") == "Avoid"
    assert any(h.board == "Avoid" and c.nodes[h.node].target == "rotate" for h in partition(c).hardware())


def test_skew_and_slow_links_change_the_run(nav):
    s = load_stimulus(str(ROOT / "circuits/stimuli/navigation-space.toml"), interface(nav))
    ref = make_controller(nav, "ref", nav.param_values)
    hw = HardwareController(nav, HardwareConfig(seed=3), nav.param_values)
    differ = sum(hw.step(inp) != ref.step(inp) for inp in s.ticks(s.length))
    assert differ > 0
    assert all(abs(c.skew) <= 0.2 for c in hw.clocks.values())
    assert len({round(c.period, 9) for c in hw.clocks.values()}) == 3


def test_same_seed_same_bytes_and_packet_arrivals_in_the_trace(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    args = ["simulate", NAV, "--stimulus", "circuits/stimuli/navigation-space.toml",
            "--hardware", "--ticks", "200"]
    for name, extra in (("a", []), ("b", []), ("c", ["--seed", "7"])):
        rc, out, err = cli(*args, *extra, "--trace", str(tmp_path / f"{name}.csv"), "--vcd", str(tmp_path / f"{name}.vcd"))
        assert rc == 0, err
    a = (tmp_path / "a.csv").read_bytes()
    assert a == (tmp_path / "b.csv").read_bytes()
    assert (tmp_path / "a.vcd").read_bytes() == (tmp_path / "b.vcd").read_bytes()
    assert a != (tmp_path / "c.csv").read_bytes()
    header = a.decode().splitlines()[0].split(",")
    col = header.index("link:trek")
    cells = [r.split(",")[col] for r in a.decode().splitlines()[1:]]
    assert "forward" in cells and "" in cells  # packets arrive on some ticks only
    assert b"link:trek" in (tmp_path / "a.vcd").read_bytes()


def test_a_world_run_on_hardware_is_deterministic(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    for name in ("a", "b"):
        rc, out, err = cli("simulate", NAV, "--world", "world/scenarios/door.toml", "--hardware",
                           "--seconds", "4", "--trajectory", str(tmp_path / f"{name}.csv"))
        assert rc == 0, err
        assert "on hardware (seed" in out
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()


def test_a_shut_down_board_sends_nothing_but_its_suppressor_passes_the_rest(nav):
    s = load_stimulus(str(ROOT / "circuits/stimuli/navigation-space.toml"), interface(nav))
    hw = HardwareController(nav, HardwareConfig(seed=1), nav.param_values, disabled={"Thigmo"})
    for inp in s.ticks(100):
        hw.step(inp)
    p = hw.p
    thigmo_lines = [k for k, ln in p.lines.items() if ln.src == Sw("Thigmo")]
    assert thigmo_lines and all(not hw.tx[k].packets for k in thigmo_lines)
    assert hw.packets(nav.nodes["translate.S_seek_stop"].key, 0, 100)  # TREK's packets through Thigmo's suppressor


@pytest.mark.parametrize("argv,msg", [
    (["--hardware", "--skew", "150"], "give a clock skew from 0 to below 100"),
    (["--baud", "1200"], "--skew, --baud and --no-phase need --hardware"),
])
def test_bad_hardware_flags_are_usage_errors(argv, msg, monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, _, err = cli("simulate", "circuits/snail.hb", "--stimulus", "circuits/stimuli/snail-shore.toml", *argv)
    assert rc == 2 and msg in err and "Traceback" not in err


@pytest.mark.parametrize("name", ["navigation", pytest.param("herbert", marks=pytest.mark.xfail(
    strict=False, reason="graphviz 2.43 cannot lay out the whole of herbert.hb (trouble in init_rank)"))])
def test_docs_board_diagrams_are_current(name):
    """docs/diagrams/NAME-boards.svg (docs/multiprocessor.md); regenerate with
    HERBERTC_REGEN=1 pytest tests/test_hardware.py."""
    import os
    import shutil
    from herbertc.diagram import render
    from herbertc.hardware.report import board_dot
    from test_diagram import svg_content
    if shutil.which("dot") is None:
        pytest.skip("graphviz's dot is not installed")
    svg = ROOT / "docs" / "diagrams" / f"{name}-boards.svg"
    data = render(board_dot(compile_path(ROOT / "circuits" / f"{name}.hb")), "svg")
    if os.environ.get("HERBERTC_REGEN"):
        svg.write_bytes(data)
    assert svg_content(svg.read_bytes()) == svg_content(data), \
        f"{svg.name} is stale: HERBERTC_REGEN=1 pytest tests/test_hardware.py"


# ------------------------------------------------------------------ per-board firmware
needs_cc = pytest.mark.skipif(c_backend_available() is not None, reason=str(c_backend_available()))
HARNESS_RUNS = [(c, s, None) for c, s, _ in LIMIT_RUNS if "herbert.hb" not in c] + [
    ("circuits/navigation.hb", "circuits/stimuli/navigation-space.toml", None),  # the shipped one: taps
    ("circuits/hand.hb", "circuits/stimuli/hand-crush.csv", None),
    ("circuits/snail.hb", "circuits/stimuli/snail-shore.csv", None),
    # 1.2 s of TAIL turning the robot round (100 Hz, 8 boards): the reference boards take
    # about a second of wall time per 2 ticks here; 200 ticks measured identical too
    ("circuits/herbert.hb", "circuits/stimuli/herbert-door.toml", 120)]
SHIPPED = sorted(f"circuits/{p.name}" for p in (ROOT / "circuits").glob("*.hb"))


# Every shipped circuit without a stimulus of its own runs a seeded random one
# (strategies.synthetic_changes, extremes favoured), on both harnesses.  vision.hb (the
# striper's image agents) and herbert.hb's host harness are --long: minutes on the
# reference boards.
SYNTHETIC_TICKS = 300


def _synthetic(circuit: str) -> bool:
    return not any(s.name.startswith(Path(circuit).stem + "-") for s in (ROOT / "circuits" / "stimuli").iterdir())


SYNTHETIC_RUNS = [pytest.param(c, marks=pytest.mark.long) if c == "circuits/vision.hb" else c
                  for c in SHIPPED if _synthetic(c)]


def test_the_harness_runs_cover_every_shipped_circuit_and_stimulus():
    """Done-when of #21: the boards' C matches `simulate --hardware` on every shipped
    circuit and stimulus; a new stimulus under circuits/stimuli/ must join HARNESS_RUNS,
    and a circuit with none runs a synthetic one (SYNTHETIC_RUNS)."""
    stimuli = sorted(f"circuits/stimuli/{p.name}" for p in (ROOT / "circuits" / "stimuli").iterdir()
                     if p.suffix in (".toml", ".csv"))
    assert sorted(s for c, s, _ in HARNESS_RUNS if c != NAV) == stimuli
    assert {c for c, _, _ in HARNESS_RUNS} - {NAV} <= set(SHIPPED)
    synthetic = {getattr(c, "values", (c,))[0] for c in SYNTHETIC_RUNS}
    assert synthetic | {c for c, _, _ in HARNESS_RUNS} >= set(SHIPPED) and synthetic


def _synthetic_ticks(c) -> list[dict[str, int]]:
    from helpers import piecewise
    from strategies import synthetic_changes
    return piecewise(SYNTHETIC_TICKS, dict(synthetic_changes(c, SYNTHETIC_TICKS)))


@needs_cc
@pytest.mark.parametrize("circuit", SYNTHETIC_RUNS)
def test_the_firmware_harness_matches_simulate_hardware_on_a_synthetic_stimulus(circuit):
    c = compile_path(ROOT / circuit)
    cfg = HardwareConfig(seed=11)
    ref = HardwareController(c, cfg, c.param_values)
    fw = HardwareController(c, cfg, c.param_values, engine="c")
    for i, inp in enumerate(_synthetic_ticks(c)):
        assert fw.step(inp) == ref.step(inp), f"tick {i}"
        assert fw.probe() == ref.probe(), f"tick {i}"


@needs_cc
@pytest.mark.parametrize("circuit", SYNTHETIC_RUNS)
def test_the_c_host_harness_matches_simulate_hardware_on_a_synthetic_stimulus(circuit, tmp_path):
    c = compile_path(ROOT / circuit)
    cfg = HardwareConfig(seed=7, skew=0.1, baud=1200.0)
    inputs = _synthetic_ticks(c)
    _compare_host(c, cfg, inputs, run_c_host(c, cfg, inputs, tmp_path))


@needs_cc
@pytest.mark.parametrize("circuit", [NAV, *[pytest.param(c, marks=pytest.mark.long) if c == "circuits/vision.hb" else c
                                             for c in SHIPPED]])
def test_per_board_c_is_freestanding_and_builds_with_werror(circuit, tmp_path, monkeypatch):
    import subprocess
    from herbertc.backend_c.build import find_compiler
    monkeypatch.chdir(ROOT)
    rc, out, err = cli("compile", circuit, "--backend", "c", "--per-board", "-o", str(tmp_path))
    assert rc == 0, err
    manifest = json.loads((tmp_path / "boards.json").read_text())
    units = sorted(u for u in tmp_path.glob("*.c") if u.name != "hb_host.c")
    assert len(units) == len(manifest["boards"]) + 2  # one per board, the motor controllers', hb_serial.c
    for unit in units:
        text = unit.read_text()
        for banned in ("malloc", "printf", "<stdio.h>", "<stdlib.h>"):
            assert banned not in text, (unit.name, banned)
        r = subprocess.run([find_compiler(), "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic",
                            "-ffreestanding", "-c", str(unit), "-o", str(tmp_path / (unit.stem + ".o"))],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    # the host harness is a host program (stdio, libm), built and linked with the boards
    r = subprocess.run([find_compiler(), "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic",
                        "-o", str(tmp_path / "host"), *map(str, tmp_path.glob("*.c")), "-lm"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


@needs_cc
@pytest.mark.parametrize("circuit,stim,ticks", HARNESS_RUNS)
def test_the_firmware_harness_is_bit_identical_to_simulate_hardware(circuit, stim, ticks):
    c = compile_path(ROOT / circuit)
    s = load_stimulus(str(ROOT / stim), interface(c))
    cfg = HardwareConfig(seed=11)
    ref = HardwareController(c, cfg, c.param_values)
    fw = HardwareController(c, cfg, c.param_values, engine="c")
    for i, inp in enumerate(s.ticks(ticks or s.length)):
        assert fw.step(inp) == ref.step(inp), f"tick {i}"
        assert fw.probe() == ref.probe(), f"tick {i}"


def run_c_host(c, cfg: HardwareConfig, ticks: list, tmp_path) -> list[str]:
    """Write the boards' C and hb_host.c for `cfg`, build them, feed `ticks` (sensor dicts)."""
    import subprocess
    from herbertc.backend_c.build import find_compiler
    from herbertc.hardware.per_board import write_per_board
    from herbertc.runtime.stimulus import fields_of
    write_per_board(c, tmp_path, cfg)
    host = tmp_path / "host"
    subprocess.run([find_compiler(), "-std=c99", "-O2", "-Wall", "-Werror", "-o", str(host),
                    *map(str, sorted(tmp_path.glob("*.c"))), "-lm"], check=True)
    fields = list(fields_of(interface(c)))
    rows = "".join(" ".join(str(int(t.get(f, 0))) for f in fields) + "\n" for t in ticks)
    return subprocess.run([str(host)], input=rows, capture_output=True, text=True, check=True).stdout.splitlines()


HOST_RUNS = [(c, s, n, HardwareConfig(seed=11)) for c, s, n in HARNESS_RUNS if "herbert.hb" not in c] + [
    ("circuits/hand.hb", "circuits/stimuli/hand-deposit.toml", None,
     HardwareConfig(seed=3, skew=0.0, phase=False, baud=math.inf)),  # the limit
    ("circuits/navigation.hb", "circuits/stimuli/navigation-space.toml", None, HardwareConfig(seed=5, skew=0.1, baud=1200.0)),
    # herbert.hb's reference boards take about a second of wall time per two ticks
    pytest.param("circuits/herbert.hb", "circuits/stimuli/herbert-door.toml", 120, HardwareConfig(seed=11),
                 marks=pytest.mark.long)]


@needs_cc
@pytest.mark.parametrize("circuit,stim,ticks,cfg", HOST_RUNS)
def test_the_c_host_harness_is_bit_identical_to_simulate_hardware(circuit, stim, ticks, cfg, tmp_path):
    """hb_host.c (the boards' C linked with a C event loop) prints, per tick, the actuators'
    commands and every line's arrival: the same as simulate --hardware for the same config."""
    c = compile_path(ROOT / circuit)
    s = load_stimulus(str(ROOT / stim), interface(c))
    inputs = list(s.ticks(ticks or s.length))
    _compare_host(c, cfg, inputs, run_c_host(c, cfg, inputs, tmp_path))


def _compare_host(c, cfg: HardwareConfig, inputs: list, got: list[str]) -> None:
    hw = HardwareController(c, cfg, c.param_values)
    lines = sorted(hw.p.lines.values(), key=lambda ln: ln.name)
    acts = [a.name for a in c.actuators.values() if a.driver is not None or a.wire_drivers]
    assert len(got) == len(inputs)
    arrived = 0
    for i, inp in enumerate(inputs):
        cmd, arr = hw.step(inp), hw.arrivals()
        arrived += sum(v is not None for v in arr.values())
        want = " ".join(str(cmd[a]) for a in acts) + " |" + "".join(
            " -" if arr[ln.key] is None else f" {arr[ln.key]}" for ln in lines)
        assert got[i] == want, f"tick {i}"
    assert arrived > 0  # packets did cross


@needs_cc
def test_the_c_host_harness_rejects_a_short_row(tmp_path):
    import subprocess
    c = compile_text(TAPPED)
    run_c_host(c, HardwareConfig(), [], tmp_path)
    r = subprocess.run([str(tmp_path / "host")], input="1\n\n", capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr == ("<stdin>:2: error: expected 1 integers (the sensor fields, "
                                              "`--fields`), found 0\n")
    r = subprocess.run([str(tmp_path / "host"), "--fields"], capture_output=True, text=True)
    assert r.stdout == "go | drive lamp | forward shine\n"


@needs_cc
def test_hb_serial_round_trips_and_drops_truncated_packets(tmp_path):
    import ctypes
    import subprocess
    from herbertc.backend_c.build import find_compiler
    from herbertc.hardware.firmware import serial_source
    h, src = serial_source()
    (tmp_path / "hb_serial.h").write_text(h)
    (tmp_path / "hb_serial.c").write_text(src)
    lib = tmp_path / "libhbs.so"
    subprocess.run([find_compiler(), "-std=c99", "-Wall", "-Werror", "-fPIC", "-shared", str(tmp_path / "hb_serial.c"),
                    "-o", str(lib)], check=True)
    so = ctypes.CDLL(str(lib))
    pulses = (ctypes.c_uint8 * 24)()
    for value in (0, 1, 0b1011, 0xABCDE, 0xFFFFFF):
        units = so.hb_serial_encode(ctypes.c_uint32(value), pulses)
        assert units == LinkTiming().units(value)
        out = ctypes.c_uint32()
        assert so.hb_serial_decode(pulses, ctypes.c_uint8(24), ctypes.byref(out)) == 1 and out.value == value
        assert so.hb_serial_decode(pulses, ctypes.c_uint8(17), ctypes.byref(out)) == 0  # truncated


def test_html_replay_of_a_hardware_stimulus_run(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, out, err = cli("simulate", "circuits/snail.hb", "--stimulus", "circuits/stimuli/snail-shore.toml", "--hardware",
                       "--html", str(tmp_path / "run.html"))
    assert rc == 0, err
    assert (tmp_path / "run.html").stat().st_size > 0


def test_hardware_experiments_run_through_the_runner_and_fill_the_table(tmp_path, monkeypatch):
    from herbertc.experiment import registry
    from herbertc.experiment.hardware import asynchrony_tables
    monkeypatch.chdir(tmp_path)
    names = registry.names()
    assert {f"{b}-hw-s{s}-b{r}" for b in ("course", "door") for s in (0, 10, 20) for r in (300, 1200)} <= set(names)
    store = str(tmp_path / "t.sqlite")
    rc, out, err = cli("experiment", "run", "door-hw-s20-b300", "--trials", "2", "--seconds", "3", "--store", store,
                       "--workers", "1", "--no-files", "--quiet")
    assert rc == 0, err
    table = asynchrony_tables(store)
    door = next(line for line in table.splitlines() if line.startswith("| door |"))
    assert door.split(" | ")[1:5] == ["–", "–", "–", door.split(" | ")[4]] and "/2 (" in door.split(" | ")[4]


# ------------------------------------------------------------------ taps across boards
TAPPED = """circuit tapped
clock 10 Hz
sensor go : bit
type Drive = enum { stop, fwd }
actuator drive : Drive idle stop expire 200 ms
actuator lamp : bit idle 0
level Motion { module forward -> drive { when go output fwd } }
level Watch { module shine -> lamp { when held(drive == fwd, 300 ms) output 1 } }
"""
TAPPED_GO = [0] * 3 + [1] * 8 + [0] * 4 + [1] * 2 + [0] * 3


def test_a_tap_across_boards_is_a_serial_line_into_the_reading_board():
    """Watch reads drive's command: it listens on the cable into drive's motor controller."""
    c = compile_text(TAPPED)
    p = partition(c)
    [line] = p.boards["Watch"].inputs
    assert line.name == "forward" and Sw("Watch") in line.dests and p.order() == ["Motion", "Watch"]
    nav = partition(compile_path(ROOT / "circuits/navigation.hb"))  # PERSIST and UNWEDGE (Avoid) read translate
    assert {"translate.S_stuck", "rotate.S_twist_more"} <= {ln.name for ln in nav.boards["Avoid"].inputs}


@pytest.mark.parametrize("engine", ["ref", pytest.param("c", marks=needs_cc)])
def test_a_tap_from_an_earlier_board_is_heard_the_same_tick_in_the_limit(engine):
    """No skew, infinite baud: Watch ticks after Motion, so it hears this tick's command
    (reading the motor controller's last command instead would light the lamp a tick late)."""
    c = compile_text(TAPPED)
    s = load_stimulus_columns(c, {"go": TAPPED_GO})
    ref = make_controller(c, "ref", c.param_values)
    hw = HardwareController(c, HardwareConfig(skew=0, phase=False, baud=math.inf, suppressor_s=0.05),
                            c.param_values, engine=engine)
    got = [(ref.step(inp), hw.step(inp)) for inp in s.ticks(len(TAPPED_GO))]
    assert [a for a, _ in got] == [b for _, b in got]
    assert [a["lamp"] for a, _ in got].index(1) == 5  # fwd from tick 3, held 300 ms


@pytest.mark.parametrize("circuit", ["circuits/navigation.hb", "circuits/herbert.hb"])
def test_per_board_c_carries_the_shipped_circuits_taps(circuit, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    rc, _, err = cli("compile", circuit, "--backend", "c", "--per-board", "-o", str(tmp_path))
    assert rc == 0, err
    avoid = json.loads((tmp_path / "boards.json").read_text())["boards"]["Avoid"]
    head = compile_path(ROOT / circuit).actuators["translate"].driver.id  # the cable into translate's motor
    assert head in [r["line"] for r in avoid["receivers"]]


# ------------------------------------------------------------------ node taps across boards
NODE_TAPPED = """circuit ntap
clock 10 Hz
sensor a : bit
sensor b : bit
type Dir = enum { stay, left, right }
actuator rotate : Dir idle stay
actuator seen : Dir idle stay
level Low {
  module low -> rotate { when b output left }
  module flip -> rotate { when a  output right }
}
rotate <- flip > low hold 300 ms
level Watch { module mirror -> seen { output rotate@flip } }
"""
NODE_TAP_A = [0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0]
NODE_TAP_B = [1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 1, 0]


def test_a_node_tap_across_boards_is_the_nodes_cable_and_the_limit_is_the_synchronous_run():
    """Watch's mirror reads rotate@flip, computed in Low's software: Watch listens on that
    node's cable, so on boards with no skew and infinite baud it reads what it reads on one tick."""
    c = compile_text(NODE_TAPPED)
    p = partition(c)
    line = p.lines[c.nodes["rotate.S_flip"].key]
    assert line.src == Sw("Low") and Sw("Watch") in line.dests and p.order() == ["Low", "Watch"]
    s = load_stimulus_columns(c, {"a": NODE_TAP_A, "b": NODE_TAP_B})
    ref = make_controller(c, "ref", c.param_values)
    hw = HardwareController(c, HardwareConfig(skew=0, phase=False, baud=math.inf, suppressor_s=0.05), c.param_values)
    got = [(ref.step(inp), hw.step(inp)) for inp in s.ticks(len(NODE_TAP_A))]
    assert [a for a, _ in got] == [b for _, b in got]
    seen = [a["seen"] for a, _ in got]
    assert {1, 2} <= set(seen)  # it saw both winners (left, right)
    # on slow links it hears the node's packets later, not never
    slow = HardwareController(c, HardwareConfig(seed=1, baud=300.0), c.param_values)
    late = [slow.step(inp)["seen"] for inp in s.ticks(len(NODE_TAP_A))]
    assert late != seen and set(late) - {0}


def test_a_node_tap_the_boards_cannot_carry_is_an_error_at_the_tap(tmp_path, monkeypatch):
    # t1's node is inside Top's hardware suppressor (t2 > t1 over Low's low): it has no cable
    src = NODE_TAPPED.replace("rotate <- flip > low hold 300 ms", "rotate <- t2 > t1 > flip > low") \
        .replace("level Watch", "level Top {\n  module t1 -> rotate { when a output right }\n"
                 "  module t2 -> rotate { when b output stay }\n}\nlevel Watch") \
        .replace("rotate@flip", "rotate@t1")
    f = tmp_path / "ntap.hb"
    f.write_text(src)
    stim = tmp_path / "s.csv"
    stim.write_text("tick,a,b\n0,1,0\n1,0,1\n")
    rc, _, err = cli("simulate", str(f), "--stimulus", str(stim), "--hardware")
    line_no = src.splitlines().index("level Watch { module mirror -> seen { output rotate@t1 } }") + 1
    assert rc != 0 and "Traceback" not in err
    assert err.startswith(f"{f}:{line_no}:46: error: board Watch: mirror reads rotate@t1 (node rotate.S_t1): "
                          "rotate.S_t1 is inside the hardware suppressor of board Top"), err
    assert f"{line_no:>6} | level Watch {{ module mirror -> seen {{ output rotate@t1 }} }}" in err and "^" in err
    assert "  help: tap the hardware node's output (rotate@t2)" in err
    # per-board firmware refuses every node tap, at the tap, with what to do instead
    f.write_text(NODE_TAPPED)
    rc, _, err = cli("compile", str(f), "--backend", "c", "--per-board", "-o", str(tmp_path / "fw"))
    assert rc != 0 and err.startswith(f"{f}:13:46: error: board Watch: mirror reads rotate@flip ") and "per-board firmware" in err
    assert "help: compile the whole circuit" in err
