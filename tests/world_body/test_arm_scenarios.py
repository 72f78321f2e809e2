"""The scenarios of §3.7's three arm environments (figures 3-14..3-16): each loads, its can
stands in the arm's workspace in the arm's plane, and the side view keeps it standing on
its table (with the book or obstacle between the body and the can where there is one)."""
from __future__ import annotations

from pathlib import Path

import pytest

from herbertc.world.arm import ArmGeometry
from herbertc.world.scenario import load_scenario
from herbertc.world.solids import INCH
from herbertc.world.workspace import HandWorld

SCENARIOS = Path(__file__).resolve().parents[2] / "world" / "scenarios"


@pytest.mark.parametrize("name", ["arm-nominal", "arm-obstacle", "arm-edge", "arm-barrier"])
def test_arm_environment(name):
    sc = load_scenario(SCENARIOS / f"{name}.toml")
    hw = HandWorld(sc.static_solids(), (sc.start.x, sc.start.y, sc.start.heading), seed=sc.seed)
    (can,) = hw.cans
    u0, z0 = can.body.position
    lo, hi = ArmGeometry().ws_u
    assert lo < u0 < hi and abs(can.w) < 0.75 * INCH
    hw.step(2.0, "stop", 0b11)
    u1, z1 = can.body.position
    table = sc.tables[0].height
    assert abs((z1 - can.height / 2) - table) < 1e-3 and abs(u1 - u0) < 1e-3 and can.upright
    between = [b for b in sc.boxes if b.on]
    for b in between:  # the obstacle lies between the body and the can
        assert b.center[0] < sc.cans[0].at[0]


def test_cans_off_the_arm_plane_stay_on_their_tables():
    """The side view only builds the solids that cut the hand's slab: a can on a table
    elsewhere is held still rather than dropped to the side view's floor."""
    sc = load_scenario(SCENARIOS / "corridor.toml")  # its start faces no table
    hw = HandWorld(sc.static_solids(), (sc.start.x, sc.start.y, sc.start.heading), seed=1)
    before = [hw.can_world_position(c) for c in hw.cans]
    hw.step(1.0, "stop", 0b11)
    after = [hw.can_world_position(c) for c in hw.cans]
    assert all(c.frozen for c in hw.cans)
    assert before == after
