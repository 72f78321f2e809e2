"""Composition (docs/language.md, "Composing a robot"): one device file every subsystem
imports, names qualified by the file that declares them, and levels added to an
imported chain (`<+`) without editing it.  Behavioural tests run on every backend."""
from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

from herbertc.cli import main
from herbertc.driver import compile_file
from herbertc.passes.context import Options
from herbertc.types import BitsT, BitT, IntT

from helpers import CIRCUITS, ROOT, c_backend_available, compile_path, run

BACKENDS = ["ref", "py", pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                                    reason=str(c_backend_available())))]
COMPOSE = ROOT / "tests" / "compose"


def random_inputs(c, n: int, seed: int) -> list[dict[str, int]]:
    """Seeded inputs for every sensor: sparse bit vectors (IR rings), bits flipping now and then."""
    rng = np.random.default_rng([seed, 10])
    names = sorted(c.sensors)
    cur = {s: 0 for s in names}
    out = []
    for _ in range(n):
        for s in names:
            t = c.sensors[s].type
            if rng.random() > 0.08:
                continue  # hold: behaviours need inputs that last a while
            if isinstance(t, BitsT):
                cur[s] = int(sum(1 << i for i in range(t.width) if rng.random() < 0.05))
            elif isinstance(t, BitT):
                cur[s] = int(rng.random() < 0.2)
            elif isinstance(t, IntT):
                cur[s] = int(rng.integers(t.lo, t.hi + 1))
        out.append(dict(cur))
    return out


def diags_of(path) -> str:
    res = compile_file(str(path), Options())
    assert res.ok, res.diags.render()
    return res.diags.render()


# ---------------------------------------------------------------- one device file
@pytest.mark.parametrize("name", ["hand", "navigation", "herbert"])
def test_subsystems_import_the_devices_and_check_clean(name):
    src = (CIRCUITS / f"{name}.hb").read_text()
    assert not re.search(r"^\s*(sensor|actuator|type) ", src, re.M)  # every device is in devices/herbert.hb
    assert diags_of(CIRCUITS / f"{name}.hb") == ""  # no W0001/W0002 for the devices it does not use


def test_unused_imported_devices_are_not_part_of_the_circuit():
    hand = compile_path(CIRCUITS / "hand.hb")
    assert sorted(hand.sensors) == ["beam", "force", "tips", "wrist"]
    assert sorted(hand.actuators) == ["hand"]
    nav = compile_path(CIRCUITS / "navigation.hb")
    assert "hand" not in nav.actuators and "beam" not in nav.sensors and "compass" not in nav.sensors


def test_the_device_file_checks_alone():
    assert diags_of(CIRCUITS / "devices" / "herbert.hb") == ""


# ---------------------------------------------------------------- namespaces
def test_names_are_qualified_only_where_two_files_declare_them():
    c = compile_path(COMPOSE / "both.hb")
    assert {"stall::twist", "swivel::twist", "trek", "backup", "watch"} <= set(c.modules)
    assert {"stall::jammed", "swivel::jammed"} <= set(c.signals)
    assert "swivel::twist.jog" in c.params and "swivel::twist.mode" in c.monostables
    alone = compile_path(COMPOSE / "stall.hb")  # alone, nothing is ambiguous: short names
    assert "twist" in alone.modules and "jammed" in alone.signals


@pytest.mark.parametrize("backend", BACKENDS)
def test_qualified_names_run_on_every_backend(backend):
    c = compile_path(COMPOSE / "both.hb")
    inputs = [{"stalled": int(t in range(5, 30)), "torque": int(t in range(10, 12) or t in range(40, 60))}
              for t in range(80)]
    r = run(c, inputs, backend)
    ref = run(c, inputs, "ref")
    assert r.rows == ref.rows
    assert r.present("swivel::twist") == list(range(11, 16)) + list(range(41, 46))  # pulse for 50 ms
    assert r.present("stall::twist") == list(range(5, 30))
    assert r.series("rotate")[11] == "right" and r.series("rotate")[20] == "hold"  # watch defers to swivel::jammed


def cli(*args) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(list(args))
    return rc, out.getvalue(), err.getvalue()


