"""World devices as a robot binding sees them: named sensors and actuators.

A sensor device is sampled (`read(width)` returns the current value as an int of the
port's width); an actuator device takes a command word.  Names are dotted paths such
as "ir.bottom", "compass", "base.rotate"; other models (the arm, the striper) register
their own devices in the same namespace.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping


@dataclass(frozen=True)
class SensorDevice:
    name: str
    kind: str  # "bit" | "bits" | "uint" | "sint": what the value means
    widths: tuple[int, ...] | None  # port widths the device can fill; None = any (saturating)
    rate_hz: float  # how often the hardware updates, when the port does not say
    read: Callable[[int], int]  # width -> value now
    doc: str = ""


@dataclass(frozen=True)
class ActuatorDevice:
    name: str
    commands: tuple[str, ...]  # the device's own command words
    hold: str  # the "don't change" command (a two-wire port's none/stay)
    apply: Callable[[str], None]
    aliases: dict[str, str] = field(default_factory=dict)  # other words for the same commands
    doc: str = ""
    both: str | None = None  # a two-wire port's 0b11 (both wires) when it is not `hold`
    # A device that also takes a graded command (TR 1151 §6.4): `rate(d)` with d in [-1, 1],
    # d = the sum over its two bundles of sign(word) * strength; `rate_signs` gives each
    # command word's sign (base.rotate: left +1, right -1, so d = L - R, the seed's D).
    rate: Callable[[float], None] | None = None
    rate_signs: Mapping[str, int] = field(default_factory=dict)

    def understand(self, label: str) -> str | None:
        """The device command an enum label means, or None."""
        word = label.lower()
        if word in self.commands:
            return word
        return self.aliases.get(word)


Device = SensorDevice | ActuatorDevice
