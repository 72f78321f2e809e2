"""The scenario scenes of figures 4-16/4-17 through the striper and the LOVP chain: the
real can is the one chosen, whatever the heading (§4.4)."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from herbertc.world.lovp import Candidate, find_cans
from herbertc.world.scenario import load_scenario
from herbertc.world.solids import INCH
from herbertc.world.striper import StriperGeometry, sweep

SCENARIOS = Path(__file__).resolve().parents[2] / "world" / "scenarios"


def can_column(pose: tuple[float, float, float], xy: tuple[float, float]) -> float:
    """Scan line (column) of a world point seen from `pose`."""
    g = StriperGeometry()
    x, y, th = pose
    dx, dy = xy[0] - x, xy[1] - y
    rx, ry = math.cos(th) * dx + math.sin(th) * dy, -math.sin(th) * dx + math.cos(th) * dy
    return (g.fov_h / 2 - math.atan2(ry - g.camera[1], rx - g.camera[0])) / g.fov_h * 256


def covers(c: Candidate | None, col: float) -> bool:
    return c is not None and c.left_end - 2 <= col <= c.right_end + 2


def chosen(scenario: str, pose: tuple[float, float, float], can: str | None = None) -> tuple[bool, float]:
    sc = load_scenario(SCENARIOS / scenario)
    solids = sc.solids(0.0)
    target = next(s for s in solids if s.kind == "can" and (can is None or s.name == can))
    col = can_column(pose, target.center)
    rep = find_cans(sweep(solids, pose, seed=sc.seed))
    return covers(rep.best, col), col


@pytest.mark.parametrize("x_in", [0.0, 12.0])
def test_bench_heading_sweep_chooses_the_real_can(x_in):
    """bench.toml from its start and 12" nearer, headings -10..+10 deg: every sweep picks
    the can, never the squat box, the carton, the printer or a border-cut fragment."""
    wrong = []
    for hd in range(-10, 11):
        pose = (x_in * INCH, 0.0, math.radians(hd))
        ok, col = chosen("bench.toml", pose)
        if not ok:
            wrong.append((hd, round(col)))
    assert wrong == []


@pytest.mark.parametrize("scenario", ["clutter.toml", "shadow.toml"])
def test_clutter_scenes_choose_the_real_can(scenario):
    """Figure 4-16's printer and partly hidden bench legs, figure 4-17's can beside a
    printer: the can is chosen at every heading that keeps it in view."""
    wrong = []
    for hd in range(-8, 9, 2):
        ok, col = chosen(scenario, (0.0, 0.0, math.radians(hd)), "can")
        if 0 < col < 256 and not ok:
            wrong.append((hd, round(col)))
    assert wrong == []
