"""The shared geometric vocabulary of the world: everything solid is a vertical prism.

Every model that looks at the scene (the IR rings, the laser striper, the arm's side
view) reads the same list of `Solid`s, so a table is seen consistently by all of them:
its legs are solids from the floor to the underside of the top, its top is a thin solid
high above the bottom IR ring.  Units are SI (metres, radians) inside the world;
inches and degrees appear only at the edges where TR 1151 quotes them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

INCH = 0.0254  # metres
FOOT = 12 * INCH


@dataclass(frozen=True)
class Material:
    """Surface optics that the IR rings and the striper care about.

    albedo: fraction of light returned (light wood ~0.7, dark ~0.3, black ~0.05).
    glossy: specular surfaces return little light off-normal (striper drop-outs,
            highlight streaks).
    top_glossy: the top face alone is specular (soda-can lids): no diffuse return
            from above for the striper or the hand IRs.
    """

    albedo: float = 0.6
    glossy: bool = False
    top_glossy: bool = False  # only the upward face is specular (a can's lid, §3.2, §4.2)


LIGHT = Material(0.7)
DARK = Material(0.3)
BLACK = Material(0.05)
CAN_ALUMINIUM = Material(0.6, top_glossy=True)  # painted side, shiny lid
CAN_MASS = 0.03  # kg: an empty soda can


@dataclass(frozen=True)
class Solid:
    """A vertical prism: a footprint (polygon or circle) swept from z_bottom to z_top.

    footprint: polygon vertices [(x, y), ...] counter-clockwise in metres, or None
               for a circle (then `center` and `radius` are used).
    kind:      what it is ("wall", "door", "box", "table-top", "table-leg", "can",
               "leg", ...) for display and for tests; models never branch on it
               except where TR 1151 says a sensor does (none do).
    """

    name: str
    kind: str
    z_bottom: float
    z_top: float
    material: Material = field(default_factory=Material)
    footprint: tuple[tuple[float, float], ...] | None = None
    center: tuple[float, float] | None = None
    radius: float | None = None

    @property
    def is_circle(self) -> bool:
        return self.footprint is None


# ----------------------------------------------------------------------------- geometry
# Small 2-D predicates over footprints, for the scenario validator and the generator.
Point = tuple[float, float]


def _axes(poly: tuple[Point, ...]) -> list[Point]:
    out = []
    for i in range(len(poly)):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
        d = math.hypot(x1 - x0, y1 - y0)
        if d > 1e-12:
            out.append(((y1 - y0) / d, (x0 - x1) / d))
    return out


def _project(poly: tuple[Point, ...], ax: Point) -> tuple[float, float]:
    vals = [p[0] * ax[0] + p[1] * ax[1] for p in poly]
    return min(vals), max(vals)


def nearest_on_polygon(p: Point, poly: tuple[Point, ...]) -> tuple[float, Point]:
    """(distance, nearest point) from p to a polygon's boundary."""
    best = (math.inf, p)
    for i in range(len(poly)):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
        ex, ey = x1 - x0, y1 - y0
        L = ex * ex + ey * ey
        u = 0.0 if L == 0 else min(1.0, max(0.0, ((p[0] - x0) * ex + (p[1] - y0) * ey) / L))
        q = (x0 + u * ex, y0 + u * ey)
        d = math.dist(p, q)
        if d < best[0]:
            best = (d, q)
    return best


def inside_polygon(p: Point, poly: tuple[Point, ...]) -> bool:
    """Point in a convex polygon (either winding)."""
    sign = 0.0
    for i in range(len(poly)):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % len(poly)]
        c = (x1 - x0) * (p[1] - y0) - (y1 - y0) * (p[0] - x0)
        if abs(c) < 1e-12:
            continue
        if sign and (c > 0) != (sign > 0):
            return False
        sign = c
    return True


def signed_distance(p: Point, s: Solid) -> float:
    """Distance from p to the solid's footprint; negative inside it."""
    if s.is_circle:
        return math.dist(p, s.center) - s.radius
    d, _ = nearest_on_polygon(p, s.footprint)
    return -d if inside_polygon(p, s.footprint) else d


def penetration(a: Solid, b: Solid) -> float:
    """How deep the footprints of two solids overlap (m; <= 0: they do not), by the
    separating-axis test; the vertical extents are not considered."""
    if a.is_circle and b.is_circle:
        return a.radius + b.radius - math.dist(a.center, b.center)
    if a.is_circle or b.is_circle:
        c, poly = (a, b.footprint) if a.is_circle else (b, a.footprint)
        return c.radius - signed_distance(c.center, Solid("", "", 0, 0, footprint=poly))
    depth = math.inf
    for ax in _axes(a.footprint) + _axes(b.footprint):
        lo1, hi1 = _project(a.footprint, ax)
        lo2, hi2 = _project(b.footprint, ax)
        depth = min(depth, min(hi1, hi2) - max(lo1, lo2))
        if depth <= 0:
            return depth
    return depth
