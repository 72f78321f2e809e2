"""The navigation experiments of TR 1151 chapter 5 (figures 5-15 and 5-16), on
circuits/navigation.hb in world/scenarios/course.toml and door.toml.

The course's three experiments (contacts, the narrow corridor, wall following) run the
same kind of trial and take the same measures; each judges success by its own
predicate.  The definitions are those docs/navigation.md gives.
"""
from __future__ import annotations

import math
import os
from functools import lru_cache

import numpy as np

from .registry import Experiment, Paper, register
from .trial import WorldRun

FT = 0.3048
INCH = 0.0254
RADIUS = 9 * INCH  # Herbert is an 18" disc
# NAV_CIRCUIT: a copy of the circuit to measure instead (docs/navigation.md's tuning log)
CIRCUIT = os.environ.get("NAV_CIRCUIT", "circuits/navigation.hb")

# TR 1151's tactical navigation trials come after §5.3 in the stored text, whose section
# heading (§5.4) was lost; the figures are 5-15 and 5-16.
EXPERIMENTS_SECTION = "TR 1151 §5.4 (experiments)"


# ------------------------------------------------------------------------------ geometry
@lru_cache(maxsize=None)
def _edges(scenario: str) -> np.ndarray:
    """Every edge of every solid the robot can bump into (x0, y0, x1, y1)."""
    from herbertc.world.scenario import load_scenario
    sc = load_scenario(scenario_path_of(scenario))
    edges = []
    for s in sc.static_solids():
        p = s.footprint
        if s.is_circle or s.z_bottom > 1.2 or p is None:
            continue
        edges += [(*p[k], *p[(k + 1) % len(p)]) for k in range(len(p))]
    return np.array(edges)


def scenario_path_of(scenario: str):
    from .registry import scenarios_dir
    return scenarios_dir() / scenario


