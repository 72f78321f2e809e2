"""Scenes for the striper tests, built from `Solid`s exactly as the scenario loader will."""
from __future__ import annotations

from herbertc.world.solids import CAN_ALUMINIUM, INCH, LIGHT, Material, Solid

CAN_R = 1.3 * INCH
CAN_H = 4.83 * INCH
STRIPER_X = 4.0 * INCH  # the laser tube sits 4" ahead of the robot centre


def box(name: str, kind: str, x0: float, y0: float, x1: float, y1: float, z0: float, z1: float,
        material: Material = LIGHT) -> Solid:
    return Solid(name, kind, z0, z1, material, footprint=((x0, y0), (x1, y0), (x1, y1), (x0, y1)))


def can(x: float, y: float, z: float = 0.0, name: str = "can") -> Solid:
    return Solid(name, "can", z, z + CAN_H, CAN_ALUMINIUM, center=(x, y), radius=CAN_R)


def table(x0: float, x1: float, y0: float, y1: float, height: float = 0.74, glossy: bool = True) -> list[Solid]:
    top = box("top", "table-top", x0, y0, x1, y1, height - 0.02, height, Material(0.6, glossy))
    legs = []
    for i, (x, y) in enumerate(((x0 + 0.03, y0 + 0.03), (x1 - 0.03, y0 + 0.03), (x0 + 0.03, y1 - 0.03),
                                (x1 - 0.03, y1 - 0.03))):
        legs.append(box(f"leg{i}", "table-leg", x - 0.025, y - 0.025, x + 0.025, y + 0.025, 0.0, height - 0.02,
                        Material(0.6)))
    return [top, *legs]


def cluttered_bench(can_at: tuple[float, float] = (1.05, 0.05)) -> list[Solid]:
    """Figure 4-16: a can among clutter on a work bench."""
    h = 0.86
    scene = table(0.75, 1.45, -0.8, 0.8, height=h)
    scene.append(can(*can_at, z=h))
    # a squat box (too wide and flat), a tall bottle (too slender), a printer (too wide)
    scene.append(box("box", "box", 1.0, 0.25, 1.12, 0.40, h, h + 0.07))
    scene.append(Solid("bottle", "bottle", h, h + 0.30, Material(0.7), center=(1.10, -0.20), radius=0.035))
    scene.append(box("printer", "printer", 1.05, -0.75, 1.45, -0.35, h, h + 0.20))
    # a shiny metal pole beside the bench (highlight streak)
    scene.append(Solid("pole", "pole", 0.0, 1.2, Material(0.6, glossy=True), center=(1.5, 0.55), radius=0.02))
    return scene


def person(x: float, y: float, with_torso: bool = False, albedo: float = 0.6) -> list[Solid]:
    """Two legs as circles (what the scenario loader produces), optionally a torso."""
    m = Material(albedo)
    out = [Solid("leg-l", "leg", 0.0, 0.85, m, center=(x, y + 0.1), radius=0.065),
           Solid("leg-r", "leg", 0.0, 0.85, m, center=(x, y - 0.1), radius=0.065)]
    if with_torso:
        out.append(Solid("torso", "torso", 0.85, 1.7, m, center=(x, y), radius=0.18))
    return out
