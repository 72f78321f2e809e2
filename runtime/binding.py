"""Robot binding: which world device feeds each circuit sensor, which one each actuator drives.

Format (the [sensors] / [actuators] tables of a robot file, e.g. world/robots/herbert.toml):

    [sensors]                      # circuit's flattened sensor name = device
    ir_bottom = "ir.bottom"
    "can.seen" = "striper.can"     # record fields are flattened with dots
    [actuators]
    translate = "base.translate"   # enum labels map to device commands by name ...
    rotate = { device = "base.rotate", labels = { cw = "right", ccw = "left" } }  # ... or explicitly

A graded dual bundle (`type Steer = graded { left, right }`, TR 1151 §6.4) binds the same
way, its two bundles named like labels, to a device that takes a rate (base.rotate):
the device gets d = sign(first) * L + sign(second) * R in [-1, 1] (docs/graded.md).

`bind(binding, interface, devices)` checks everything before a run -- a circuit sensor
with no device, a device nobody has, a width the device cannot fill, an enum label the
device does not understand -- and raises a `BindingError` naming both sides.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

from ..world.devices import ActuatorDevice, Device, SensorDevice
from ..world.robot import HERBERT, read_toml
from ..world.errors import locate_key
from herbertc.errors import UserError
from herbertc.suggest import did_you_mean
from herbertc.theta import pattern_turn, turn
from .interface import CircuitInterface, PortType


class BindingError(UserError):
    """A circuit and a robot that do not fit; names both sides, points at the binding's line."""

    def __init__(self, message: str, hint: str | None = None, path: str | None = None,
                 line: int | None = None, col: int | None = None, text: str | None = None) -> None:
        super().__init__(path, message, line, col, hint, text)

    def __str__(self) -> str:
        return self.format()


@dataclass(frozen=True)
class ActuatorBinding:
    device: str
    labels: Mapping[str, str] = field(default_factory=dict)  # circuit label -> device command


@dataclass(frozen=True)
class Binding:
    sensors: Mapping[str, str]
    actuators: Mapping[str, ActuatorBinding]
    path: str = "<binding>"
    source: str = ""  # the file's text, to point errors at its lines

    def error(self, message: str, key: str | None = None, hint: str | None = None) -> BindingError:
        """A BindingError located at `key` (e.g. "sensors.ir_bottom") in the binding file."""
        pos = locate_key(self.source, key) if key and self.source else None
        line, col = pos if pos else (None, None)
        if not self.path.startswith("<") and Path(self.path).resolve() == HERBERT.resolve():
            # never tell a user to edit the installed file: say how to bring their own
            own = ("this is herbertc's built-in binding for Herbert; for another circuit write your own: "
                   f"`cp {self.path} mybot.toml`, edit its [sensors] and [actuators] tables, "
                   "and run with --robot mybot.toml (docs/world.md, \"Binding a circuit to the robot\")")
            hint = f"{hint} in your copy.\n  help: {own}" if hint else own
        return BindingError(message, hint, None if self.path.startswith("<") else self.path, line, col,
                            self.source or None)

    @classmethod
    def from_mapping(cls, sensors: Mapping[str, str], actuators: Mapping[str, str | ActuatorBinding],
                     path: str = "<binding>") -> "Binding":
        acts = {k: v if isinstance(v, ActuatorBinding) else ActuatorBinding(v) for k, v in actuators.items()}
        return cls(dict(sensors), acts, path)


def load_binding(path: str | Path = HERBERT) -> Binding:
    data, r = read_toml(path)
    sensors = r.table(data.get("sensors", {}), "sensors", set(data.get("sensors", {})))
    for k, v in sensors.items():
        if not isinstance(v, str):
            raise r.fail(f"sensors.{k}", f"expected a device name such as \"ir.bottom\", got {v!r}")
    acts: dict[str, ActuatorBinding] = {}
    for k, v in r.table(data.get("actuators", {}), "actuators", set(data.get("actuators", {}))).items():
        if isinstance(v, str):
            acts[k] = ActuatorBinding(v)
            continue
        t = r.table(v, f"actuators.{k}", {"device", "labels"}, {"device"})
        labels = r.table(t.get("labels", {}), f"actuators.{k}.labels", set(t.get("labels", {})))
        if not isinstance(t["device"], str) or not all(isinstance(x, str) for x in labels.values()):
            raise r.fail(f"actuators.{k}", "device and label targets must be strings")
        acts[k] = ActuatorBinding(t["device"], dict(labels))
    return Binding(dict(sensors), acts, str(path), r.source)


