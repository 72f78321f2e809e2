"""The LOVP chain of figure 4-8 on synthetic and simulated images."""
from __future__ import annotations

import numpy as np
from striper_scenes import CAN_R, STRIPER_X, box, can, cluttered_bench, person, table

from herbertc.world.lovp import (
    CAN_ASPECT, SEED_CAN_ASPECT, classify_edges, find_cans, find_tops, remove_narrow,
)
from herbertc.world.solids import INCH, LIGHT
from herbertc.world.striper import sweep
from herbertc.world.striper_image import plot_hand_regions, render_striper_image


def blank() -> np.ndarray:
    return np.zeros((32, 256), dtype=np.uint8)


def test_features_narrower_than_six_pixels_vanish():
    img = blank()
    img[:, 10:15] = 50      # a 5-px streak
    img[3:9, 40:46] = 60    # a 6-px block survives
    out = remove_narrow(img > 0)
    assert not out[:, 10:15].any()
    assert out[3:9, 40:46].all() and out.sum() == 36


def test_edge_classes():
    img = blank()
    img[5:10, 20:30] = 1
    e = classify_edges(img > 0)
    assert e.left[5:10, 20].all() and e.left.sum() == 5
    assert e.right[5:10, 30].all() and e.right.sum() == 5
    assert e.top[5, 20:30].all() and e.top.sum() == 10
    assert e.bottom[10, 20:30].all() and e.bottom.sum() == 10


def test_a_rectangle_is_a_can_and_its_bottom_centre_is_reported():
    img = blank()
    img[10:13, 100:110] = 77
    rep = find_cans(img)
    assert rep.seen == 1 and (rep.x, rep.y, rep.disparity) == (104, 12, 77)
    assert rep.best.aspect == 3 * 8 / 10


def test_tops_must_be_shorter_than_40_pixels():
    img = blank()
    img[10:15, 50:90] = 80      # 40 px wide
    assert find_tops(classify_edges(remove_narrow(img > 0))) == []
    img = blank()
    img[10:15, 50:89] = 80      # 39 px
    assert len(find_tops(classify_edges(img > 0))) == 1


def test_a_top_merged_with_a_long_object_above_is_not_a_top():
    img = blank()
    img[10:14, 100:110] = 80
    img[5:10, 93:100] = 80          # diagonal neighbour only: not 4-connected, still a top
    assert any(t.row == 10 and t.j0 == 100 and t.j1 == 110 for t in find_tops(classify_edges(img > 0)))
    img[9, 105:160] = 80            # a long shelf resting on it from above (4-connected)
    tops = find_tops(classify_edges(remove_narrow(img > 0)))
    assert all(not (t.row == 10 and t.j0 == 100) for t in tops)


def test_a_top_notched_by_the_tilted_laser_plane_is_still_one_top():
    """The plane can clear a can's near rim in the middle but not at the sides."""
    img = blank()
    img[10:13, 100:122] = 80
    img[10, 106:116] = 0            # notch in the top row, 6 px of rim left each side
    tops = find_tops(classify_edges(remove_narrow(img > 0)))
    assert (10, 100, 122, 10) in [(t.row, t.j0, t.j1, t.min_row) for t in tops]
    rep = find_cans(img)
    assert rep.seen == 1 and rep.best.width == 22 and (rep.x, rep.y) == (110, 12)


def test_a_top_may_not_wander_more_than_a_row():
    img = blank()
    img[10:14, 100:120] = 80
    img[10:12, 106:112] = 0         # two-row-deep notch: not a can top
    tops = find_tops(classify_edges(img > 0))
    assert all(t.width < 20 for t in tops)


def test_sides_must_terminate_at_the_same_height():
    img = blank()
    img[8:12, 100:110] = 80
    img[12:16, 100:104] = 80        # the left part runs on lower: an L, not a can
    img[12:16, 100:106] = 80
    rep = find_cans(img)
    assert rep.seen == 0


def test_crooked_sides_break_the_chain():
    img = blank()
    img[5:7, 100:110] = 80
    img[7:9, 94:110] = 80           # left side jumps out by 6 px (> 4 bump)
    assert find_cans(img).seen == 0
    img = blank()
    img[5:7, 100:110] = 80
    img[7:9, 97:110] = 80           # 3 px: still "more or less straight"
    assert find_cans(img).seen == 1


