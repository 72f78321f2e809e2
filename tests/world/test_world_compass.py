"""The flux-gate compass against §5.1 and figure 5-4."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from herbertc.world.compass import Compass, CompassSpec, bearing_code, code_to_heading
from herbertc.world.scenario import IronRegion
from herbertc.world.solids import FOOT



def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def test_codes_are_bearings_clockwise_from_north():
    assert bearing_code(math.radians(90), 8) == 0  # facing north
    assert bearing_code(0.0, 8) == 64  # east
    assert bearing_code(math.radians(-90), 8) == 128  # south
    assert bearing_code(math.radians(180), 4) == 12  # west, 4-bit
    assert abs(wrap(code_to_heading(bearing_code(1.0, 8), 8) - 1.0)) < math.radians(0.71)


def test_never_more_than_45_degrees_off_anywhere():
    iron = [IronRegion("column", (3.0, 3.0), 1.2, math.radians(40)),
            IronRegion("safe", (4.0, 3.5), 1.0, math.radians(35))]
    worst = 0.0
    for seed in range(8):
        c = Compass(CompassSpec(), iron, seed)
        for x in np.linspace(0, 15, 16):
            for y in np.linspace(0, 10, 11):
                for h in np.radians(np.arange(0, 360, 30)):
                    worst = max(worst, abs(wrap(c.perceived(x, y, h) - h)))
    assert worst <= math.radians(45)
    assert worst > math.radians(25)  # and it does wander: not a perfect compass


def test_locally_consistent_to_3_bits_but_not_globally():
    c = Compass(dataclasses.replace(CompassSpec(), noise=0.0), [], 3)
    h = math.radians(30)
    local_spreads, everywhere = [], []
    for x0 in np.linspace(0, 12, 5):
        for y0 in np.linspace(0, 8, 4):
            e = [c.error(x0 + dx, y0 + dy, h) for dx in (0, 0.5, 1.0) for dy in (0, 0.5, 1.0)]
            local_spreads.append(max(e) - min(e))
            everywhere += e
    assert max(local_spreads) < math.radians(22.5)  # one 3-bit sector over a 1 m patch
    assert max(everywhere) - min(everywhere) > math.radians(15)  # but it drifts over the building


def test_perceived_cardinal_directions_are_not_orthogonal():
    c = Compass(dataclasses.replace(CompassSpec(), noise=0.0), [], 5)
    errs = [c.error(1.0, 1.0, math.radians(a)) for a in (0, 90, 180, 270)]
    assert max(errs) - min(errs) > math.radians(3)


def test_iron_pulls_the_reading_near_it_and_not_far_away():
    spec = dataclasses.replace(CompassSpec(), noise=0.0)
    iron = [IronRegion("elevator", (5.0, 5.0), 4 * FOOT, math.radians(30))]
    with_iron, without = Compass(spec, iron, 2), Compass(spec, [], 2)
    h = 1.0
    near = wrap(with_iron.error(5.2, 5.0, h) - without.error(5.2, 5.0, h))
    far = wrap(with_iron.error(12.0, 5.0, h) - without.error(12.0, 5.0, h))
    assert math.radians(20) < near <= math.radians(30)
    assert abs(far) < math.radians(0.5)


def test_settles_in_about_a_tenth_of_a_second():
    c = Compass(dataclasses.replace(CompassSpec(), noise=0.0, field_amplitude=0.0, skew=0.0), [], 1)
    c.read(0.0, 0, 0, 0.0)  # settled facing east
    target = bearing_code(math.radians(90), 8)
    codes = [c.read(k * 0.01, 0, 0, math.radians(90)) for k in range(1, 16)]
    assert abs(codes[0] - target) > 20  # 10 ms after the turn it still reads near east
    assert abs(codes[9] - target) <= 3  # settled within ~0.1 s
    assert abs(codes[4] - target) > 3  # ... but not instantly


def test_narrow_ports_get_the_top_bits():
    from herbertc.world.office import OfficeWorld
    from herbertc.world.scenario import parse_scenario
    sc = parse_scenario('[scenario]\nseed = 1\n[robot]\nstart = { x = "0 m", y = "0 m", heading = "-90 deg" }\n')
    dev = OfficeWorld(sc).devices()["compass"]
    assert dev.widths == tuple(range(1, 9))
    code8 = dev.read(8)
    assert abs(code8 - 128) <= 32  # facing south, within 45 deg
    assert dev.read(2) in (1, 2)  # quadrant code