def test_command_line_names(tmp_path):
    both = str(COMPOSE / "both.hb")
    stim = tmp_path / "s.csv"
    stim.write_text("tick,stalled,torque\n" + "".join(f"{t},{int(t < 5)},{int(t < 5)}\n" for t in range(10)))
    rc, _, err = cli("simulate", both, "--stimulus", str(stim), "--kill", "twist")
    assert rc == 2 and "'twist' is ambiguous: stall::twist, swivel::twist" in err
    tr = tmp_path / "t.csv"
    rc, _, err = cli("simulate", both, "--stimulus", str(stim), "--kill", "swivel::twist",
                     "-P", "twist.jog=20ms", "--trace", str(tr))  # twist.jog: only one twist has a jog
    assert rc == 0, err
    head = tr.read_text().splitlines()[0].split(",")
    assert "swivel::twist" in head and "stall::jammed" in head
    col = head.index("swivel::twist")
    assert all(line.split(",")[col] == "" for line in tr.read_text().splitlines()[1:])  # killed
    rc, _, err = cli("simulate", both, "--stimulus", str(stim), "-P", "jammed=1")
    assert rc == 2 and "no parameter 'jammed'" in err  # a -P the circuit rejects: a usage error


# ---------------------------------------------------------------- subsumption by addition
HAND_LEVELS = {
    "top": "hand <+ lost",
    "below deposit": "hand <+ lost below deposit",
    "above grab, inhibitor": "hand <+ lost above grab as inhibitor hold 50 ms",
    "above level Cradle": "hand <+ lost above Cradle hold 30 ms",
    "below the bottom": "hand <+ lost below claw",
}
NAV_LEVELS = {
    "strategic": "rotate <+ orient above Thigmo\nrotate <+ orient2 above hug[3]\ntranslate <+ balk below Avoid",
    "inhibitor at the bottom": "rotate <+ orient below seek_left\nrotate <+ orient2 as inhibitor\n"
                               "translate <+ balk above trek as inhibitor hold 200 ms",
    "top, a chain": "rotate <+ orient > orient2\ntranslate <+ balk",
}


def upper_file(tmp_path: Path, lower: str, stmts: str) -> Path:
    c = compile_path(CIRCUITS / f"{lower}.hb")
    if lower == "hand":
        mods = "module lost -> hand { when beam and force > 30  output if force > 45 then stay else open }"
    else:
        mods = ("module orient -> rotate { when stalled or ir_top[3]  output left }\n"
                "  module orient2 -> rotate { when ir_top[5]  output right }\n"
                "  module balk -> translate { when ir_bottom[5]  output hold }")
    p = tmp_path / "upper.hb"
    p.write_text(f'circuit upper\nclock {float(c.clock_hz):g} Hz\nimport "{CIRCUITS / lower}.hb"\n'
                 f"level Added {{\n  {mods}\n}}\n{stmts}\n")
    return p


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("lower,how", [("hand", k) for k in HAND_LEVELS] + [("navigation", k) for k in NAV_LEVELS])
def test_disabling_an_added_level_restores_the_lower_file_bit_for_bit(tmp_path, backend, lower, how):
    stmts = (HAND_LEVELS if lower == "hand" else NAV_LEVELS)[how]
    low = compile_path(CIRCUITS / f"{lower}.hb")
    up = compile_path(upper_file(tmp_path, lower, stmts))
    assert "orient2" in up.modules or lower == "hand"
    inputs = random_inputs(up, 3000, 3)
    base = run(low, inputs, backend)
    off = run(up, inputs, backend, disabled={"Added"})
    on = run(up, inputs, backend)
    for col in base.cols:  # every wire of the lower circuit, tick by tick
        assert off.series(col) == base.series(col), col
    acts = sorted(low.actuators)
    acting = any(on.series(a) != base.series(a) for a in acts)
    assert acting != (how == "below the bottom")  # it acts, except under CLAW (always applicable: W0003)


def test_inserted_nodes_sit_where_the_statement_says(tmp_path):
    up = compile_path(upper_file(tmp_path, "hand", HAND_LEVELS["below deposit"]))
    n = up.nodes["hand.S_deposit"]
    assert n.port("inferior").source.id == "hand.S_lost"
    assert up.nodes["hand.S_lost"].port("inferior").source.id == "hand.S_grab"
    assert up.nodes["hand.S_lost"].origin.endswith("upper.hb") and n.origin.endswith("hand.hb")
    up = compile_path(upper_file(tmp_path, "hand", HAND_LEVELS["above grab, inhibitor"]))
    n = up.nodes["hand.I_lost"]
    assert n.kind == "inhibit" and n.hold.ticks == 5 and n.port("inferior").source.id == "hand.S_grab"
    assert up.nodes["hand.S_deposit"].port("inferior").source is n
    up = compile_path(upper_file(tmp_path, "hand", HAND_LEVELS["below the bottom"]))
    assert up.nodes["hand.S_grab"].port("inferior").source.id == "hand.S_claw"
    assert up.nodes["hand.S_claw"].port("inferior").source.module.name == "lost"


