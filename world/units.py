"""Quantities with units, as written in world files: "26 in", "2 ft", "0.5 m", "30 deg"."""
from __future__ import annotations

import math
import re

from .solids import FOOT, INCH

LENGTH = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": INCH, "inch": INCH, "inches": INCH,
          '"': INCH, "ft": FOOT, "foot": FOOT, "feet": FOOT, "'": FOOT}
ANGLE = {"deg": math.pi / 180, "degrees": math.pi / 180, "°": math.pi / 180, "rad": 1.0}
SPEED = {f"{u}/s": f for u, f in (("m", 1.0), ("cm", 0.01), ("in", INCH), ("ft", FOOT))}
TIME = {"s": 1.0, "ms": 0.001, "min": 60.0}

_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S+)\s*$")


def parse_quantity(text: object, units: dict[str, float]) -> float | None:
    """SI value of `text` if it is a string "<number> <unit>" with a unit from `units`."""
    if not isinstance(text, str):
        return None
    m = _QUANTITY.match(text)
    if not m or m.group(2) not in units:
        return None
    return float(m.group(1)) * units[m.group(2)]
FREQUENCY = {"Hz": 1.0, "kHz": 1000.0}
ANGULAR_SPEED = {"deg/s": math.pi / 180, "rad/s": 1.0}
ACCELERATION = {f"{u}/s2": f for u, f in (("m", 1.0), ("cm", 0.01), ("in", INCH), ("ft", FOOT))}
ANGULAR_ACCELERATION = {"deg/s2": math.pi / 180, "rad/s2": 1.0}
