"""Quantities with units, as written in world files: "26 in", "2 ft", "0.5 m", "30 deg"."""
from __future__ import annotations

import math
import re

from herbertc import units as _hb

from .solids import FOOT, INCH

# the compiler's unit tables (one definition), plus the spellings world files allow
LENGTH = {k: float(v) for k, v in _hb.LENGTH.items()} | {"ft": FOOT, "inch": INCH, "inches": INCH, '"': INCH,
                                                         "foot": FOOT, "feet": FOOT, "'": FOOT}
ANGLE = {k: float(v) for k, v in _hb.ANGLE.items()} | {"degrees": math.pi / 180, "°": math.pi / 180}
SPEED = {f"{u}/s": f for u, f in (("m", 1.0), ("cm", 0.01), ("in", INCH), ("ft", FOOT))}
TIME = {k: float(v) for k, v in _hb.TIME.items()}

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
