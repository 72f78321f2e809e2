"""The robot file: Herbert's hardware as TR 1151 describes it, and its validation."""
from __future__ import annotations

import math

import pytest

from herbertc.world.errors import ScenarioError
from herbertc.world.robot import load_robot
from herbertc.world.solids import FOOT, INCH


def test_herbert_is_the_seeds_robot():
    r = load_robot()
    bottom, top = r.ring("bottom"), r.ring("top")
    assert math.isclose(r.base.diameter, 18 * INCH)
    assert (bottom.count, bottom.dead, bottom.range) == (16, (10, 11), 2 * FOOT)
    assert (len(top.present), top.blocked, top.range) == (14, (0, 15), 1 * FOOT)
    assert bottom.height < 16 * INCH < 18 * INCH < top.height < 28 * INCH  # seats and table tops pass between
    assert math.isclose(math.degrees(r.base.turn_speed * r.base.command_period), 5.0)  # §3.6's figure


def test_robot_file_errors_name_the_key(tmp_path):
    f = tmp_path / "r.toml"
    f.write_text('[base]\nturn_speed = "25 deg/s"\n\n[ir.bottom]\ncount = 16\nrange = 3\n')
    with pytest.raises(ScenarioError) as e:
        load_robot(f)
    assert e.value.message.startswith('ir.bottom.range: expected a length such as "26 in"')
    assert e.value.line == 6
    f.write_text('[ir.bottom]\ndead = [3, 20]\n')
    with pytest.raises(ScenarioError, match=r"ir.bottom.dead: expected a list of sensor indices 0..15"):
        load_robot(f)
