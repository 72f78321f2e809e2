"""The base against §3.6 and §5.2: independent resources, inertia, stiction/backlash, stalls."""
from __future__ import annotations

import math

from herbertc.world.office import OfficeWorld
from herbertc.world.robot import load_robot

from world_probes import scenario

ROBOT = load_robot()
OPEN = scenario("")
WALL_AHEAD = scenario('''
[[walls]]
from = ["1 m", "-2 m"]
to = ["1 m", "2 m"]
''')


def run(world: OfficeWorld, seconds: float, translate: str = "hold", rotate: str = "hold",
        tick_hz: float = 10.0) -> None:
    """Issue the same commands every controller tick for `seconds`."""
    dev = world.devices()
    per_tick = int(round(1 / (tick_hz * world.dt)))
    for _ in range(int(round(seconds * tick_hz))):
        dev["base.translate"].apply(translate)
        dev["base.rotate"].apply(rotate)
        for _ in range(per_tick):
            world.step()


def test_translation_is_acceleration_limited():
    w = OfficeWorld(OPEN, ROBOT)
    run(w, 0.3, "forward")
    x1 = w.pose[0]
    run(w, 2.0, "forward")
    v_cruise = (w.pose[0] - x1) / 2.0
    spec = ROBOT.base
    # after 0.3 s at 0.4 m/s^2 from rest: travelled ~ a t^2 / 2 = 18 mm, not v t = 60 mm
    assert 0.014 < x1 < 0.024, x1
    assert abs(v_cruise - spec.forward_speed) < 0.02 * spec.forward_speed + 0.01


def test_translation_and_rotation_are_independent():
    w = OfficeWorld(OPEN, ROBOT)
    run(w, 3.0, "forward", "left")
    x, y, h = w.pose
    assert math.hypot(x, y) > 0.4 and math.degrees(h) > 50  # it drove an arc
    w2 = OfficeWorld(OPEN, ROBOT)
    run(w2, 3.0, "hold", "left")
    assert math.hypot(*w2.pose[:2]) < 1e-3 and abs(w2.pose[2] - h) < math.radians(1)  # turned in place


def test_minimum_turn_is_about_5_degrees():
    """One controller tick of `right` (0.1 s) -- the shortest command a circuit can give."""
    w = OfficeWorld(OPEN, ROBOT)
    run(w, 0.1, rotate="right")
    run(w, 1.5)
    turn = -math.degrees(w.pose[2])
    assert 3.0 < turn < 6.0, turn
    # a pulse shorter than the base's command period is stretched to it: 1 and 2 ticks turn alike
    w2 = OfficeWorld(OPEN, ROBOT)
    run(w2, 0.2, rotate="right")
    run(w2, 1.5)
    assert abs(-math.degrees(w2.pose[2]) - turn) < 0.5


def test_inertia_carries_the_turn_past_the_command():
    w = OfficeWorld(OPEN, ROBOT)
    run(w, 1.0, rotate="left")
    at_release = w.pose[2]
    run(w, 1.0)
    assert math.degrees(w.pose[2] - at_release) > 1.0  # still turning after "hold"


def test_backlash_and_stiction_eat_the_start_of_a_reversal():
    """Right then left: the left turn loses the slack and the breakaway time."""
    fresh = OfficeWorld(OPEN, ROBOT)
    run(fresh, 0.5, rotate="left")
    run(fresh, 1.0)
    w = OfficeWorld(OPEN, ROBOT)
    run(w, 0.5, rotate="right")
    run(w, 1.0)
    before = w.pose[2]
    run(w, 0.5, rotate="left")
    run(w, 1.0)
    reversed_turn = w.pose[2] - before
    # the fresh robot's slack sits in the middle: the reversed one must take up all of it
    assert 0 < fresh.pose[2] - reversed_turn < math.radians(2)
    assert fresh.pose[2] - reversed_turn > math.radians(0.2)


def test_driving_into_a_wall_stalls_and_counts_contacts():
    w = OfficeWorld(WALL_AHEAD, ROBOT)
    stalled_at = None
    dev = w.devices()
    for k in range(80):  # 8 s
        run(w, 0.1, "forward")
        if dev["base.stalled"].read(1) and stalled_at is None:
            stalled_at = w.t
    assert w.contacts >= 1
    assert w.touched[0][1].startswith("wall0")
    first_contact = w.touched[0][0]
    assert stalled_at is not None and 0.2 <= stalled_at - first_contact <= 0.8
    # the body does not tunnel into the wall (wall face at 1 m - 2 in)
    assert w.pose[0] + w.radius <= 1.0 - 0.0508 + 0.005


def test_free_driving_never_reports_a_stall():
    w = OfficeWorld(OPEN, ROBOT)
    dev = w.devices()
    for _ in range(50):
        run(w, 0.1, "forward")
        assert dev["base.stalled"].read(1) == 0
    for _ in range(30):
        run(w, 0.1, "back")
        assert dev["base.stalled"].read(1) == 0
