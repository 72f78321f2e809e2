"""Herbert's base (§1, §3.6, §5.2): an 18" three-wheel synchro-drive that turns in place.

Translation and rotation are independent resources (§3.6: "the base treats orientation
and velocity as independent resources"), each driven by one of three discrete commands:
translate {forward, back, hold}, rotate {left, right, hold}.  A command is a velocity
set-point; the motor ramps towards it under an acceleration limit (the upper body's
large rotational inertia limits acceleration and deceleration).

§3.6's mechanical flaws, modelled because TWIST and QUENCH exist to cope with them:
  * command update rate: the base takes a new command at most every `command_period`
    (serial "command language overhead"); a shorter pulse is stretched to one period,
    a change arriving mid-period is applied when the period ends (the latest wins).
  * stiction: from rest the wheels stick for `breakaway` before turning.
  * backlash: the body lags the drive train by up to `backlash`; the slack is taken up
    before the body turns after a reversal.
  Together: the minimum turn is the slowest turn speed times the command period
  (25 deg/s x 0.2 s = 5 deg, TR 1151's figure) less the ramp, stiction and slack (~4 deg).

Figures (TR 1151 gives none for the base's speeds; chosen and why):
  forward 0.2 m/s (~8 in/s): with a 2 ft bottom ring and ~0.3 s of sensing + command
    latency the robot covers ~2.5 in before reacting -- "slowly navigates", and the
    per-period sweep of the sensors is small but visible (§5.2, the door runs).
  back 0.15 m/s; translation acceleration 0.4 m/s^2 (0.5 s to full speed).
  turn 25 deg/s, angular acceleration 250 deg/s^2 -> TR 1151's 5 deg minimum turn.
  command period 0.2 s (5 Hz), breakaway 0.03 s, backlash 0.5 deg.

A graded rotate command (not in the seed: Herbert's base took three-valued commands;
§6.4's graded arbitration needs a resource that takes a rate, docs/graded.md): a number
d in [-1, 1] sets the turn speed to d * turn_speed (left positive), so d = +-1 is the
switched left / right exactly.  It goes through the same latch (one command a period)
and the same ramp, stiction and backlash.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .solids import INCH

TRANSLATE = ("forward", "back", "hold")
ROTATE = ("left", "right", "hold")
# words a circuit's enum may use for the same command
TRANSLATE_ALIASES = {"forward": "forward", "fwd": "forward", "ahead": "forward", "go": "forward",
                     "back": "back", "backward": "back", "reverse": "back",
                     "hold": "hold", "stop": "hold", "halt": "hold", "stay": "hold", "none": "hold"}
ROTATE_ALIASES = {"left": "left", "ccw": "left", "right": "right", "cw": "right",
                  "hold": "hold", "stop": "hold", "halt": "hold", "stay": "hold", "none": "hold",
                  "straight": "hold"}


@dataclass(frozen=True)
class BaseSpec:
    diameter: float = 18 * INCH
    height: float = 48 * INCH
    mass: float = 40.0  # kg; only matters for how hard people can shove it
    forward_speed: float = 0.20
    back_speed: float = 0.15
    accel: float = 0.4
    turn_speed: float = math.radians(25)
    turn_accel: float = math.radians(250)
    command_period: float = 0.2
    breakaway: float = 0.03
    backlash: float = math.radians(0.5)
    stall_time: float = 0.3  # s of exertion without motion before `stalled`
    stall_ratio: float = 0.3  # moving slower than this fraction of the drive = not moving


Command = str | float  # a device word, or a graded rate in [-1, 1] (rotate only)


class _Latch:
    """One resource's command line: a command holds for at least one period."""

    def __init__(self, hold: str) -> None:
        self.active: Command = hold
        self.pending: Command | None = None
        self.until = -math.inf

    def request(self, cmd: Command, t: float, period: float) -> None:
        if cmd == self.active and self.pending is None:
            return
        if t >= self.until:
            self.active, self.pending, self.until = cmd, None, t + period
        else:
            self.pending = None if cmd == self.active else cmd

    def update(self, t: float, period: float) -> Command:
        if self.pending is not None and t >= self.until:
            self.active, self.pending, self.until = self.pending, None, t + period
        return self.active


class Base:
    """The drive's state; `step(dt)` gives the body velocities the physics imposes."""

    def __init__(self, spec: BaseSpec) -> None:
        self.spec = spec
        self._v_of = {"forward": spec.forward_speed, "back": -spec.back_speed, "hold": 0.0}
        self._w_of = {"left": spec.turn_speed, "right": -spec.turn_speed, "hold": 0.0}
        self.reset()

    def reset(self) -> None:
        self.translate = _Latch("hold")
        self.rotate = _Latch("hold")
        self.v = 0.0  # drive forward speed, m/s
        self.w_motor = 0.0  # drive-train angular speed, rad/s
        self.slack = 0.0  # drive-train angle minus body angle, within +-backlash/2
        self.stuck_for = 0.0  # how long the wheels have been pushing from rest (stiction)
        self.exerting_still = 0.0  # how long the drive has pushed without the body moving
        self.stalled = False

    # -------------------------------------------------------------------- commands
    def command(self, t: float, translate: str | None = None, rotate: Command | None = None) -> None:
        """Request commands at time t (device words: TRANSLATE / ROTATE, or a rotate rate in
        [-1, 1]; None = unchanged)."""
        if translate is not None:
            self.translate.request(translate, t, self.spec.command_period)
        if rotate is not None:
            self.rotate.request(rotate, t, self.spec.command_period)

    # -------------------------------------------------------------------- dynamics
    def step(self, t: float, dt: float) -> tuple[float, float]:
        """Advance the drive from t to t+dt; returns (forward speed m/s, body turn rate rad/s)."""
        s = self.spec
        tr = self.translate.update(t, s.command_period)
        ro = self.rotate.update(t, s.command_period)
        v_target = self._v_of[str(tr)]
        self.v = _approach(self.v, v_target, s.accel * dt)

        w_target = self._w_of[ro] if isinstance(ro, str) else max(-1.0, min(1.0, ro)) * s.turn_speed
        if self.w_motor == 0.0 and w_target != 0.0:
            self.stuck_for += dt  # stiction: the wheels hold until breakaway
            if self.stuck_for < s.breakaway:
                w_target = 0.0
        else:
            self.stuck_for = 0.0
        self.w_motor = _approach(self.w_motor, w_target, s.turn_accel * dt)
        # backlash: the body turns only once the slack is taken up on that side
        half = s.backlash / 2
        slack = self.slack + self.w_motor * dt
        body = 0.0
        if slack > half:
            body, slack = slack - half, half
        elif slack < -half:
            body, slack = slack + half, -half
        self.slack = slack
        return self.v, body / dt

    def observe(self, actual_speed: float, dt: float) -> None:
        """Stall sensor: the drive pushes (|v| > 0) but the body is not moving with it."""
        s = self.spec
        pushing = abs(self.v) > 0.25 * s.back_speed
        if pushing and abs(actual_speed) < s.stall_ratio * abs(self.v):
            self.exerting_still += dt
        else:
            self.exerting_still = 0.0
        self.stalled = self.exerting_still >= s.stall_time


def _approach(x: float, target: float, step: float) -> float:
    if x < target:
        return min(target, x + step)
    return max(target, x - step)