def flatten(port_name: str, ptype: PortType) -> list[tuple[str, PortType]]:
    """Leaf (flattened name, type) pairs of a port: records flatten as name.field."""
    if ptype.kind == "record":
        out = []
        for fname, ftype in ptype.fields:
            out += flatten(f"{port_name}.{fname}", ftype)
        return out
    return [(port_name, ptype)]


def _type_text(t: PortType) -> str:
    if t.kind == "bit":
        return "bit"
    if t.kind in ("enum", "twowire"):
        return f"{t.kind} {{{', '.join(t.labels)}}}"
    if t.kind == "graded":
        bits = "" if t.frac == 15 else f"[{t.frac}]"
        return f"graded{bits}" + (f" {{{', '.join(t.labels)}}}" if t.labels else "")
    return f"{t.kind}{t.width}"


@dataclass(frozen=True)
class BoundSensor:
    name: str  # circuit's flattened name
    device: SensorDevice
    width: int
    rate_hz: float


@dataclass(frozen=True)
class GradedDrive:
    """A graded dual bundle's counts as the device's rate: d = s_hi * L + s_lo * R, clamped to [-1, 1]."""
    frac: int
    sign_hi: int  # the first-declared bundle (L, the counts above bit frac + 1)
    sign_lo: int

    def codes(self) -> int:
        return 1 << (2 * self.frac + 2)

    def rate(self, code: int) -> float:
        one = 1 << self.frac
        hi, lo = code >> (self.frac + 1), code & ((1 << (self.frac + 1)) - 1)
        return max(-1.0, min(1.0, (self.sign_hi * hi + self.sign_lo * lo) / one))


@dataclass(frozen=True)
class VectorDrive:
    """A vector command (TR 1151 §6.4's potential fields / theta-space) as the device's rate:
    its heading turned into a turn by herbertc.theta.turn (left up to half a turn, right
    beyond, full rate from a quarter turn off the nose; magnitude 0 is no turn).  Not in the
    seed: docs/graded.md, "Vector fusion and theta-space"."""
    heads: int
    sign_left: int  # the device's sign for a counterclockwise turn

    def codes(self) -> int:
        return 1 << 60 if self.pattern else 1 << 32

    pattern: bool = False  # a theta[N] pattern: its arg-max heading, the peak cell as magnitude

    def rate(self, code: int) -> float:
        l, r = pattern_turn(code, self.heads) if self.pattern else turn(code, self.heads, 1 << 15, 15)
        return self.sign_left * (l - r) / (1 << 15)


@dataclass(frozen=True)
class BoundActuator:
    name: str
    device: ActuatorDevice
    commands: tuple[str, ...]  # device command for each command code (index = code); () when graded
    graded: GradedDrive | VectorDrive | None = None


@dataclass(frozen=True)
class BoundRobot:
    sensors: tuple[BoundSensor, ...]
    actuators: tuple[BoundActuator, ...]


