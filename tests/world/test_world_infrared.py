"""The IR rings against §5.1 and figures 5-1..5-3."""
from __future__ import annotations

import math

import numpy as np

from herbertc.world.infrared import BOTTOM, TOP, IRRing, RingSlice, pack_bits
from herbertc.world.scenario import parse_scenario
from herbertc.world.solids import FOOT, INCH, Material, Solid

from world_probes import WHITE, detection_range, panel, quiet

R = 9 * INCH


def rings(spec, seeds=range(6)):
    return [IRRing(spec, R, s, 0) for s in seeds]


def test_ranges_spread_about_40_percent_around_the_nominal_two_feet():
    measured = np.array([detection_range(r, i) for r in rings(quiet(BOTTOM, dead=())) for i in range(16)])
    assert abs(np.mean(measured) / (2 * FOOT) - 1) < 0.15
    spread = np.std(measured) / np.mean(measured)
    assert 0.28 < spread < 0.5, spread


def test_top_ring_sees_about_one_foot():
    measured = [detection_range(r, i) for r in rings(quiet(TOP, blocked=())) for i in range(16)]
    assert abs(np.mean(measured) / (1 * FOOT) - 1) < 0.2


def test_beams_are_misaligned_by_about_5_degrees_on_average():
    """Locate each beam with thin posts at two distances from the rim; the line through
    the two hit positions is the beam, and its angle off the radial is the misalignment."""
    devs = []
    for ring in rings(quiet(BOTTOM, dead=(), rays=1), seeds=range(4)):
        hits = {}
        for gap in (0.03, 0.06):
            found = {i: [] for i in range(16)}
            for delta in np.radians(np.arange(-25, 25, 0.1)):
                posts = []
                for i, b in enumerate(ring.bearings):
                    # a post `gap` beyond the rim, on a ray from the rim point at angle b + delta
                    ox, oy = R * math.cos(b), R * math.sin(b)
                    posts.append(Solid(f"p{i}", "leg", 0, 1, WHITE, radius=0.003,
                                       center=(ox + gap * math.cos(b + delta), oy + gap * math.sin(b + delta))))
                bins = ring.read(0, 0, 0, RingSlice.cut(posts, ring.spec.height))
                for i in np.flatnonzero(bins):
                    found[i].append(delta)
            for i, ds in found.items():
                assert ds, f"sensor {i} never saw a post {gap} m out"
                hits[i, gap] = float(np.mean(ds))
        for i in range(16):
            # both posts lie on the beam: the angle off radial seen from the rim point
            devs.append(abs((hits[i, 0.03] + hits[i, 0.06]) / 2))
    mean_dev = math.degrees(np.mean(devs))
    assert 3.5 < mean_dev < 6.5, mean_dev


def test_adjacent_beams_leave_dead_zones():
    """A skinny post at 1 ft is missed by every sensor at most angles between beams."""
    ring = IRRing(quiet(BOTTOM, dead=()), R, 3, 0)
    missed = 0
    angles = np.radians(np.arange(0, 360, 1.0))
    for a in angles:
        d = R + 0.3
        post = Solid("leg", "table-leg", 0, 1, WHITE, center=(d * math.cos(a), d * math.sin(a)), radius=0.02)
        missed += not ring.read(0, 0, 0, RingSlice.cut([post], ring.spec.height)).any()
    assert missed > 0.5 * len(angles)


def test_dead_and_blocked_sensors_never_report():
    wall_all_round = [panel((0.3 * math.cos(a), 0.3 * math.sin(a)), a + math.pi, 0.25, name=f"p{k}")
                      for k, a in enumerate(np.radians(np.arange(0, 360, 11.25)))]
    bottom = IRRing(BOTTOM, R, 1, 0).read(0, 0, 0, RingSlice.cut(wall_all_round, BOTTOM.height))
    top = IRRing(TOP, R, 1, 1).read(0, 0, 0, RingSlice.cut(wall_all_round, TOP.height))
    assert bottom[10] == bottom[11] == 0 and np.count_nonzero(bottom) >= 12
    assert top[0] == top[15] == 0 and np.count_nonzero(top) >= 12


