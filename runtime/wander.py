"""A hand-written Python controller for exercising the world before circuits compile.

A much-reduced Stall + Avoid (§5.2): TREK drives forward; BLOCK stops when a forward
sensor (bottom or top ring, bits 0, 1, 14, 15) sees something; VEER then turns toward
the side with fewer readings; STUCK backs up for a while when the base stalls and TWIST
turns right as it backs.  It implements the `Controller` protocol and reports which
module drives each actuator, as a compiled circuit will.
"""
from __future__ import annotations

from typing import Mapping

from .interface import CircuitInterface, Port, PortType

TRANSLATE = PortType("enum", 2, ("forward", "back", "hold"))
ROTATE = PortType("enum", 2, ("left", "right", "hold"))
FWD, BACK, HOLD = 0, 1, 2
LEFT, RIGHT = 0, 1

INTERFACE = CircuitInterface(
    "wander", 10.0,
    sensors=(Port("ir_bottom", PortType("bits", 16)), Port("ir_top", PortType("bits", 16)),
             Port("stalled", PortType("bit"))),
    actuators=(Port("translate", TRANSLATE), Port("rotate", ROTATE)))

FRONT = (1 << 0) | (1 << 1) | (1 << 14) | (1 << 15)
LEFT_HALF = sum(1 << i for i in range(1, 8))
RIGHT_HALF = sum(1 << i for i in range(8, 15))


class Wander:
    interface = INTERFACE

    def __init__(self, backup_ticks: int = 15, twist_ticks: int = 8) -> None:
        self.backup_ticks, self.twist_ticks = backup_ticks, twist_ticks
        self.reset()

    def reset(self) -> None:
        self.backing = 0  # STUCK's monostable, in ticks
        self._drivers = {"translate": "TREK", "rotate": "LIMP"}

    def step(self, inputs: Mapping[str, int]) -> dict[str, int]:
        seen = inputs["ir_bottom"] | inputs["ir_top"]
        if inputs["stalled"] and self.backing == 0:
            self.backing = self.backup_ticks
        if self.backing:
            self.backing -= 1
            twist = self.backing < self.twist_ticks
            self._drivers = {"translate": "STUCK", "rotate": "TWIST" if twist else "LIMP"}
            return {"translate": BACK, "rotate": RIGHT if twist else HOLD}
        if seen & FRONT:
            left, right = bin(seen & LEFT_HALF).count("1"), bin(seen & RIGHT_HALF).count("1")
            self._drivers = {"translate": "BLOCK", "rotate": "VEER"}
            return {"translate": HOLD, "rotate": RIGHT if left > right else LEFT}
        self._drivers = {"translate": "TREK", "rotate": "LIMP"}
        return {"translate": FWD, "rotate": HOLD}

    def drivers(self) -> dict[str, str]:
        return dict(self._drivers)
