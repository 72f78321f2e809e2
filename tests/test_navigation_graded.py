"""Graded turn commands in the world (TR 1151 §6.4; docs/graded.md, "Driving the base"):
a graded dual bundle bound to base.rotate sets the turn rate D = L - R times the base's
turn speed; circuits/navigation_graded.hb runs in the world on every backend.

The comparison table of docs/graded.md (graded against switched navigation, 100 runs
each) is measured by `python -m herbertc.experiment.graded_navigation`, not here.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from helpers import compile_text
from herbertc.experiment.graded_navigation import Job, run_job, smoothness, turn_command
from herbertc.runtime.binding import Binding, BindingError, bind
from herbertc.runtime.cosim import run
from herbertc.runtime.interface import CircuitInterface, Port, PortType
from herbertc.runtime.world_run import WorldController
from herbertc.world.base import Base, BaseSpec
from herbertc.world.office import OfficeWorld
from herbertc.world.robot import HERBERT, load_robot
from herbertc.world.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
DOOR = ROOT / "world" / "scenarios" / "door.toml"


def _spin(backend: str, output: str, graded: bool, seconds: float = 3.0):
    decl = ("type Steer = graded { left, right }\nactuator steer : Steer idle 0\nmodule spin -> steer"
            if graded else "type Turn = enum { left, right, hold }\nactuator rotate : Turn idle hold\n"
                           "module spin -> rotate")
    c = compile_text(f"circuit spin\nclock 20 Hz\n{decl} {{\n  output {output}\n}}\n")
    return run(load_scenario(DOOR, 1), WorldController(c, backend, set()), duration=seconds, progress=False)


def test_a_graded_turn_sets_the_base_rate(backend):
    """left(0.5) turns the body at half the turn speed once the ramp and the backlash are
    past; right(0.25) at a quarter, clockwise."""
    speed = math.degrees(BaseSpec().turn_speed)
    for out, want in (("left(0.5)", 0.5 * speed), ("right(0.25)", -0.25 * speed), ("Steer(0.75, 0.25)", 0.5 * speed)):
        r = _spin(backend, out, graded=True)
        w = np.array(r.column("turn_dps"))[-20:]  # the last second
        assert np.allclose(w, want, atol=0.05), (out, w)
        assert set(r.column("cmd_steer")) == {f"{want / speed:+.4f}"}


def test_full_strength_is_the_switched_command(backend):
    """left(1) through the rate path is the switched `left` to the bit (the figure-6-2 limit
    in the world): the same headings every tick."""
    g, s = _spin(backend, "left(1)", graded=True), _spin(backend, "left", graded=False)
    assert g.column("heading_deg") == s.column("heading_deg")
    assert g.column("heading_deg")[-1] != g.column("heading_deg")[0]


def test_base_rate_command_through_the_latch():
    """The base takes a rate through the same one-command-a-period latch as a word."""
    b = Base(BaseSpec())
    b.command(0.0, rotate=0.5)
    b.command(0.05, rotate=-0.5)  # mid-period: applied when the period ends
    assert b.rotate.update(0.1, 0.2) == 0.5 and b.rotate.update(0.2, 0.2) == -0.5
    b.command(0.45, rotate=7.0)  # out of range: clamped to the full turn speed
    for k in range(200):
        b.step(0.45 + k * 0.005, 0.005)
    assert b.w_motor == pytest.approx(b.spec.turn_speed)


def _iface(t: PortType) -> CircuitInterface:
    return CircuitInterface("c", 20.0, (), (Port("steer", t),))


def _devices():
    return OfficeWorld(load_scenario(DOOR, 1), load_robot(HERBERT), 200.0).devices()


@pytest.mark.parametrize("ptype, device, message", [
    (PortType("graded", 16, (), frac=15), "base.rotate", "a strength without a direction"),
    (PortType("graded", 32, ("left", "right"), frac=15), "base.translate", "not a rate"),
    (PortType("graded", 32, ("left", "left2"), frac=15), "base.rotate", "does not understand"),
    (PortType("graded", 32, ("left", "ccw"), frac=15), "base.rotate", "must mean the two directions"),
])
def test_binding_a_graded_actuator_wrongly_is_a_clear_error(ptype, device, message):
    with pytest.raises(BindingError) as e:
        bind(Binding.from_mapping({}, {"steer": device}), _iface(ptype), _devices())
    assert message in str(e.value)


def test_graded_drive_decodes_the_counts():
    b = bind(Binding.from_mapping({}, {"steer": "base.rotate"}),
             _iface(PortType("graded", 10, ("right", "left"), frac=4)), _devices())
    (a,) = b.actuators
    g = a.graded
    assert g is not None and g.codes() == 1 << 10
    assert g.rate((16 << 5) | 0) == -1.0  # the first bundle is `right` here: clockwise
    assert g.rate((4 << 5) | 12) == 0.5  # D = 12/16 - 4/16
    assert g.rate((0 << 5) | 16) == 1.0


def test_smoothness_measures():
    u = np.array([0, 1, 1, -1, -1, 0, 0.5, 0.5])
    m = smoothness(u, 0.5)  # 4 s
    assert m["turn_tv_per_s"] == pytest.approx((1 + 2 + 1 + 0.5) / 4)
    assert m["reversals_per_min"] == pytest.approx(2 * 60 / 4)  # 1 -> -1, -1 -> 0.5
    assert m["turning_frac"] == pytest.approx(6 / 8)
    assert list(turn_command(["cmd_rotate"], [("left",), ("hold",), ("right",)])) == [1.0, 0.0, -1.0]
    assert list(turn_command(["cmd_steer"], [("+0.2500",), ("-1.0000",)])) == [0.25, -1.0]


def test_navigation_graded_runs_alike_on_every_backend(backend):
    """navigation_graded.hb in door.toml for 20 s: the trajectory is the Python backend's to
    the bit, the turn command takes graded values (not only -1, 0, 1), and the measures
    are taken."""
    ref_w, ref_u, _ = run_job(Job("graded", "door", 3, "py", 20.0))
    w, u, m = run_job(Job("graded", "door", 3, backend, 20.0))
    assert np.array_equal(w.heading, ref_w.heading) and np.array_equal(w.x, ref_w.x)
    assert np.array_equal(u, ref_u)
    assert set(np.round(np.abs(u), 4)) - {0.0, 1.0}, "no graded turn command in 20 s"
    assert m["turn_tv_per_s"] > 0 and "passed" in m
