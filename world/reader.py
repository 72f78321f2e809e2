"""Typed, validated access to parsed TOML: every error names its key path and line."""
from __future__ import annotations

import dataclasses
import math
from typing import Any

from .errors import ScenarioError, locate_key
from .solids import BLACK, DARK, LIGHT, Material
from .units import (ANGLE, ANGULAR_ACCELERATION, ANGULAR_SPEED, ACCELERATION, FREQUENCY, LENGTH, SPEED,
                    TIME, parse_quantity)

Point = tuple[float, float]
MATERIALS = {"light": LIGHT, "white": Material(0.9), "dark": DARK, "black": BLACK}


class TomlReader:
    """Typed access to the parsed TOML with errors that name the key path and line."""

    def __init__(self, path: str, source: str) -> None:
        self.path, self.source = path, source

    def fail(self, key: str, message: str, hint: str | None = None) -> ScenarioError:
        pos = locate_key(self.source, key) or (None, None)
        return ScenarioError(self.path, f"{key}: {message}", pos[0], pos[1], hint, self.source)

    def table(self, data: Any, key: str, allowed: set[str], required: set[str] = frozenset()) -> dict:
        if not isinstance(data, dict):
            raise self.fail(key, f"expected a table, got {type(data).__name__}")
        for k in data:
            if k not in allowed:
                raise self.fail(f"{key}.{k}", "unknown key",
                                hint="allowed keys here: " + ", ".join(sorted(allowed)))
        for k in sorted(required):
            if k not in data:
                raise self.fail(key, f"missing required key '{k}'")
        return data

    def array(self, data: dict, name: str) -> list:
        v = data.get(name, [])
        if not isinstance(v, list):
            raise self.fail(name, f"expected an array of tables ([[{name}]])")
        return v

    def quantity(self, v: Any, key: str, units: dict[str, float], what: str, example: str) -> float:
        q = parse_quantity(v, units)
        if q is None:
            got = f"the bare number {v!r}" if isinstance(v, (int, float)) else repr(v)
            raise self.fail(key, f"expected {what} such as \"{example}\", got {got}",
                            hint="units: " + ", ".join(u for u in units if u.isalpha() or "/" in u))
        return q

    def length(self, v: Any, key: str, positive: bool = True) -> float:
        q = self.quantity(v, key, LENGTH, "a length", "26 in")
        if positive and q <= 0:
            raise self.fail(key, f"must be positive, got {v!r}")
        return q

    def angle(self, v: Any, key: str) -> float:
        return self.quantity(v, key, ANGLE, "an angle", "30 deg")

    def speed(self, v: Any, key: str) -> float:
        q = self.quantity(v, key, SPEED, "a speed", "1.2 m/s")
        if q < 0:
            raise self.fail(key, f"must not be negative, got {v!r}")
        return q

    def time(self, v: Any, key: str) -> float:
        q = self.quantity(v, key, TIME, "a duration", "60 s")
        if q < 0:
            raise self.fail(key, f"must not be negative, got {v!r}")
        return q

    def point(self, v: Any, key: str) -> Point:
        if isinstance(v, dict) and set(v) == {"x", "y"}:
            return self.length(v["x"], f"{key}.x", False), self.length(v["y"], f"{key}.y", False)
        if not (isinstance(v, list) and len(v) == 2):
            raise self.fail(key, f"expected a point such as [\"3 ft\", \"10 in\"], got {v!r}")
        return self.length(v[0], f"{key}[0]", False), self.length(v[1], f"{key}[1]", False)

    def size(self, v: Any, key: str) -> Point:
        if not (isinstance(v, list) and len(v) == 2):
            raise self.fail(key, f"expected [width, depth] such as [\"2 ft\", \"18 in\"], got {v!r}")
        return self.length(v[0], f"{key}[0]"), self.length(v[1], f"{key}[1]")

    def pose(self, v: Any, key: str) -> tuple[float, float, float]:
        """{x, y, heading} -> (x m, y m, heading rad)."""
        t = self.table(v, key, {"x", "y", "heading"}, {"x", "y"})
        return (self.length(t["x"], f"{key}.x", False), self.length(t["y"], f"{key}.y", False),
                self.angle(t.get("heading", "0 deg"), f"{key}.heading"))

    def material(self, t: dict, key: str, default: Material) -> Material:
        m = t.get("material")
        finish = t.get("finish", "glossy" if default.glossy else "matte")
        if finish not in ("matte", "glossy"):
            raise self.fail(f"{key}.finish", f"expected \"matte\" or \"glossy\", got {finish!r}")
        if m is None:
            albedo = default.albedo
        elif isinstance(m, str) and m in MATERIALS:
            albedo = MATERIALS[m].albedo
        elif isinstance(m, (int, float)) and not isinstance(m, bool) and 0.0 <= m <= 1.0:
            albedo = float(m)
        else:
            raise self.fail(f"{key}.material", f"expected {', '.join(MATERIALS)} or an albedo 0..1, got {m!r}")
        return dataclasses.replace(default, albedo=albedo, glossy=finish == "glossy")

    def name(self, t: dict, key: str, kind: str, i: int) -> str:
        v = t.get("name", f"{kind}{i}")
        if not isinstance(v, str) or not v:
            raise self.fail(f"{key}.name", f"expected a non-empty string, got {v!r}")
        return v

    def choice(self, t: dict, key: str, k: str, options: tuple[str, ...], default: str) -> str:
        v = t.get(k, default)
        if v not in options:
            raise self.fail(f"{key}.{k}", f"expected one of {', '.join(map(repr, options))}, got {v!r}")
        return v

    def frequency(self, v: Any, key: str) -> float:
        q = self.quantity(v, key, FREQUENCY, "a frequency", "10 Hz")
        if q <= 0:
            raise self.fail(key, f"must be positive, got {v!r}")
        return q

    def angular_speed(self, v: Any, key: str) -> float:
        return self.quantity(v, key, ANGULAR_SPEED, "an angular speed", "25 deg/s")

    def acceleration(self, v: Any, key: str) -> float:
        return self.quantity(v, key, ACCELERATION, "an acceleration", "0.4 m/s2")

    def angular_acceleration(self, v: Any, key: str) -> float:
        return self.quantity(v, key, ANGULAR_ACCELERATION, "an angular acceleration", "250 deg/s2")

    def number(self, t: dict, key: str, k: str, default: float, lo: float = 0.0, hi: float = math.inf) -> float:
        v = t.get(k, default)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not lo <= v <= hi:
            raise self.fail(f"{key}.{k}", f"expected a number in [{lo}, {hi}], got {v!r}")
        return float(v)

    def indices(self, t: dict, key: str, k: str, n: int) -> tuple[int, ...]:
        v = t.get(k, [])
        if not isinstance(v, list) or not all(isinstance(i, int) and not isinstance(i, bool) and 0 <= i < n for i in v):
            raise self.fail(f"{key}.{k}", f"expected a list of sensor indices 0..{n - 1}, got {v!r}")
        return tuple(sorted(set(v)))