def test_table_top_is_missed_by_both_rings_but_its_legs_are_seen():
    sc = parse_scenario('''
[scenario]
seed = 1
[robot]
start = { x = "0 m", y = "0 m" }
[[tables]]
name = "t"
center = ["0.85 m", "0 m"]
size = ["1 m", "0.6 m"]
leg_size = "3 in"
''')
    solids = sc.solids()
    top = [s for s in solids if s.kind == "table-top"]
    legs = [s for s in solids if s.kind == "table-leg"]
    for spec in (quiet(BOTTOM, dead=()), quiet(TOP, blocked=())):
        ring = IRRing(spec, R, 2, 0)
        # the robot's rim is 0.12 m from the table's near edge: the top overhangs the beams
        assert not ring.read(0, 0, 0, RingSlice.cut(top, spec.height)).any()
        # point the robot at a near leg (legs sit at x = 0.85 - 0.5 + 0.038)
        leg = legs[0]
        lx = sum(p[0] for p in leg.footprint) / 4
        ly = sum(p[1] for p in leg.footprint) / 4
        heading = math.atan2(ly, lx) - ring.bearings[0] - ring.misalignment[0]
        assert ring.read(0, 0, heading, RingSlice.cut(legs, spec.height))[0] >= 1


def test_chair_seat_sneaks_between_the_rings():
    seat = Solid("seat", "chair-seat", 16 * INCH, 18 * INCH, Material(0.7),
                 footprint=((0.25, -0.3), (0.7, -0.3), (0.7, 0.3), (0.25, 0.3)))
    for spec in (quiet(BOTTOM, dead=()), quiet(TOP, blocked=())):
        assert not IRRing(spec, R, 1, 0).read(0, 0, 0, RingSlice.cut([seat], spec.height)).any()


def test_matte_return_falls_off_with_the_cosine_of_incidence():
    ring = IRRing(quiet(BOTTOM, dead=()), R, 5, 0)
    for i in (1, 4, 8):
        r0 = detection_range(ring, i, 0.0)
        r60 = detection_range(ring, i, math.radians(60))
        assert abs(r60 / r0 - 0.5) < 0.08, (i, r60 / r0)


def test_glossy_surfaces_vanish_off_normal():
    ring = IRRing(quiet(BOTTOM, dead=()), R, 5, 0)
    glossy = Material(0.9, glossy=True)
    assert detection_range(ring, 2, 0.0, glossy) > 0.9 * detection_range(ring, 2, 0.0)
    assert detection_range(ring, 2, math.radians(40), glossy) < 0.5 * detection_range(ring, 2, math.radians(40))


def test_black_objects_look_further_away():
    ring = IRRing(quiet(BOTTOM, dead=()), R, 5, 0)
    black = Material(0.05)
    ratio = detection_range(ring, 3, 0.0, black) / detection_range(ring, 3, 0.0)
    assert abs(ratio - 0.05 / 0.9) < 0.02


def test_three_logarithmic_thresholds_give_four_range_bins():
    ring = IRRing(quiet(BOTTOM, dead=()), R, 5, 0)
    r1, r2, r3 = (detection_range(ring, 6, level=k) for k in (1, 2, 3))
    assert r1 > r2 > r3 > 0
    assert abs(r1 / r2 - 2.0) < 0.1 and abs(r2 / r3 - 2.0) < 0.1


def test_bright_light_falsely_triggers_sensors():
    ring = IRRing(BOTTOM, R, 9, 0)
    empty = RingSlice.cut([], BOTTOM.height)
    calm = sum(int(ring.read(0, 0, 0, empty, dt=0.1).any()) for _ in range(500))
    lamp = sum(int(ring.read(0, 0, 0, empty, dt=0.1, extra_false_rate=2.0).any()) for _ in range(500))
    # 14 working sensors x 0.1 s: ~0.3% a reading calm, ~94% of readings under the lamp
    assert calm < 25
    assert lamp > 400


