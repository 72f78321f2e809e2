"""A robot description file (world/robots/herbert.toml): the body's device parameters.

The same file carries the circuit binding ([sensors], [actuators]), which
`herbertc.runtime.binding` reads; this module reads only the hardware sections.
"""
from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .base import BaseSpec
from .compass import CompassSpec
from .errors import ScenarioError, from_toml_error
from .infrared import BOTTOM, TOP, RingSpec
from .reader import TomlReader

HERBERT = Path(__file__).with_name("robots") / "herbert.toml"


@dataclass(frozen=True)
class RobotSpec:
    name: str = "herbert"
    base: BaseSpec = field(default_factory=BaseSpec)
    rings: tuple[RingSpec, ...] = (BOTTOM, TOP)
    compass: CompassSpec = field(default_factory=CompassSpec)
    path: str = "<default>"

    def ring(self, name: str) -> RingSpec:
        return next(r for r in self.rings if r.name == name)


_ROBOT_SECTIONS = {"robot", "base", "ir", "compass", "sensors", "actuators"}


def read_toml(path: str | Path) -> tuple[dict, TomlReader]:
    path = str(path)
    try:
        source = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(path, f"cannot read robot file: {e.strerror}") from None
    try:
        return tomllib.loads(source), TomlReader(path, source)
    except tomllib.TOMLDecodeError as e:
        raise from_toml_error(path, e, source) from None


def load_robot(path: str | Path = HERBERT) -> RobotSpec:
    data, r = read_toml(path)
    for k in data:
        if k not in _ROBOT_SECTIONS:
            raise r.fail(k, "unknown section", hint="sections: " + ", ".join(sorted(_ROBOT_SECTIONS)))
    head = r.table(data.get("robot", {}), "robot", {"name"})
    b = r.table(data.get("base", {}), "base", {
        "diameter", "height", "mass", "forward_speed", "back_speed", "accel", "turn_speed", "turn_accel",
        "command_rate", "breakaway", "backlash", "stall_time", "stall_ratio"})
    d = BaseSpec()
    base = BaseSpec(
        diameter=r.length(b["diameter"], "base.diameter") if "diameter" in b else d.diameter,
        height=r.length(b["height"], "base.height") if "height" in b else d.height,
        mass=r.number(b, "base", "mass", d.mass, 1.0),
        forward_speed=r.speed(b["forward_speed"], "base.forward_speed") if "forward_speed" in b else d.forward_speed,
        back_speed=r.speed(b["back_speed"], "base.back_speed") if "back_speed" in b else d.back_speed,
        accel=r.acceleration(b["accel"], "base.accel") if "accel" in b else d.accel,
        turn_speed=r.angular_speed(b["turn_speed"], "base.turn_speed") if "turn_speed" in b else d.turn_speed,
        turn_accel=(r.angular_acceleration(b["turn_accel"], "base.turn_accel")
                    if "turn_accel" in b else d.turn_accel),
        command_period=(1.0 / r.frequency(b["command_rate"], "base.command_rate")
                        if "command_rate" in b else d.command_period),
        breakaway=r.time(b["breakaway"], "base.breakaway") if "breakaway" in b else d.breakaway,
        backlash=r.angle(b["backlash"], "base.backlash") if "backlash" in b else d.backlash,
        stall_time=r.time(b["stall_time"], "base.stall_time") if "stall_time" in b else d.stall_time,
        stall_ratio=r.number(b, "base", "stall_ratio", d.stall_ratio, 0.0, 1.0))
    ir = r.table(data.get("ir", {}), "ir", {"bottom", "top"})
    rings = []
    for default in (BOTTOM, TOP):
        key = f"ir.{default.name}"
        t = r.table(ir.get(default.name, {}), key, {
            "count", "height", "range", "range_spread", "misalign", "dead", "blocked", "beam_width", "rays",
            "threshold_ratio", "false_rate", "noise", "offset"})
        count = int(r.number(t, key, "count", default.count, 1, 64))
        rings.append(dataclasses.replace(
            default, count=count,
            height=r.length(t["height"], f"{key}.height") if "height" in t else default.height,
            range=r.length(t["range"], f"{key}.range") if "range" in t else default.range,
            range_spread=r.number(t, key, "range_spread", default.range_spread, 0.0, 1.0),
            misalign=r.angle(t["misalign"], f"{key}.misalign") if "misalign" in t else default.misalign,
            dead=r.indices(t, key, "dead", count) if "dead" in t else default.dead,
            blocked=r.indices(t, key, "blocked", count) if "blocked" in t else default.blocked,
            beam_width=r.angle(t["beam_width"], f"{key}.beam_width") if "beam_width" in t else default.beam_width,
            rays=int(r.number(t, key, "rays", default.rays, 1, 15)),
            threshold_ratio=r.number(t, key, "threshold_ratio", default.threshold_ratio, 1.01),
            false_rate=r.number(t, key, "false_rate", default.false_rate, 0.0),
            noise=r.number(t, key, "noise", default.noise, 0.0, 0.5),
            offset=r.angle(t["offset"], f"{key}.offset") if "offset" in t else default.offset))
    c = r.table(data.get("compass", {}), "compass", {"bits", "field_amplitude", "skew", "noise", "settle"})
    dc = CompassSpec()
    compass = dataclasses.replace(
        dc, bits=int(r.number(c, "compass", "bits", dc.bits, 1, 16)),
        field_amplitude=(r.angle(c["field_amplitude"], "compass.field_amplitude")
                         if "field_amplitude" in c else dc.field_amplitude),
        skew=r.angle(c["skew"], "compass.skew") if "skew" in c else dc.skew,
        noise=r.angle(c["noise"], "compass.noise") if "noise" in c else dc.noise,
        settle=r.time(c["settle"], "compass.settle") if "settle" in c else dc.settle)
    return RobotSpec(str(head.get("name", "herbert")), base, tuple(rings), compass, str(path))