def test_the_candidate_closest_to_aspect_2_7_wins_with_the_seeds_target():
    img = blank()
    img[4:7, 20:40] = 90            # aspect 3*8/20 = 1.2
    img[4:10, 100:118] = 90         # 6*8/18 = 2.67
    img[4:16, 200:216] = 90         # 12*8/16 = 6.0
    rep = find_cans(img, aspect_target=SEED_CAN_ASPECT)
    assert rep.best.top_left == 100 and abs(rep.best.aspect - SEED_CAN_ASPECT) < 0.1
    assert len(rep.rejected) == 2


def test_the_candidate_closest_to_the_measured_aspect_wins():
    img = blank()
    img[4:7, 20:40] = 90            # aspect 1.2
    img[4:8, 60:78] = 90            # 4*8/18 = 1.78
    img[4:10, 100:118] = 90         # 2.67
    rep = find_cans(img)
    assert rep.best.top_left == 60 and abs(rep.best.aspect - CAN_ASPECT) < 0.1


def test_a_fragment_cut_by_the_image_border_is_never_a_can():
    img = blank()
    img[4:8, 0:18] = 90             # touches column 0: its real width is unknown
    img[4:8, 240:256] = 90          # touches the right border
    rep = find_cans(img)
    assert rep.seen == 0 and rep.rejected == ()


def test_a_step_in_an_outline_is_not_the_end_of_a_side():
    img = blank()
    img[4:6, 100:112] = 90          # a narrow step ...
    img[6:9, 90:140] = 90           # ... on a wide object going on below it
    assert find_cans(img).seen == 0
    img[6:9, 90:140] = 0
    assert find_cans(img).seen == 1  # the step alone is a candidate


def test_can_on_a_cluttered_bench_is_chosen_over_distractors():
    """Figure 4-16."""
    for seed, can_y in ((1, 0.05), (2, 0.1), (3, -0.05)):
        scene = cluttered_bench((1.05, can_y))
        rep = find_cans(sweep(scene, (0.0, 0.0, 0.0), seed=seed))
        assert rep.seen == 1
        assert len(rep.rejected) >= 1          # other candidates were considered
        # the chosen object is the can: its column span contains the can's azimuth
        az = np.arctan2(can_y + 1.5 * INCH, 1.05 - 4 * INCH)
        col = (np.radians(30) - az) / np.radians(60) * 256
        assert rep.best.left_end - 2 <= col <= rep.best.right_end + 2


def test_a_persons_legs_are_not_a_can():
    """Figure 4-18 (top): no can in a picture of a person's legs."""
    for x, y in ((1.0, 0.0), (1.3, 0.2), (1.6, -0.1), (1.9, 0.0)):
        rep = find_cans(sweep(person(x, y, with_torso=True), (0.0, 0.0, 0.0), seed=5))
        assert rep.seen == 0, (x, y)


def test_bare_leg_columns_are_too_slender_to_be_cans():
    """Legs as the scenario loader gives them (no torso): tops visible, but tall."""
    for x in (0.9, 1.1, 1.3, 1.6):
        rep = find_cans(sweep(person(x, 0.0), (0.0, 0.0, 0.0), seed=5))
        assert rep.seen == 0, x
        assert all(c.aspect > 3.4 for c in rep.rejected)


def test_an_object_wider_than_a_can_is_dropped_as_it_nears():
    """§4.3: a printer-sized box is can-shaped far away but its top outgrows 40 px."""
    def widths(x: float) -> list[int]:
        h = 0.74
        scene = [*table(0.3, 2.8, -1.0, 1.0, h), box("wide", "box", x, -0.1, x + 0.15, 0.1, h, h + 0.12, LIGHT)]
        rep = find_cans(sweep(scene, (0.0, 0.0, 0.0), seed=0))
        return [c.width for c in ([rep.best] if rep.best else []) + list(rep.rejected)]

    assert any(w >= 20 for w in widths(1.85))     # ~6 ft: a candidate
    assert widths(0.8) == []                      # ~2.5 ft: too wide to be a top


def test_can_alone_in_an_empty_room_and_nothing_when_absent():
    scene = [*table(0.3, 2.8, -1.0, 1.0, 0.74)]
    assert find_cans(sweep(scene, (0.0, 0.0, 0.0), seed=0)).seen == 0
    scene.append(can(STRIPER_X + 1.2 + CAN_R, 0.0, 0.74))
    assert find_cans(sweep(scene, (0.0, 0.0, 0.0), seed=0)).seen == 1


def test_images_render(tmp_path):
    out = tmp_path / "bench.png"
    rep = render_striper_image(cluttered_bench(), (0.0, 0.0, 0.0), out, seed=3)
    assert out.stat().st_size > 5000 and rep.seen == 1
    regions = tmp_path / "regions.png"
    plot_hand_regions(regions)
    assert regions.stat().st_size > 5000
