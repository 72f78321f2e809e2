"""The light-striper image (§4.1, §4.2, figures 4-2, 4-6, 4-7, 4-12)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from striper_scenes import CAN_R, STRIPER_X, box, can, cluttered_bench, table

from herbertc.world.lovp import binarise, find_cans, remove_narrow
from herbertc.world.solids import BLACK, DARK, INCH, LIGHT, Material, Solid
from herbertc.world.striper import (
    N_COLS, N_ROWS, SWEEP_SECONDS, StriperGeometry, depth_from_disparity, sweep,
)

TABLE_H = 0.74


def table_can(d: float, y: float = 0.0) -> list[Solid]:
    return [*table(0.3, 2.8, -1.0, 1.0, TABLE_H), can(STRIPER_X + d + CAN_R, y, TABLE_H)]


def test_image_geometry_is_32_deflections_by_256_scan_lines():
    img = sweep(table_can(0.9), (0.0, 0.0, 0.0), seed=0)
    assert img.shape == (N_ROWS, N_COLS) == (32, 256) and img.dtype == np.uint8
    assert SWEEP_SECONDS == pytest.approx(1.1, abs=0.05)
    g = StriperGeometry()
    assert math.degrees(g.decl_bottom - g.decl_top) == pytest.approx(58, abs=2)   # "almost 60"
    # 8x vertical stretch restores the true aspect ratio (figure 4-6)
    row_deg = math.degrees(g.decl_bottom - g.decl_top) / (N_ROWS - 1)
    col_deg = math.degrees(g.fov_h) / N_COLS
    assert row_deg / col_deg == pytest.approx(8, rel=0.05)


def test_same_pose_and_seed_give_the_same_image():
    scene = cluttered_bench()
    a = sweep(scene, (0.1, 0.0, 0.05), seed=11)
    b = sweep(scene, (0.1, 0.0, 0.05), seed=11)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, sweep(scene, (0.1, 0.0, 0.15), seed=11))


@pytest.mark.parametrize("d_in", list(range(16, 73, 3)))
def test_a_can_is_found_at_every_distance_up_to_six_feet(d_in):
    d = d_in * INCH
    img = sweep(table_can(d), (0.0, 0.0, 0.0), seed=d_in)
    rep = find_cans(img)
    assert rep.seen == 1
    assert rep.best.width >= 8          # "even at six feet they subtend at least 8 pixels"
    # the reported column is where the can is: azimuth from the camera
    g = StriperGeometry()
    az = math.atan2(0.0 - g.camera[1], STRIPER_X + d + CAN_R - g.camera[0])
    col = (g.fov_h / 2 - az) / g.fov_h * N_COLS
    assert abs(rep.x - col) <= 3
    # and its depth follows from (row, disparity) by triangulation (figure 4-12)
    z = depth_from_disparity(g, rep.y, rep.disparity)
    assert z == pytest.approx(d + CAN_R, rel=0.15)


def test_nearer_cans_have_larger_disparity_in_the_same_row():
    """Within a row, the further along the scan line, the closer (figure 4-2)."""
    g = StriperGeometry()
    row = 14
    a = float(np.tan(g.declinations[row]))
    depths, disp = [], []
    for h in (0.3, 0.5, 0.7):   # vertical boards at different depths cut by the same plane
        x = g.mirror[0] + (g.mirror[2] - h) / a
        img = sweep([box("board", "box", x, -0.3, x + 0.05, 0.3, 0.0, 1.5)], (0.0, 0.0, 0.0), seed=0)
        depths.append(x)
        disp.append(int(img[row, 128]))
    assert all(v > 0 for v in disp)
    order = np.argsort(depths)                     # nearest first
    assert depths[order[0]] < depths[order[1]] < depths[order[2]]
    assert disp[order[0]] > disp[order[1]] > disp[order[2]]


def test_no_return_beyond_about_six_feet():
    img = sweep(table_can(7.5 * 12 * INCH), (0.0, 0.0, 0.0), seed=0)
    assert img.sum() == 0


@pytest.mark.parametrize("mat", [DARK, BLACK, Material(0.7, glossy=True)])
def test_dark_and_glossy_surfaces_give_little_or_no_return(mat):
    light = sweep([box("b", "box", 1.4, -0.3, 1.5, 0.3, 0.0, 1.0, LIGHT)], (0.0, 0.0, 0.0), seed=0)
    other = sweep([box("b", "box", 1.4, -0.3, 1.5, 0.3, 0.0, 1.0, mat)], (0.0, 0.0, 0.0), seed=0)
    assert (other > 0).sum() < 0.1 * (light > 0).sum()


def test_steeply_slanted_surfaces_do_not_return():
    facing = sweep([box("b", "box", 1.0, -0.3, 1.05, 0.3, 0.0, 1.0)], (0.0, 0.0, 0.0), seed=0)
    # the same board turned so the camera sees its face at ~80 degrees incidence
    c, s = math.cos(math.radians(10)), math.sin(math.radians(10))
    pts = [(-0.3, -0.005), (0.3, -0.005), (0.3, 0.005), (-0.3, 0.005)]
    fp = tuple((1.0 + c * u - s * v, 0.19 + s * u + c * v) for u, v in pts)
    edge_on = sweep([Solid("b", "box", 0.0, 1.0, LIGHT, footprint=fp)], (0.0, 0.0, 0.0), seed=0)
    assert (facing > 0).sum() > 100
    assert (edge_on > 0).sum() < 0.1 * (facing > 0).sum()


def test_horizontal_table_tops_are_mostly_invisible():
    """Beyond arm's length a matte top is seen at a grazing angle; a glossy one never."""
    img = sweep(table(1.2, 2.5, -1.0, 1.0, TABLE_H, glossy=False), (0.0, 0.0, 0.0), seed=0)
    assert (img > 0).any(axis=1).sum() <= 1      # only the 2 cm front edge, one stripe
    img = sweep(table(0.5, 2.5, -1.0, 1.0, TABLE_H, glossy=True), (0.0, 0.0, 0.0), seed=0)
    assert (img > 0).sum() < 0.02 * img.size


