"""One body in one world (issue 20): circuits/examples/reach.hb drives the base, the arm
and the hand through `herbertc.runtime.cosim` in tests/world_body/reach.toml -- a can on
a 28" table 29" ahead, 5 deg to the left.  The circuit turns the base once, reaches out,
grasps the can and backs away carrying it."""
from __future__ import annotations

import math
import sys
from functools import lru_cache
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/helpers.py

from helpers import CIRCUITS, compile_path  # noqa: E402

from herbertc.runtime.binding import bind, load_binding  # noqa: E402
from herbertc.runtime.cosim import Result, run  # noqa: E402
from herbertc.runtime.world_run import WorldController  # noqa: E402
from herbertc.world.body import Body  # noqa: E402
from herbertc.world.office import OfficeWorld  # noqa: E402
from herbertc.world.scenario import load_scenario  # noqa: E402
from herbertc.world.solids import INCH  # noqa: E402
from herbertc.world.striper import SWEEP_SECONDS  # noqa: E402

HERE = Path(__file__).resolve().parent
SCENARIO = HERE / "reach.toml"
TABLE_H = 28 * INCH
TOLERANCE = 0.05 * INCH  # r * dtheta vs the side view's own bookkeeping (the trace keeps 0.1 mm)


@lru_cache(maxsize=None)
def reach_run(backend: str) -> Result:
    c = compile_path(CIRCUITS / "examples" / "reach.hb")
    return run(load_scenario(SCENARIO), WorldController(c, backend, set()), duration=42.0, progress=False)


def rows(r: Result) -> list[dict]:
    return [dict(zip(r.columns, row)) for row in r.rows]


def test_turning_the_base_moves_the_can_across_the_arm_plane_by_r_dtheta(backend):
    tr = rows(reach_run(backend))
    before = tr[0]
    after = next(t for t in tr if t["time_s"] >= 1.0)  # the turn is one 0.2 s command
    dtheta = math.radians(after["heading_deg"] - before["heading_deg"])
    assert math.radians(3) < dtheta < math.radians(6)
    can = load_scenario(SCENARIO).cans[0].at
    r = math.hypot(*can)  # the robot turns on the spot about its centre, at the origin
    dw = after["near_w_m"] - before["near_w_m"]
    assert abs(dw - (-r * math.sin(dtheta))) < TOLERANCE, (dw, r * dtheta)
    assert abs(dw + r * dtheta) < TOLERANCE + r * (dtheta - math.sin(dtheta))
    assert abs(after["near_w_m"]) < 0.75 * INCH  # now inside the grab zone (figure 3-5)


def test_the_hand_closes_on_the_can_and_carries_it_off_the_table(backend):
    r = reach_run(backend)
    tr = rows(r)
    held = [t for t in tr if t["holding"] == "can"]
    assert held, "the can was never grasped"
    assert tr[-1]["holding"] == "can"
    assert min(t["hand_sep_in"] for t in held) > 2.4  # closed on a 2.6" can, not on nothing
    end = r.cans[0]
    assert end.grasped and end.upright
    assert end.z > TABLE_H + 3 * INCH           # lifted clear of the table
    start = load_scenario(SCENARIO).cans[0].at
    assert end.x < start[0] - 1.0                # and carried a metre back with the base
    # the fingertip path follows the base: the hand stays ~arm's length ahead
    assert abs(math.hypot(tr[-1]["tip_x_m"] - tr[-1]["x_m"], tr[-1]["tip_y_m"] - tr[-1]["y_m"])
               - math.hypot(held[0]["tip_x_m"], held[0]["tip_y_m"])) < 0.02


def test_the_striper_saw_the_can_on_the_table_and_no_longer_does(backend):
    tr = rows(reach_run(backend))
    assert tr[0]["can_seen"] == 1 and 70 <= tr[0]["can_x"] <= 110  # 5 deg left of centre
    late = [t for t in tr if t["time_s"] > 36.0]
    assert late and all(t["can_seen"] == 0 for t in late)


def test_the_can_report_is_sampled_once_per_sweep():
    c = compile_path(CIRCUITS / "examples" / "reach.hb")
    ctl = WorldController(c, "py", set())
    world = OfficeWorld(load_scenario(SCENARIO))
    devices = {**world.devices(), **Body(world).devices()}
    bound = bind(load_binding(), ctl.interface, devices)
    rates = {s.name: s.rate_hz for s in bound.sensors}
    assert rates["can.seen"] == pytest.approx(1 / SWEEP_SECONDS)
    assert rates["beam"] == pytest.approx(9.8) and rates["arm_x"] == pytest.approx(14.3)
    tr = rows(reach_run("py"))
    changes = [t["time_s"] for a, t in zip(tr, tr[1:]) if (a["can_seen"], a["can_x"]) != (t["can_seen"], t["can_x"])]
    sweeps = [round(t / SWEEP_SECONDS, 3) for t in changes]
    assert changes and all(abs(s - round(s)) < 0.05 for s in sweeps)


def test_navigation_builds_no_body():
    """A circuit that binds no arm, hand or can device never builds the side view or the striper."""
    world = OfficeWorld(load_scenario(SCENARIO))
    body = Body(world)
    assert not body.activate({"ir.bottom", "base.rotate", "compass"})
    assert body.hand is None and body.striper is None


def test_the_same_run_on_every_backend(backend):
    """Same scenario and seed: byte-identical trajectories (fingertips, hand, can report
    included) whichever backend runs the circuit."""
    assert reach_run(backend).csv_text() == reach_run("py").csv_text()


def test_the_trajectory_plot_draws_the_fingertip_path(tmp_path):
    from herbertc.world.plot import plot_runs
    csv = tmp_path / "reach.csv"
    reach_run("py").write_trajectory(csv)
    plot_runs(load_scenario(SCENARIO), [csv], tmp_path / "reach.png")
    assert (tmp_path / "reach.png").stat().st_size > 0


PUSH = """
circuit push
clock 20 Hz
sensor beam : bit
type Drive = enum { forward, back, hold }
type Move = enum { stop, up }
actuator translate : Drive idle hold
actuator arm : Move idle stop
module drive -> translate { when not held(1, 4 s)  output forward }
module park -> arm { when beam  output stop }
"""


def test_the_base_pushes_a_floor_can_and_everyone_sees_it_moved(backend):
    from helpers import compile_text
    c = compile_text(PUSH, "push")
    r = run(load_scenario(HERE / "push.toml"), WorldController(c, backend, set()), duration=6.0, progress=False)
    tr = rows(r)
    start = load_scenario(HERE / "push.toml").cans[0].at
    end = r.cans[0]
    robot_x = tr[-1]["x_m"]
    assert r.contacts >= 1                                   # the base ran into it ...
    assert end.x > start[0] + 0.1 and abs(end.y) < 0.05      # ... and shoved it ahead
    assert end.x - robot_x == pytest.approx(9 * INCH + 1.3 * INCH, abs=0.01)  # against the body's front
    assert end.upright and end.z == pytest.approx(0.0, abs=1e-3)
    assert tr[-1]["near_u_m"] == pytest.approx(1.3 * INCH, abs=0.01)  # the side view agrees