def clearance(scenario: str, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Distance from the robot's rim to the nearest solid, per sample (m)."""
    e = _edges(scenario)
    x0, y0, x1, y1 = (e[:, k][None, :] for k in range(4))
    px, py = x[:, None], y[:, None]
    ex, ey = x1 - x0, y1 - y0
    u = np.clip(((px - x0) * ex + (py - y0) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
    d = np.hypot(px - (x0 + u * ex), py - (y0 + u * ey))
    return d.min(axis=1) - RADIUS


# ------------------------------------------------------------------------------ measures
NARROW = (22 * FT + 0.3, 26 * FT - 0.1)  # y range of the 3.5 ft corridor (walls at x = 0 and 3.5 ft)
NARROW_X = (0.0 + 2 * INCH, 3.5 * FT - 2 * INCH)  # faces of the two walls


def course_measures(r: WorldRun) -> dict:
    """contacts; the clearance to the nearest wall while following (moving, a wall within
    2 ft): mean and standard deviation in inches, and the fraction of the run spent so;
    the mean |lateral offset| from the narrow corridor's centreline and the samples
    taken there; the least clearance of the run."""
    c = clearance("course.toml", r.x, r.y) / INCH
    moving = np.r_[False, np.hypot(np.diff(r.x), np.diff(r.y)) > 0.005 * (r.t[1] - r.t[0]) * 20]
    follow = moving & (c < 24)
    fc = c[follow]
    inside = (r.y > NARROW[0]) & (r.y < NARROW[1]) & (r.x > NARROW_X[0]) & (r.x < NARROW_X[1])
    centre = (NARROW_X[0] + NARROW_X[1]) / 2
    off = np.abs(r.x[inside] - centre) / INCH
    return {"contacts": r.contacts,
            "follow_mean_in": float(np.mean(fc)) if len(fc) else math.nan,
            "follow_spread_in": float(np.std(fc)) if len(fc) else math.nan,
            "following_frac": float(follow.mean()),
            "corridor_offset_in": float(np.mean(off)) if len(off) else None,
            "corridor_samples": int(inside.sum()),
            "min_clearance_in": float(c.min())}


DOOR_Y = 8 * FT          # the dividing wall's centreline
DOOR_X = (7 * FT - 13 * INCH, 7 * FT + 13 * INCH)  # the 26" opening


def door_passed(r: WorldRun) -> bool:
    """Passed: the robot's centre crossed the dividing wall's line inside the opening and
    got its whole body into the north room (rim beyond the wall's far face)."""
    north = r.y > DOOR_Y + 2 * INCH + RADIUS
    if not north.any():
        return False
    k = int(np.argmax(north))
    crossed = np.nonzero((r.y[:k] < DOOR_Y) & np.r_[r.y[1:k + 1] >= DOOR_Y])[0]
    return bool(len(crossed)) and all(DOOR_X[0] < r.x[j] < DOOR_X[1] for j in crossed[-1:])


def door_measures(r: WorldRun) -> dict:
    return {"passed": door_passed(r), "contacts": r.contacts}


def corridor_reached(m) -> bool:
    return int(m["corridor_samples"] or 0) > 20


def wall_followed(m) -> bool:
    """Following for at least 30% of the run, standing off (1–16 in) at a roughly constant
    distance (spread under 6 in)."""
    mean, spread = m["follow_mean_in"], m["follow_spread_in"]
    return (m["following_frac"] >= 0.3 and mean is not None and spread is not None
            and 1 < mean < 16 and spread < 6)


# ------------------------------------------------------------------------------ entries
_COURSE_QUOTE = ("At the beginning of the course the robot is required to make a U-turn around a line of boxes. "
                 "While the robot did stop briefly a few times, in no case was any backing up required nor did it "
                 "hit any boxes.")
_COURSE_UNITS = {"follow_mean_in": "in", "follow_spread_in": "in", "corridor_offset_in": "in",
                 "min_clearance_in": "in"}

register(Experiment(
    name="course", title="The course of figure 5-15: no contacts",
    circuit=CIRCUIT, scenario="course.toml",
    measure=course_measures, success=lambda m: m["contacts"] == 0, main_measure="contacts", worse="higher",
    paper=Paper(trials=5, successes=5, claim="no box hit, no backing up",
                source=f"{EXPERIMENTS_SECTION}, figure 5-15 (\"a composite of 5 actual runs\")", quote=_COURSE_QUOTE),
    description="U-turn round the box line, the bookcase's concave corner, the corridor as it narrows; "
                "success: not one contact in the run.",
    units=_COURSE_UNITS))

register(Experiment(
    name="corridor", title="The narrowing corridor of figure 5-15: centred",
    circuit=CIRCUIT, scenario="course.toml",
    measure=course_measures, success=lambda m: corridor_reached(m) and float(m["corridor_offset_in"] or 0) < 4,
    main_measure="corridor_offset_in", worse="higher",
    paper=Paper(trials=5, successes=None, claim="migrates toward the centerline as the corridor narrows",
                source=f"{EXPERIMENTS_SECTION}, figure 5-15",
                quote="As the corridor narrows, the robot migrates slowly toward the centerline."),
    description="success: the 3.5 ft corridor reached (over 20 samples in it) with a mean |offset| from its "
                "centreline under 4 in (a robot following one wall at its usual 8-10 in is already within "
                "2-4 in of it: docs/navigation.md).",
    units=_COURSE_UNITS))

register(Experiment(
    name="wall-following", title="Walls followed at a set distance (figure 5-10)",
    circuit=CIRCUIT, scenario="course.toml",
    measure=course_measures, success=wall_followed, main_measure="follow_spread_in", worse="higher",
    paper=Paper(trials=None, successes=None, claim="walls followed at a set distance",
                source="TR 1151 §5.2, figure 5-10",
                quote="As shown in figure 5-10, the interaction of these two levels of competence allow the robot "
                      "to follow walls at a set distance."),
    description="success: following (moving, a wall within 2 ft) for at least 30% of the run, at a mean "
                "clearance of 1-16 in with a spread under 6 in.",
    units=_COURSE_UNITS))

_DOOR_SOURCE = f"{EXPERIMENTS_SECTION}, figure 5-16 (\"a composite of 5 consecutive trials\")"

register(Experiment(
    name="door", title="The 26 in door of figure 5-16: passed",
    circuit=CIRCUIT, scenario="door.toml",
    measure=door_measures, success=lambda m: bool(m["passed"]), main_measure="contacts", worse="higher",
    paper=Paper(trials=5, successes=4, claim="went through the door", source=_DOOR_SOURCE,
                quote="Notice also that the robot chose to go through the door on only 4 out of 5 trials and "
                      "therefore violates one of the assumptions of the strategic navigation system."),
    description="success: the centre crosses the dividing wall's line inside the opening and the rim then "
                "clears the wall's far face."))

register(Experiment(
    name="door-graze", title="The 26 in door of figure 5-16: no grazing",
    circuit=CIRCUIT, scenario="door.toml",
    measure=door_measures, success=lambda m: m["contacts"] == 0, main_measure="contacts", worse="higher",
    paper=Paper(trials=5, successes=5, claim="never grazed the door frame", source=_DOOR_SOURCE,
                quote="Yet in no case did the robot graze the door frame."),
    description="success: not one contact in the run (the door leaves 4 in either side of the robot)."))