def bind(binding: Binding, interface: CircuitInterface, devices: Mapping[str, Device]) -> BoundRobot:
    """Validate `binding` between a circuit interface and the world's devices."""
    err = binding.error

    def unknown(kind: str, name: str, device: str, key: str) -> BindingError:
        return err(f"circuit {kind} '{name}' is bound to '{device}', but the world has no such device", key,
                   did_you_mean(device, devices, n=3)
                   or "devices: " + ", ".join(sorted(d for d in devices if d.count(".") < 2)))

    sensors: list[BoundSensor] = []
    for port in interface.sensors:
        for name, t in flatten(port.name, port.type):
            key = f"sensors.{name}"
            if name not in binding.sensors:
                raise err(f"circuit sensor '{name}' ({_type_text(t)}) has no device in the binding", "sensors",
                          f"add `{_toml_key(name)} = \"<device>\"` under [sensors]")
            dev_name = binding.sensors[name]
            dev = devices.get(dev_name)
            if dev is None:
                raise unknown("sensor", name, dev_name, key)
            if not isinstance(dev, SensorDevice):
                raise err(f"circuit sensor '{name}' is bound to '{dev_name}', which is an actuator", key)
            if t.kind not in ("bit", "bits", "uint") and not (t.kind == "sint" and dev.kind == "sint"):
                raise err(f"circuit sensor '{name}' is {_type_text(t)}; '{dev_name}' gives "
                          f"{'signed numbers' if dev.kind == 'sint' else 'bits or unsigned numbers'}", key)
            if dev.kind == "sint" and t.kind != "sint":
                raise err(f"circuit sensor '{name}' is {_type_text(t)} but device '{dev_name}' gives signed "
                          f"numbers", key, f"declare '{name}' as s8")
            width = 1 if t.kind == "bit" else t.width
            if dev.widths is not None and width not in dev.widths:
                raise err(f"circuit sensor '{name}' is {_type_text(t)} but device '{dev_name}' gives "
                          f"{' or '.join(map(str, dev.widths))} bits", key,
                          f"declare '{name}' with width {dev.widths[-1]}")
            sensors.append(BoundSensor(name, dev, width, port.rate_hz or dev.rate_hz))
    actuators: list[BoundActuator] = []
    for port in interface.actuators:
        name, t = port.name, port.type
        key = f"actuators.{name}"
        if name not in binding.actuators:
            raise err(f"circuit actuator '{name}' ({_type_text(t)}) has no device in the binding", "actuators",
                      f"add `{_toml_key(name)} = \"<device>\"` under [actuators]")
        ab = binding.actuators[name]
        dev = devices.get(ab.device)
        if dev is None:
            raise unknown("actuator", name, ab.device, key)
        if not isinstance(dev, ActuatorDevice):
            raise err(f"circuit actuator '{name}' is bound to '{ab.device}', which is a sensor", key)

        def command_for(label: str) -> str:
            cmd = dev.understand(ab.labels.get(label, label))
            if cmd is None:
                raise err(f"circuit actuator '{name}' has label '{label}', which device '{ab.device}' "
                          f"does not understand (it takes {', '.join(dev.commands)})", key,
                          f"map it: {_toml_key(name)} = {{ device = \"{ab.device}\", labels = "
                          f"{{ {label} = \"{dev.commands[0]}\" }} }}")
            return cmd

        for label in ab.labels:
            if label not in t.labels:
                raise err(f"the binding maps label '{label}' of actuator '{name}', which the circuit "
                          f"does not declare (labels: {', '.join(t.labels)})", key)
        if t.kind == "graded":
            actuators.append(BoundActuator(name, dev, (), _graded_drive(err, name, t, ab, dev, key, command_for)))
            continue
        if t.kind in ("vector", "theta"):
            if dev.rate is None or dev.rate_signs.get("left") not in (-1, 1):
                raise err(f"circuit actuator '{name}' is a {'vector command' if t.kind == 'vector' else 'theta-space pattern'}; "
                          f"device '{ab.device}' does not take a turn rate with a left direction", key,
                          "bind it to base.rotate")
            actuators.append(BoundActuator(name, dev, (), VectorDrive(t.heads, dev.rate_signs["left"], t.kind == "theta")))
            continue
        if t.kind == "enum":
            commands = tuple(command_for(lb) for lb in t.labels)
        elif t.kind == "twowire":
            hi, lo = (command_for(lb) for lb in t.labels)
            # codes 0b00 none, 0b01 lo, 0b10 hi, 0b11 both wires (stay)
            commands = (dev.hold, lo, hi, dev.both or dev.hold)
        else:
            raise err(f"circuit actuator '{name}' is {_type_text(t)}; device '{ab.device}' takes "
                      f"commands ({', '.join(dev.commands)}): declare it as an enum", key)
        actuators.append(BoundActuator(name, dev, commands))
    return BoundRobot(tuple(sensors), tuple(actuators))


def _graded_drive(err, name: str, t: PortType, ab: ActuatorBinding, dev: ActuatorDevice, key: str,
                  command_for) -> GradedDrive:
    if dev.rate is None:
        raise err(f"circuit actuator '{name}' is {_type_text(t)}; device '{ab.device}' takes only the "
                  f"commands {', '.join(dev.commands)}, not a rate", key,
                  "bind it to a device that takes a rate (base.rotate), or declare the actuator as an enum")
    if not t.labels:
        raise err(f"circuit actuator '{name}' is {_type_text(t)}, a strength without a direction; "
                  f"device '{ab.device}' takes a signed rate", key,
                  f"declare a dual bundle: type Steer = graded {{ {', '.join(sorted(dev.rate_signs))} }}")
    signs = [dev.rate_signs.get(command_for(lb), 0) for lb in t.labels]
    if sorted(signs) != [-1, 1]:
        raise err(f"the bundles {', '.join(t.labels)} of circuit actuator '{name}' must mean the two "
                  f"directions of device '{ab.device}' ({', '.join(sorted(dev.rate_signs))})", key)
    return GradedDrive(t.frac, signs[0], signs[1])


def _toml_key(name: str) -> str:
    return f'"{name}"' if "." in name else name
