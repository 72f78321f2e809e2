"""Arm kinematics and servos against §3.1 and §3.5 (figures 3-2, 3-3, 3-10)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from herbertc.world.arm import ARM_DIRECTIONS, Arm, ArmGeometry, direction_vector
from herbertc.world.hand_sensors import position_predicates
from herbertc.world.solids import INCH

G = ArmGeometry()


def test_logical_workspace_dimensions_follow_the_seed():
    assert G.ws_u[1] - G.ws_u[0] == pytest.approx(12.5 * INCH)
    assert G.ws_z[1] - G.ws_z[0] == pytest.approx(39.0 * INCH)
    assert (G.ws_u[0] + G.ws_u[1]) / 2 == pytest.approx(20.0 * INCH)


@settings(max_examples=300, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_every_point_of_the_logical_workspace_is_reachable_elbow_up(a, b):
    h = (G.ws_u[0] + a * (G.ws_u[1] - G.ws_u[0]), G.ws_z[0] + b * (G.ws_z[1] - G.ws_z[0]))
    q = G.ik(h, elbow_up=True)
    assert q is not None and G.within_limits(q)
    assert q[1] <= 0.0  # elbow up
    assert np.allclose(G.fk(q), h, atol=1e-9)


def test_workspace_corners_and_edges_reachable():
    for u in np.linspace(*G.ws_u, 26):
        for z in np.linspace(*G.ws_z, 79):
            assert G.reachable((u, z)), (u / INCH, z / INCH)


def test_full_extension_lies_just_beyond_the_lower_outer_corner():
    corner = (G.ws_u[1], G.ws_z[0])
    q = G.ik(corner)
    assert abs(q[1]) < math.radians(12)               # nearly straight at the corner
    assert not G.reachable((G.ws_u[1] + 1.0 * INCH, G.ws_z[0]))  # and out of reach an inch further


def test_home_is_reachable_only_elbow_up():
    assert G.reachable(G.home, elbow_up=True)
    assert not G.reachable(G.home, elbow_up=False)


def _run(arm: Arm, cmd: str, seconds: float, dt: float = 0.02) -> None:
    for _ in range(int(round(seconds / dt))):
        arm.step(dt, cmd)


STARTS = [(16 * INCH, 10 * INCH), (20 * INCH, 20 * INCH), (22 * INCH, 32 * INCH), (17 * INCH, 36 * INCH)]


@pytest.mark.parametrize("cmd", ARM_DIRECTIONS[1:])
@pytest.mark.parametrize("start", STARTS)
def test_each_canonical_direction_moves_the_hand_that_way(cmd, start):
    arm = Arm()
    arm.place(start)
    _run(arm, "stop", 0.5)
    p0 = arm.hand.copy()
    _run(arm, cmd, 2.0)
    d = arm.hand - p0
    want = direction_vector(cmd)
    cosang = float(d @ want) / (np.hypot(*d) + 1e-12)
    assert cosang > math.cos(math.radians(6)), (cmd, d / INCH)


def test_stop_holds_the_hand_still():
    arm = Arm()
    arm.place((20 * INCH, 20 * INCH))
    p0 = arm.hand.copy()
    _run(arm, "stop", 5.0)
    assert np.hypot(*(arm.hand - p0)) < 0.01 * INCH


def test_hand_speed_is_about_1_3_inches_per_second_and_varies():
    speeds = []
    for start in STARTS:
        for cmd in ("up", "down", "out", "in", "up_out", "down_in"):
            arm = Arm()
            arm.place(start)
            _run(arm, "stop", 0.5)
            p0 = arm.hand.copy()
            _run(arm, cmd, 3.0)
            speeds.append(np.hypot(*(arm.hand - p0)) / 3.0 / INCH)
    speeds = np.array(speeds)
    assert 1.15 < speeds.mean() < 1.45
    assert speeds.min() > 0.9 and speeds.max() < 1.7
    assert speeds.max() / speeds.min() > 1.08  # "varies somewhat across the workspace"


def _drive_home(arm: Arm, seconds: float) -> bool:
    """HOME (§3.5): one of the four diagonals toward home, from the two half-plane bits."""
    for _ in range(int(seconds / 0.05)):
        p = position_predicates(arm.geometry, tuple(arm.hand))
        if p["at_home"]:
            return True
        cmd = ("down_" if p["above_home"] else "up_") + ("in" if p["beyond_home"] else "out")
        arm.step(0.05, cmd)
    return position_predicates(arm.geometry, tuple(arm.hand))["at_home"]


def test_singularity_sometimes_inverts_the_elbow_and_then_home_is_lost():
    outcomes = []
    for seed in range(12):
        arm = Arm(rng=np.random.default_rng(seed))
        arm.place((22 * INCH, 6 * INCH))
        _run(arm, "down_out", 12.0)           # push past the lower outer corner
        assert abs(arm.q_setpoint[1]) < math.radians(1.0)   # fully stretched
        assert arm.hand[0] > G.ws_u[1]        # ... just beyond the far edge
        _run(arm, "up_in", 3.0)               # leave the singular configuration
        inverted = not arm.elbow_up
        reached = _drive_home(arm, 90.0)
        outcomes.append((inverted, reached))
    assert any(inv for inv, _ in outcomes) and any(not inv for inv, _ in outcomes)
    for inverted, reached in outcomes:
        assert reached == (not inverted)


def test_edge_behaviour_keeps_the_elbow_up():
    """EDGE stops the hand at BEYOND-SPACE, which is inside full extension."""
    for seed in range(12):
        arm = Arm(rng=np.random.default_rng(seed))
        arm.place((22 * INCH, 6 * INCH))
        for _ in range(600):
            p = position_predicates(arm.geometry, tuple(arm.hand))
            arm.step(0.02, "stop" if p["beyond_space"] else "down_out")
        assert abs(arm.q_setpoint[1]) > math.radians(2.0)
        _run(arm, "up_in", 3.0)
        assert arm.elbow_up
        assert _drive_home(arm, 90.0)