def test_sensor_flaws_come_from_per_sensor_generators():
    a = IRRing(BOTTOM, R, 4, 0)
    b = IRRing(BOTTOM, R, 4, 0)
    c = IRRing(BOTTOM, R, 5, 0)
    assert np.array_equal(a.ranges, b.ranges) and np.array_equal(a.misalignment, b.misalignment)
    assert not np.array_equal(a.ranges, c.ranges)
    # the bottom and top rings of one robot are not copies of each other
    assert not np.array_equal(IRRing(BOTTOM, R, 4, 0).ranges / BOTTOM.range, IRRing(TOP, R, 4, 1).ranges / TOP.range)


def test_pack_bits_puts_sensor_i_in_bit_i():
    assert pack_bits(np.array([1, 0, 0, 1] + [0] * 11 + [1])) == (1 | 8 | 1 << 15)


def test_a_turning_robot_sweeps_its_readings_over_the_period():
    """Sensors fire one after another: sensor 0 early in the period, sensor 15 at its end."""
    ring = IRRing(quiet(BOTTOM, dead=(), rays=1), R, 2, 0)
    phi = ring.bearings[0] + ring.misalignment[0]
    ox, oy = R * math.cos(ring.bearings[0]), R * math.sin(ring.bearings[0])
    post = Solid("post", "leg", 0, 1, WHITE, radius=0.01, center=(ox + 0.1 * math.cos(phi), oy + 0.1 * math.sin(phi)))
    sl = RingSlice.cut([post], BOTTOM.height)
    turned = math.radians(20)  # since the last reading
    swept = ring.read(0, 0, turned, sl, since=(0.0, 0.0, 0.0))
    instant = ring.read(0, 0, turned, sl)
    assert swept[0] >= 1 and instant[0] == 0
    still = ring.read(0, 0, 0.0, sl, since=(0.0, 0.0, 0.0))
    assert np.array_equal(still, ring.read(0, 0, 0.0, sl))


def test_a_slices_edges_are_made_once_and_follow_its_segments():
    """cast() reads each segment's extent and length from RingSlice.edges(), made once per
    slice (issue 16) and shared with the slices plus_circles makes from it; a slice whose
    segments change makes them again, and the cast is the one from a fresh slice."""
    from herbertc.world.infrared import cast
    matte, glossy = Material(0.8), Material(0.8, glossy=True)
    box = Solid("box", "box", 0.0, 1.0, matte, footprint=((1.0, -0.5), (1.5, -0.5), (1.5, 0.5), (1.0, 0.5)))
    shiny = Solid("cab", "box", 0.0, 1.0, glossy, footprint=((-1.5, -0.5), (-1.0, -0.5), (-1.0, 0.5), (-1.5, 0.5)))
    leg = Solid("leg", "person", 0.0, 1.0, matte, center=(0.0, 1.2), radius=0.1)
    sl = RingSlice.cut([box, shiny], 0.2)
    edges = sl.edges()
    assert sl.edges() is edges and sl.plus_circles([leg], 0.2).edges() is edges
    a = np.linspace(0, 2 * math.pi, 90, endpoint=False) + 0.01  # no ray exactly along an axis
    rays = (np.zeros(90), np.zeros(90), np.cos(a), np.sin(a))

    def fresh(s):
        return RingSlice(s.seg.copy(), s.seg_albedo.copy(), s.seg_glossy.copy(), s.circ.copy(), s.circ_albedo.copy(),
                         s.circ_glossy.copy())

    for s in (sl, sl.plus_circles([leg], 0.2)):
        got, want = cast(*rays, s), cast(*rays, fresh(s))
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
        assert np.isfinite(got[0]).sum() > 20 and (got[1] > 0).any()
    sl.seg, sl.seg_albedo, sl.seg_glossy = sl.seg[:4], sl.seg_albedo[:4], sl.seg_glossy[:4]  # the box only
    assert len(sl.edges()[4]) == 4 and not sl.edges()[5]
    got, want = cast(*rays, sl), cast(*rays, fresh(sl))
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
