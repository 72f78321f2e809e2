"""The co-simulation loop, exercised with hand-written Python controllers."""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from herbertc.runtime.binding import Binding, BindingError
from herbertc.runtime.cosim import COLUMNS, run
from herbertc.runtime.interface import CircuitInterface, Port, PortType
from herbertc.runtime.wander import INTERFACE, Wander
from herbertc.world.scenario import load_scenario

from world_probes import scenario

COURSE = Path(__file__).resolve().parents[2] / "world" / "scenarios" / "course.toml"
FACING_WALL = scenario('''
[[walls]]
from = ["2 m", "-3 m"]
to = ["2 m", "3 m"]
''')


def test_same_seed_same_bytes_different_seed_different(tmp_path):
    a, b, c = (tmp_path / f"{n}.csv" for n in "abc")
    run(COURSE, Wander(), duration=40).write_trajectory(a)
    run(COURSE, Wander(), duration=40).write_trajectory(b)
    run(COURSE, Wander(), duration=40, seed=2).write_trajectory(c)
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()


def test_trajectory_columns_come_first_in_the_fixed_order():
    r = run(FACING_WALL, Wander(), duration=1)
    head = r.csv_text().splitlines()[0].split(",")
    assert tuple(head[:6]) == COLUMNS == ("time_s", "x_m", "y_m", "heading_deg", "stalled", "contacts")
    assert "driver_translate" in head and "ir_bottom" in head
    first = r.csv_text().splitlines()[1].split(",")
    assert first[0] == "0.0000" and first[1] == "0.0000"


def test_drive_until_the_bottom_ring_sees_the_wall_then_turn():
    r = run(FACING_WALL, Wander(), duration=20)
    xs, heads = r.column("x_m"), r.column("heading_deg")
    drivers = r.column("driver_translate")
    assert r.contacts == 0
    assert max(xs) > 0.9  # it drove most of the way ...
    assert max(xs) < 2.0 - 0.05 - 0.2286  # ... and stopped short of the wall
    first_block = drivers.index("BLOCK")
    assert xs[first_block] > 0.9 and max(abs(((h + 180) % 360) - 180) for h in heads) > 20  # then turned


class Recorder:
    """Spins in place at 20 Hz and records what it is given."""

    def __init__(self, rate_hz: float) -> None:
        self.interface = CircuitInterface(
            "recorder", 20.0, sensors=(Port("heading", PortType("uint", 8), rate_hz=rate_hz),
                                       Port("stalled", PortType("bit"))),
            actuators=INTERFACE.actuators)
        self.seen: list[int] = []

    def reset(self) -> None:
        self.seen.clear()

    def step(self, inputs):
        self.seen.append(inputs["heading"])
        return {"translate": 2, "rotate": 0}


def test_each_sensor_is_sampled_at_its_own_rate_and_held():
    rec = Recorder(rate_hz=2.0)
    b = Binding.from_mapping({"heading": "compass", "stalled": "base.stalled"},
                             {"translate": "base.translate", "rotate": "base.rotate"})
    r = run(FACING_WALL, rec, b, duration=5)
    times = r.column("time_s")
    assert math.isclose(times[1] - times[0], 0.05)  # the controller's 20 Hz clock
    changes = [times[i] for i in range(1, len(rec.seen)) if rec.seen[i] != rec.seen[i - 1]]
    assert len(changes) >= 6  # the robot is turning, so each new sample differs
    assert all(abs(t / 0.5 - round(t / 0.5)) < 1e-6 for t in changes)  # only at the 2 Hz samples


def test_on_tick_sees_inputs_commands_and_drivers():
    ticks = []
    run(FACING_WALL, Wander(), duration=2, on_tick=ticks.append)
    assert len(ticks) == 21
    assert ticks[0].commands == {"translate": "forward", "rotate": "hold"}
    assert ticks[0].drivers == {"translate": "TREK", "rotate": "LIMP"}
    assert set(ticks[0].inputs) == {"ir_bottom", "ir_top", "stalled"}


def test_a_bad_command_code_is_an_error():
    class Bad(Wander):
        def step(self, inputs):
            return {"translate": 7, "rotate": 2}
    with pytest.raises(BindingError, match="code 7 to actuator 'translate'"):
        run(FACING_WALL, Bad(), duration=1)


def test_collisions_are_counted_in_the_trajectory():
    class Ram(Wander):  # ignores its sensors
        def step(self, inputs):
            return {"translate": 0, "rotate": 2}
    r = run(FACING_WALL, Ram(), duration=12)
    contacts, stalled = r.column("contacts"), r.column("stalled")
    assert r.contacts >= 1 and contacts[-1] == r.contacts
    assert 1 in stalled


def test_no_progress_bar_when_stderr_is_not_a_terminal(capsys):
    run(FACING_WALL, Wander(), duration=6)
    assert capsys.readouterr().err == ""


def test_byte_identical_across_processes(tmp_path):
    """No hidden state (hash seeds, global RNG, object ids) leaks into a run."""
    import subprocess
    import sys
    code = ("import sys; from herbertc.runtime.cosim import run; from herbertc.runtime.wander import Wander; "
            f"run({str(COURSE)!r}, Wander(), duration=15).write_trajectory(sys.argv[1])")
    out = tmp_path / "child.csv"
    subprocess.run([sys.executable, "-c", code, str(out)], check=True, env={"PYTHONHASHSEED": "123", "PATH": ""})
    here = tmp_path / "here.csv"
    run(COURSE, Wander(), duration=15).write_trajectory(here)
    assert out.read_bytes() == here.read_bytes()


class Scripted:
    """Fixed commands, records the bottom ring."""

    interface = INTERFACE

    def __init__(self, translate: int, rotate: int) -> None:
        self.cmd = {"translate": translate, "rotate": rotate}
        self.bottom: list[int] = []

    def reset(self) -> None:
        self.bottom.clear()

    def step(self, inputs):
        self.bottom.append(inputs["ir_bottom"])
        return dict(self.cmd)


def test_the_26_inch_door_lets_the_18_inch_robot_through():
    def through(x_ft: float):
        sc = scenario('[[walls]]\nname = "w"\nfrom = ["0 ft", "8 ft"]\nto = ["14 ft", "8 ft"]\n'
                      '[[doors]]\nwall = "w"\nat = "7 ft"\nwidth = "26 in"\nside = "left"\nswing = "90 deg"\n',
                      start=f'{{ x = "{x_ft} ft", y = "5 ft", heading = "90 deg" }}')
        return run(sc, Scripted(0, 2), duration=20)
    r = through(7.0)
    assert r.contacts == 0
    assert max(r.column("y_m")) > 8 * 0.3048 + 0.5  # through and out the other side
    assert through(7.0 + 8 / 12).contacts >= 1  # 8" off centre it hits the jamb: 4" of clearance a side


def test_people_walking_past_are_seen_and_move_on():
    sc = scenario('[[people]]\npath = [["-3 m", "0.5 m"], ["3 m", "0.5 m"]]\nspeed = "1 m/s"\n')
    ctl = Scripted(2, 2)  # stand still and watch
    r = run(sc, ctl, duration=6)
    seen = [t for t, bits in zip(r.column("time_s"), ctl.bottom) if bits]
    assert seen and 1.5 < seen[0] < 3.0 and seen[-1] < 4.5  # legs pass within 1 ft around t = 3 s
    assert r.contacts == 0
