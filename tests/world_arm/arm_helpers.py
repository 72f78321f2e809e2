"""Shared set-ups for the arm and hand tests."""
from __future__ import annotations

from herbertc.world.solids import CAN_ALUMINIUM, INCH, LIGHT, Solid
from herbertc.world.workspace import BODY_RADIUS

TABLE_H = 28.0 * INCH
CAN_R = 1.3 * INCH
CAN_H = 4.83 * INCH


def table(near_u: float = 10.0 * INCH, far_u: float = 60.0 * INCH, height: float = TABLE_H) -> Solid:
    """A table top spanning u in [near_u, far_u] for a robot at the origin facing +x."""
    x0, x1 = BODY_RADIUS + near_u, BODY_RADIUS + far_u
    return Solid("table", "table-top", height - 1.0 * INCH, height, LIGHT,
                 footprint=((x0, -0.6), (x1, -0.6), (x1, 0.6), (x0, 0.6)))


def can_at(u: float, w: float = 0.0, z: float = TABLE_H) -> Solid:
    return Solid("can", "can", z, z + CAN_H, CAN_ALUMINIUM, center=(BODY_RADIUS + u, w), radius=CAN_R)


def wall_at(u: float) -> Solid:
    x = BODY_RADIUS + u
    return Solid("wall", "wall", 0.0, 2.0, LIGHT, footprint=((x, -1.0), (x + 0.1, -1.0), (x + 0.1, 1.0), (x, 1.0)))
