"""The side view's shortcuts (issue 16) give what the plain computations give: the statics
from the footprints' bounds as from `slab_extent` solid by solid, the hand IRs' targets made
on demand from the last rebuild, the arm's remembered servo target, the crossed IRs without
the targets out of their range."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from herbertc.world import hand_sensors
from herbertc.world.arm import Arm, direction_vector
from herbertc.world.hand_sensors import Cylinder, HandGeometry, Prism, crossed_ir
from herbertc.world.scenario import load_scenario
from herbertc.world.solids import INCH
from herbertc.world.workspace import CULL_RADIUS, HandWorld, slab_extent, world_to_arm

OFFICE = Path(__file__).resolve().parents[2] / "world" / "scenarios" / "office.toml"


@pytest.fixture(scope="module")
def office_hand():
    sc = load_scenario(str(OFFICE), 7)
    return HandWorld(sc.static_solids(), (sc.start.x, sc.start.y, sc.start.heading), seed=[7, 300])


def _poses(hw, n=40):
    rng = np.random.default_rng(3)
    x0, y0, h0 = hw.pose
    return [(x0 + rng.uniform(-1.5, 1.5), y0 + rng.uniform(-1.5, 1.5), h0 + rng.uniform(-math.pi, math.pi))
            for _ in range(n)]


def _box_near(s, x, y) -> bool:
    if s.footprint is None:
        r = float(s.radius)
        lo, hi = (s.center[0] - r, s.center[1] - r), (s.center[0] + r, s.center[1] + r)
    else:
        xs, ys = [p[0] for p in s.footprint], [p[1] for p in s.footprint]
        lo, hi = (min(xs), min(ys)), (max(xs), max(ys))
    return math.hypot(max(lo[0] - x, 0.0, x - hi[0]), max(lo[1] - y, 0.0, y - hi[1])) <= CULL_RADIUS


def _vertices(shape):
    return [tuple(v) for v in shape.get_vertices()]


def test_statics_are_the_slab_extents_of_the_solids_near_the_base(office_hand):
    hw = office_hand
    half = hw.hand_half_width
    cutting = 0
    for pose in _poses(hw):
        hw.set_pose(pose)
        want = []
        for s in hw.solids:
            if s.kind == "can" or not _box_near(s, pose[0], pose[1]):
                continue
            ext = slab_extent(pose, s, half)
            if ext is not None and s.name in hw.swept:  # came in sideways through the arm (the hand's rule)
                assert ext[0] < hw.hand_body.position.x
                continue
            if ext is not None:
                want.append([(ext[0], s.z_bottom), (ext[1], s.z_bottom), (ext[1], s.z_top), (ext[0], s.z_top)])
        got = [_vertices(sh) for sh in hw._statics[2:]]  # after the floor and the body's front
        assert got == [[tuple(map(float, v)) for v in w] for w in want]
        cutting += len(want)
    assert cutting > 10  # the poses do put solids across the arm's plane


def test_hand_ir_targets_are_made_at_the_pose_of_the_last_rebuild(office_hand):
    hw = office_hand
    p0, p1 = _poses(hw, 2)
    hw.set_pose(p0)

    def expected(pose):
        out = []
        for s in hw.solids:
            if s.kind == "can" or not _box_near(s, pose[0], pose[1]):
                continue
            if s.footprint is None:
                out.append(("c", world_to_arm(pose, s.center), s.z_bottom, s.z_top))
            else:
                out.append(("p", [world_to_arm(pose, p) for p in s.footprint], s.z_bottom, s.z_top))
        return out

    def got():
        return [("c", (t.u, t.w), t.z0, t.z1) if isinstance(t, Cylinder) else ("p", [tuple(v) for v in t.poly],
                                                                                t.z0, t.z1)
                for t in hw._static_targets]

    assert got() == expected(p0)
    hw.set_pose(p1, rebuild=False)  # the statics, and so the targets, stay those of p0
    assert got() == expected(p0)
    hw.set_pose(p1)
    assert got() == expected(p1)


def test_the_remembered_servo_target_follows_every_change_of_the_setpoints():
    arm = Arm()
    assert np.array_equal(arm.target, arm.geometry.fk(arm.q_setpoint))
    t = arm.target
    t[0] += 1.0  # callers get a copy
    assert np.array_equal(arm.target, arm.geometry.fk(arm.q_setpoint))
    for _ in range(20):
        arm.step(0.05, "out")
    assert np.array_equal(arm.target, arm.geometry.fk(arm.q_setpoint))
    arm.q_setpoint[1] += 0.01  # even edited in place
    assert np.array_equal(arm.target, arm.geometry.fk(arm.q_setpoint))
    v = direction_vector("up_out")
    v[0] = 5.0  # a copy too: the next step still moves up and out
    assert direction_vector("up_out")[0] == pytest.approx(math.sqrt(0.5))


def test_the_crossed_irs_see_the_same_without_the_targets_beyond_their_range(monkeypatch):
    rng = np.random.default_rng(11)
    hand = HandGeometry()
    cases = []
    for _ in range(150):
        targets = []
        for _ in range(rng.integers(1, 6)):
            u, w = rng.uniform(-2, 10) * INCH, rng.uniform(-8, 8) * INCH
            z0 = rng.uniform(0, 6) * INCH
            if rng.random() < 0.5:
                targets.append(Cylinder(u, w, z0, z0 + rng.uniform(1, 6) * INCH, rng.uniform(0.5, 2) * INCH,
                                        rng.uniform(0.05, 1.0), bool(rng.random() < 0.5)))
            else:
                a, b = rng.uniform(1, 8, size=2) * INCH
                poly = np.array([(u, w), (u + a, w), (u + a, w + b), (u, w + b)])
                targets.append(Prism(poly, z0, z0 + rng.uniform(0.5, 4) * INCH, rng.uniform(0.05, 1.0)))
        cases.append(((0.0, rng.uniform(2, 8) * INCH), targets))
    seen: list[float] = []
    real = hand_sensors._distance_at_least
    monkeypatch.setattr(hand_sensors, "_distance_at_least", lambda *a: seen.append(real(*a)) or seen[-1])
    culled = [crossed_ir(hand, h, t) for h, t in cases]
    assert sum(d > hand.ir_range * math.sqrt(1 / 0.45) for d in seen) > len(seen) / 4  # many not cast
    monkeypatch.setattr(hand_sensors, "_distance_at_least", lambda *a: 0.0)  # cast every target
    full = [crossed_ir(hand, h, t) for h, t in cases]
    assert culled == full
    assert any(l or r for l, r in full) and not all(l and r for l, r in full)
