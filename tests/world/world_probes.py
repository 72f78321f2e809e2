"""Shared helpers for the world tests: tiny scenarios from TOML text, and probes that
measure a sensor the way TR 1151's figures were measured."""
from __future__ import annotations

import dataclasses
import math

from herbertc.world.infrared import IRRing, RingSlice, RingSpec
from herbertc.world.scenario import Scenario, parse_scenario
from herbertc.world.solids import Material, Solid

WHITE = Material(0.9)  # TR 1151's "standard 8.5 x 11 piece of white paper"


def scenario(body: str, seed: int = 1, start: str = '{ x = "0 m", y = "0 m", heading = "0 deg" }') -> Scenario:
    return parse_scenario(f"[scenario]\nseed = {seed}\n[robot]\nstart = {start}\n{body}", "<test>")


def quiet(spec: RingSpec, **kw) -> RingSpec:
    """A ring without per-reading noise or false triggers, so a probe measures geometry."""
    return dataclasses.replace(spec, noise=0.0, false_rate=0.0, **kw)


def panel(center: tuple[float, float], normal_angle: float, length: float = 1.0,
          material: Material = WHITE, z: tuple[float, float] = (0.0, 2.0), name: str = "panel") -> Solid:
    """A thin flat target whose face normal points along normal_angle."""
    nx, ny = math.cos(normal_angle), math.sin(normal_angle)
    tx, ty = -ny, nx
    h, t = length / 2, 0.002
    cx, cy = center
    pts = ((cx - tx * h - nx * t, cy - ty * h - ny * t), (cx + tx * h - nx * t, cy + ty * h - ny * t),
           (cx + tx * h, cy + ty * h), (cx - tx * h, cy - ty * h))
    return Solid(name, "box", z[0], z[1], material, footprint=pts)


def detection_range(ring: IRRing, i: int, incidence: float = 0.0, material: Material = WHITE,
                    level: int = 1) -> float:
    """Largest distance along sensor i's beam at which a panel still reads >= level
    (bisection; the robot at the origin facing east)."""
    phi = ring.bearings[i] + ring.misalignment[i]
    ox, oy = ring.body_radius * math.cos(ring.bearings[i]), ring.body_radius * math.sin(ring.bearings[i])

    def seen(d: float) -> bool:
        c = (ox + d * math.cos(phi), oy + d * math.sin(phi))
        sl = RingSlice.cut([panel(c, phi + math.pi + incidence, 0.3, material)], ring.spec.height)
        return ring.read(0.0, 0.0, 0.0, sl)[i] >= level

    lo, hi = 0.005, 3.0
    if not seen(lo):
        return 0.0
    for _ in range(30):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if seen(mid) else (lo, mid)
    return lo


