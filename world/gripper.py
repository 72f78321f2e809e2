"""Herbert's parallel-jaw gripper (§3.1, §3.3, figure 3-7).

Two 3" fingers (rubber-tube faced) close laterally, across the arm plane, to a maximum
opening of 4.25" at about 3"/s.  Like the arm joints, the finger motor is an analog
position servo fed by an integrated velocity command; the *servo error* is the grip force
(§3.3: the Cradle modules "monitor the error in the finger servo-loop").  The fingers
start against their outer stops with a small residual opening error, which the servo must
first unwind before they move (§3.4: the reason for STOP).

The command is the two-wire code of §3.3, packed open-high (runtime/interface.py):
  0b01 close (+1)   0b10 open (-1)   0b11 stay put (0)   0b00 don't care
"Don't care" carries no information; we keep executing the last valid command.

Force sign: positive = squeezing (fingers pushed apart by the object while commanded
closed), negative = opening force (pressing on the outer stops or on something outside).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .solids import INCH

LBF = 4.448  # newtons per pound-force
OZF = LBF / 16

HAND_CLOSE = 0b01
HAND_OPEN = 0b10
HAND_STAY = 0b11
HAND_NONE = 0b00

_VELOCITY = {HAND_CLOSE: -1.0, HAND_OPEN: +1.0, HAND_STAY: 0.0}  # d(separation)/dt sign


@dataclass(frozen=True)
class ForceRegions:
    """Figure 3-7: only 2-3 of the 8 force bits are above the noise, so the hand control
    system sees three coarse predicates.  Thresholds in newtons."""

    force_hi: float = 2.0 * LBF       # noticeable squeeze (CRUSH regulates it)
    force_lo: float = -2.0 * LBF      # noticeable opening force (SPREAD regulates it)
    abs_force_hi: float = 6.0 * LBF   # either sign: fingers must not move further (EXCESS)

    def classify(self, force: float) -> tuple[bool, bool, bool]:
        """(FORCE-LO, FORCE-HI, ABS-FORCE-HI)."""
        return (force <= self.force_lo, force >= self.force_hi, abs(force) >= self.abs_force_hi)


@dataclass
class Gripper:
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    finger_length: float = 3.0 * INCH
    max_separation: float = 4.25 * INCH
    min_separation: float = 0.1 * INCH
    speed: float = 3.0 * INCH              # setpoint integration rate, m/s
    servo_tau: float = 0.08                # finger servo lag, s
    # Servo error -> force, through the compliant rubber tubes: 10 lb per inch of error,
    # saturating near the "nearly 10 pounds" the gripper can exert (§3.3).
    stiffness: float = 10.0 * LBF / INCH
    max_error: float = 0.98 * INCH
    initial_error: float = 0.12 * INCH     # start pressed on the outer stops (opening force)
    force_noise: float = 0.15 * LBF        # "only 2 or 3 of these bits are above the noise"
    regions: ForceRegions = field(default_factory=ForceRegions)

    def __post_init__(self) -> None:
        self.separation = self.max_separation
        self.setpoint = self.max_separation + self.initial_error
        self.last_valid = HAND_STAY
        self.obstacle: float | None = None  # width of the object squeezed between the fingers
        self.force = -self.stiffness * self.initial_error

    @staticmethod
    def decode(command: int, last_valid: int) -> int:
        """Two-wire code -> effective command (00 keeps the last valid one)."""
        command &= 0b11
        return last_valid if command == HAND_NONE else command

    def step(self, dt: float, command: int) -> None:
        self.last_valid = self.decode(command, self.last_valid)
        self.setpoint += _VELOCITY[self.last_valid] * self.speed * dt
        # Integrator saturation relative to where the fingers actually are.
        lo = self.separation - self.max_error
        hi = self.separation + self.max_error
        self.setpoint = min(max(self.setpoint, lo), hi)
        # Servo: fingers chase the setpoint, limited by the stops and the held object.
        a = 1.0 - math.exp(-dt / self.servo_tau)
        free = self.separation + a * (self.setpoint - self.separation)
        floor = self.min_separation if self.obstacle is None else self.obstacle
        self.separation = min(max(free, floor), self.max_separation)
        # A gap between setpoint and position that the fingers cannot close is force.
        # Dead zone: when the fingers are moving freely the lag is not felt as force.
        err = self.separation - self.setpoint
        blocked = (self.separation <= floor + 1e-6 and err > 0) or (
            self.separation >= self.max_separation - 1e-6 and err < 0)
        f = self.stiffness * err if blocked else 0.0
        self.force = f + float(self.rng.normal(0.0, self.force_noise))

    # -- predicates (figure 3-7) -------------------------------------------------------
    @property
    def force_lo(self) -> bool:
        return self.regions.classify(self.force)[0]

    @property
    def force_hi(self) -> bool:
        return self.regions.classify(self.force)[1]

    @property
    def abs_force_hi(self) -> bool:
        return self.regions.classify(self.force)[2]

    @property
    def grip_force(self) -> float:
        """Squeeze on a held object (N, >= 0)."""
        return max(0.0, self.force) if self.obstacle is not None else 0.0
