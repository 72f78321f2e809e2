"""The shared geometric vocabulary of the world: everything solid is a vertical prism.

Every model that looks at the scene (the IR rings, the laser striper, the arm's side
view) reads the same list of `Solid`s, so a table is seen consistently by all of them:
its legs are solids from the floor to the underside of the top, its top is a thin solid
high above the bottom IR ring.  Units are SI (metres, radians) inside the world;
inches and degrees appear only at the edges where TR 1151 quotes them.
"""
from __future__ import annotations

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
