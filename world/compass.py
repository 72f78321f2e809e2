"""The flux-gate compass (§5.1, figure 5-4): locally consistent, globally not.

Error model, all from the compass's own Generator (seeded [seed, COMPASS_COMPONENT]):
  * a smooth distortion field over the floor (building steel, rebar): a sum of a few
    long-wavelength plane waves, so nearby readings agree ("locally consistent to
    about 3 bits") while the error wanders across the building;
  * a heading-dependent term with a 2-theta component, so the perceived cardinal
    directions are not orthogonal (the thin lines in figure 5-4);
  * iron regions (scenario [[iron]]) pulling the reading by up to their strength,
    falling off as a Gaussian of their radius;
  * the total clipped to +-44 deg: "never deviates more than 45 degrees";
  * a little reading noise, and a first-order settling lag of ~0.1 s.

Output: the perceived heading as a compass bearing, clockwise from north, quantised to
`bits` bits: code = round(bearing / 360 * 2**bits) mod 2**bits (8 bits: 1.4 deg/count;
north 0, east 64, south 128, west 192).  A narrower port gets the top bits.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .scenario import IronRegion

COMPASS_COMPONENT = 200
LIMIT = math.radians(44)


@dataclass(frozen=True)
class CompassSpec:
    bits: int = 8
    field_amplitude: float = math.radians(12)  # per plane wave (3 of them)
    wavelength: tuple[float, float] = (8.0, 20.0)  # m: long enough to be locally consistent
    skew: float = math.radians(6)  # heading-dependent error (non-orthogonal cardinals)
    noise: float = math.radians(1.0)
    settle: float = 0.1  # s to settle after a step (3 time constants)
    height: float = 0.61  # 24" up, above the floor's rebar (documentation only)


class Compass:
    def __init__(self, spec: CompassSpec, iron: list[IronRegion], seed: int) -> None:
        self.spec = spec
        self.iron = iron
        g = np.random.default_rng([seed, COMPASS_COMPONENT])
        self.rng = g
        k = 3
        lam = g.uniform(*spec.wavelength, k)
        ang = g.uniform(0, 2 * math.pi, k)
        self.kx, self.ky = 2 * math.pi / lam * np.cos(ang), 2 * math.pi / lam * np.sin(ang)
        self.phase = g.uniform(0, 2 * math.pi, k)
        self.amp = spec.field_amplitude * g.uniform(0.5, 1.0, k)
        self.skew_phase = g.uniform(0, 2 * math.pi, 2)
        self.reset()

    def reset(self) -> None:
        self._vec: tuple[float, float] | None = None
        self._t: float | None = None

    def error(self, x: float, y: float, heading: float) -> float:
        """Deterministic part of the perceived-minus-true heading (rad, counter-clockwise)."""
        e = float(np.sum(self.amp * np.sin(self.kx * x + self.ky * y + self.phase)))
        e += self.spec.skew * (math.sin(heading + self.skew_phase[0]) + math.sin(2 * heading + self.skew_phase[1]))
        for r in self.iron:
            d2 = (x - r.center[0]) ** 2 + (y - r.center[1]) ** 2
            e += r.strength * math.exp(-d2 / (r.radius * r.radius))
        return max(-LIMIT, min(LIMIT, e))

    def perceived(self, x: float, y: float, heading: float) -> float:
        """Instantaneous perceived heading (rad, CCW from east) with reading noise;
        the noise too stays inside TR 1151's 45 degree bound."""
        e = self.error(x, y, heading) + self.spec.noise * float(self.rng.standard_normal())
        return heading + max(-LIMIT, min(LIMIT, e))

    def read(self, t: float, x: float, y: float, heading: float, bits: int | None = None) -> int:
        """Sample the (settling) compass at time t; returns the bearing code."""
        h = self.perceived(x, y, heading)
        c, s = math.cos(h), math.sin(h)
        if self._vec is None:
            self._vec = (c, s)
        else:
            dt = max(0.0, t - (self._t or 0.0))
            a = 1.0 - math.exp(-dt / (self.spec.settle / 3))
            self._vec = (self._vec[0] + a * (c - self._vec[0]), self._vec[1] + a * (s - self._vec[1]))
        self._t = t
        return bearing_code(math.atan2(self._vec[1], self._vec[0]), bits or self.spec.bits)


def bearing_code(heading: float, bits: int) -> int:
    """Heading (rad, CCW from east) -> compass bearing code (clockwise from north)."""
    bearing = (90.0 - math.degrees(heading)) % 360.0
    n = 1 << bits
    return int(round(bearing / 360.0 * n)) % n


def code_to_heading(code: int, bits: int) -> float:
    """Inverse of bearing_code: the heading (rad, CCW from east) a code stands for."""
    return math.radians(90.0 - code * 360.0 / (1 << bits))