def test_spikes_appear_at_the_threshold_only():
    """Near the detection threshold, returns come and go with the noise seed."""
    far = [box("b", "box", 2.0, -0.4, 2.05, 0.4, 0.0, 1.5)]   # ~6.4 ft: at the threshold
    a = sweep(far, (0.0, 0.0, 0.0), seed=1) > 0
    b = sweep(far, (0.0, 0.0, 0.0), seed=2) > 0
    assert (a != b).sum() > 5
    near = [box("b", "box", 1.2, -0.4, 1.25, 0.4, 0.0, 1.5)]
    a = sweep(near, (0.0, 0.0, 0.0), seed=1) > 0
    b = sweep(near, (0.0, 0.0, 0.0), seed=2) > 0
    assert (a != b).sum() == 0


def test_glossy_pole_makes_a_narrow_highlight_streak_that_the_front_end_removes():
    pole = Solid("pole", "pole", 0.0, 1.2, Material(0.6, glossy=True), center=(1.2, 0.3), radius=0.02)
    img = sweep([pole], (0.0, 0.0, 0.0), seed=0)
    cols = np.nonzero((img > 0).sum(axis=0) >= 20)[0]
    assert 1 <= len(cols) < 6                          # a narrow vertical streak ...
    for j in cols:
        assert len(set(img[img[:, j] > 0, j].tolist())) == 1   # ... at one disparity in every row
    assert not remove_narrow(binarise(img)).any()


def test_shadow_band_beside_vertical_edges_comes_from_the_camera_offset():
    """Figure 4-7: a post in front of a light wall has a no-return band on one side."""
    scene = [box("wall", "wall", 1.7, -1.5, 1.8, 1.5, 0.0, 2.0), box("post", "post", 1.0, -0.03, 1.06, 0.03, 0.0, 1.2)]

    def gap(g: StriperGeometry) -> int:
        img = sweep(scene, (0.0, 0.0, 0.0), seed=0, geometry=g)
        total = 0
        for r in range(N_ROWS):
            row = img[r] > 0
            if row[100:156].all():
                continue
            z = np.nonzero(~row[100:156])[0]
            total += len(z)
        return total

    offset = gap(StriperGeometry(scan_tip=0.0))
    centred = gap(StriperGeometry(scan_tip=0.0, camera=(4.0 * INCH, 0.0, 40.0 * INCH)))
    assert offset > centred


def test_tipped_scan_lines_open_gaps_at_depth_edges():
    scene = [box("wall", "wall", 1.7, -1.5, 1.8, 1.5, 0.0, 2.0), box("post", "post", 1.0, -0.03, 1.06, 0.03, 0.0, 1.2)]
    straight = sweep(scene, (0.0, 0.0, 0.0), seed=0, geometry=StriperGeometry(scan_tip=0.0))
    tipped = sweep(scene, (0.0, 0.0, 0.0), seed=0, geometry=StriperGeometry(scan_tip=0.03))
    assert (tipped > 0).sum() < (straight > 0).sum()
    lost = (straight > 0) & (tipped == 0)
    assert lost[:, 100:160].sum() == lost.sum()    # only around the post's edges


def test_people_legs_are_seen_by_the_striper():
    legs = [Solid("leg", "leg", 0.0, 0.85, Material(0.6), center=(1.2, 0.1), radius=0.065)]
    assert (sweep(legs, (0.0, 0.0, 0.0), seed=0) > 0).sum() > 50


def test_pose_moves_the_image():
    scene = table_can(0.9)
    a = find_cans(sweep(scene, (0.0, 0.0, 0.0), seed=0))
    b = find_cans(sweep(scene, (0.0, 0.0, math.radians(10)), seed=0))   # turn left: can moves right
    assert a.seen and b.seen and b.x > a.x + 30