# ---------------------------------------------------------------- the whole creature
@pytest.mark.parametrize("backend", BACKENDS)
def test_robot_file_composes_hand_and_navigation(backend):
    c = compile_path(CIRCUITS / "herbert.hb")
    assert c.levels["Strategic"] == ["orient", "balk", "lost"]
    assert {"Grip", "Cradle", "Stall", "Avoid", "Thigmo"} <= set(c.levels)
    from herbertc.interface_of import interface
    from herbertc.runtime.stimulus import load_stimulus
    stim = load_stimulus(str(CIRCUITS / "stimuli" / "herbert-door.toml"), interface(c))
    inputs = [dict(i) for i in stim.ticks(stim.length)]
    r = run(c, inputs, backend)  # ref == py == c on this stimulus: test_backend_c.test_traces_identical_on_every_backend
    for m in ("orient", "balk", "lost", "tail"):
        assert r.present(m), m
    assert r.at("rotate", 400) == "left" and 400 in r.present("tail")  # TAIL's half turn
    assert r.at("rotate", 850) == "right" and r.at("translate", 850) == "hold" and r.at("hand", 850) == "close"
    assert r.at("translate", 950) == "forward" and 950 not in r.present("orient") and 950 in r.present("lost")
    # with Strategic off the hand does what hand.hb alone does (same clock, same inputs)
    hand = compile_path(CIRCUITS / "hand.hb")
    hin = [{k: v for k, v in i.items() if k in hand.sensors} for i in inputs]
    alone, off = run(hand, hin, backend), run(c, inputs, backend, disabled={"Strategic"})
    for col in alone.cols:
        assert off.series(col) == alone.series(col), col


def test_robot_file_draws(tmp_path):
    out = tmp_path / "h.dot"
    rc, _, err = cli("diagram", str(CIRCUITS / "herbert.hb"), "-o", str(out))
    assert rc == 0, err
    dot = out.read_text()
    assert "S_lost" in dot or "lost" in dot


def test_diff_reports_an_inserted_level_as_one_change(tmp_path):
    up = upper_file(tmp_path, "hand", HAND_LEVELS["below deposit"])
    rc, out, err = cli("diff", str(CIRCUITS / "hand.hb"), str(up))
    lines = [ln.strip() for ln in out.splitlines()[1:]]
    assert lines == ["~ circuit: name hand → upper",
                     "+ level Added (lost; inserted into hand (deposit > lost > grab))"], out


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_documented_example(backend, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert diags_of(COMPOSE / "homing.hb") == ""
    rc, out, _ = cli("diff", "circuits/hand.hb", "tests/compose/homing.hb")
    assert "+ level Homing (lost; inserted into hand (deposit > lost > grab))" in out
    up, low = compile_path(COMPOSE / "homing.hb"), compile_path(CIRCUITS / "hand.hb")
    inputs = random_inputs(low, 2000, 5)
    base, off = run(low, inputs, backend), run(up, inputs, backend, disabled={"Homing"})
    assert all(off.series(c) == base.series(c) for c in base.cols)
    assert run(up, inputs, backend).present("lost")


# ---------------------------------------------------------------- two imported chains
TWO_CHAINS = {
    "low_a.hb": "circuit low_a\nsensor s : bit\nactuator m : Turn idle hold\ntype Turn = enum { left, right, hold }\n"
                "module a1 -> m { when s  output left }\nmodule a2 -> m { output hold }\nm <- a1 > a2\n",
    "low_b.hb": 'circuit low_b\nimport "low_a.hb"\nsensor t : bit\n'
                "module b1 -> m { when t  output right }\nmodule b2 -> m { output hold }\nm <- b1 > b2\n",
}


def _two_chains(tmp_path, top: str) -> Path:
    for name, text in TWO_CHAINS.items():
        (tmp_path / name).write_text(text)
    p = tmp_path / "top.hb"
    p.write_text('circuit top\nimport "low_a.hb"\nimport "low_b.hb"\n' + top)
    return p


def test_two_imported_chains_for_one_actuator_are_e0402_until_the_importer_settles_them(tmp_path):
    """low_b.hb imports low_a.hb and writes its own `m <- ...`: E0402 there.  A file
    importing both and placing one chain's modules with `<+` settles it: that chain is
    not built and its modules go where the importer puts them (an unplaced one: E0403)."""
    res = compile_file(str(_two_chains(tmp_path, "")), Options())
    assert not res.ok and "E0402" in res.diags.render()
    res = compile_file(str(_two_chains(tmp_path, "m <+ b1\n")), Options())
    assert not res.ok and "E0403" in res.diags.render() and "'b2'" in res.diags.render()
    c = compile_path(_two_chains(tmp_path, "m <+ b1\nm <+ b2 below a2\n"))
    from herbertc.passes.lint import _modules_under
    assert [m.name for m in _modules_under(c.actuators["m"].driver)] == ["b1", "a1", "a2", "b2"]
