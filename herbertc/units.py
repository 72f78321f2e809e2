"""Units: durations to ticks, rates to Hz, lengths and angles to a sensor's counts."""
from __future__ import annotations

import math
from fractions import Fraction

TIME = {"ms": Fraction(1, 1000), "s": Fraction(1), "min": Fraction(60)}
FREQ = {"Hz": Fraction(1)}
LENGTH = {"in": Fraction(254, 10000), "ft": Fraction(3048, 10000), "m": Fraction(1),
          "cm": Fraction(1, 100), "mm": Fraction(1, 1000)}
ANGLE = {"deg": Fraction(math.pi) / 180, "rad": Fraction(1)}


def dimension(unit: str) -> str | None:
    for dim, table in (("time", TIME), ("frequency", FREQ), ("length", LENGTH), ("angle", ANGLE)):
        if unit in table:
            return dim
    return None


def si(value: Fraction, unit: str) -> Fraction:
    for table in (TIME, FREQ, LENGTH, ANGLE):
        if unit in table:
            return value * table[unit]
    raise KeyError(unit)


def round_half_up(x: Fraction) -> int:
    return math.floor(x + Fraction(1, 2))


def to_ticks(seconds: Fraction, clock_hz: Fraction) -> tuple[int, Fraction]:
    """(ticks rounded to nearest, exact ticks) for a duration."""
    exact = seconds * clock_hz
    return round_half_up(exact), exact


def parse_quantity(text: str) -> tuple[Fraction, str] | None:
    """'1.5s', '200 ms', '3 in' -> (value, unit); None when it is not one."""
    t = text.strip()
    i = len(t)
    while i > 0 and t[i - 1].isalpha():
        i -= 1
    num, unit = t[:i].strip(), t[i:]
    if not unit or dimension(unit) is None:
        return None
    try:
        return Fraction(num), unit
    except (ValueError, ZeroDivisionError):
        return None
