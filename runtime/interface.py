"""The contract between a compiled circuit and whatever drives it (stimulus bench or world).

A controller is anything with `reset()` and `step(inputs) -> outputs`:
  inputs:  {flattened sensor name: int}   e.g. {"beam": 1, "can.seen": 0, "ir": 0b1010}
  outputs: {actuator name: int}           the actuator's command code this tick
Command codes: an enumeration's label index (declaration order), a two-wire bundle's
wires packed first-declared-wire-high (hand {open, close}: open=0b10, close=0b01,
stay=0b11), a graded command's fixed-point counts (a dual bundle: L << (frac + 1) | R,
docs/semantics.md "Graded values").  The actuator's idle behaviour is already applied by the circuit, so an
output is always a command.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Protocol


@dataclass(frozen=True)
class PortType:
    kind: str  # "bit" | "uint" | "sint" | "bits" | "record" | "enum" | "twowire" | "graded" | "vector" | "theta"
    width: int = 1
    labels: tuple[str, ...] = ()  # enum labels, two-wire wire names, or a graded dual bundle's two bundles
    fields: tuple[tuple[str, "PortType"], ...] = ()  # record fields
    frac: int = 0  # graded: fraction bits (one = 2**frac)
    heads: int = 0  # vector: N, the headings (TR 1151 §6.4, theta-space)

    def label(self, code: int) -> str:
        """Human name of a command code (enum label; two-wire wire set)."""
        if self.kind == "enum":
            return self.labels[code]
        if self.kind == "twowire":
            hi, lo = self.labels
            return {0b00: "none", 0b01: lo, 0b10: hi, 0b11: "stay"}[code]
        return str(code)


@dataclass(frozen=True)
class Port:
    name: str
    type: PortType
    rate_hz: float | None = None  # sensors: how often the device updates
    unit: float | None = None  # SI value of one count (metres or radians), if declared


@dataclass(frozen=True)
class CircuitInterface:
    name: str
    clock_hz: float
    sensors: tuple[Port, ...] = field(default_factory=tuple)
    actuators: tuple[Port, ...] = field(default_factory=tuple)


class Controller(Protocol):
    interface: CircuitInterface

    def reset(self) -> None: ...

    def step(self, inputs: Mapping[str, int]) -> Mapping[str, int]: ...
