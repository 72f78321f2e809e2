"""Herbert's whole body in one world: the arm, the hand and the laser striper riding on
the base of an `OfficeWorld`, each at its own rate, and cans that move.

The office world (base, IR rings, compass) is stepped by the co-simulation loop; this
module adds, only when a circuit binds one of their devices:

  * the arm and hand (`HandWorld`, the side view through the arm's plane): its pose is
    the base's after every physics step, so turning the base moves every free can
    across the arm's plane by r * dtheta while the hand (and a can it holds) turns
    with the body;
  * the laser striper and the LOVP chain: one sweep per 32/30 s, of the world as it is
    at the sweep's start (the model takes the image at one instant -- not in TR 1151,
    whose 32 frames span the sweep), reported on the can.* devices;
  * cans as objects of the world: where the side view puts them (pushed by the hand,
    knocked over, grasped and carried, set down), the striper, the body IR rings and the
    base see them; the hand is a solid to the striper and the rings.

Only what the circuit uses is simulated: with no arm/hand device bound the side view is
never built, with no can.* device no sweep is taken, and with neither the office world
runs exactly as before (navigation runs are byte-identical).

Simpler than TR 1151 (each documented in docs/arm-and-striper.md):
  * the arm's links are not solids to the striper or the rings (only the hand is; the
    top ring's front pair is "blocked by the hand" anyway, §5.1);
  * the base pushes a floor can as a disc sliding on the floor (it never tips; the side
    view learns its new place every step);
  * a can knocked over is a box lying along the arm's plane to the striper and a circle
    of the can's length to the rings.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Callable, Iterable, Mapping

import numpy as np

from .arm import ARM_DIRECTIONS
from .devices import ActuatorDevice, Device, SensorDevice
from .gripper import HAND_CLOSE, HAND_NONE, HAND_OPEN, HAND_STAY
from .hand_sensors import MUTANT_HZ, SENSOR_DEVICES
from .lovp import CAN_DEVICES, CanReport, find_cans
from .solids import INCH, Material, Solid
from .striper import SWEEP_SECONDS, Striper
from .workspace import CanState, HandWorld, arm_to_world

if TYPE_CHECKING:
    from .office import OfficeWorld

BODY_COMPONENT = 300     # Generator stream ids: [seed, BODY_COMPONENT] arm/gripper, +1 striper
STRIPER_COMPONENT = 301
ARM_DEVICE = "arm.move"
HAND_DEVICE = "hand.grip"
HAND_COMMANDS = ("none", "close", "open", "stay")  # the two-wire codes 00 01 10 11
HAND_CODES = {"none": HAND_NONE, "close": HAND_CLOSE, "open": HAND_OPEN, "stay": HAND_STAY}
HAND_MATERIAL = Material(0.5)
REPOSE = (1e-3, math.radians(0.05))  # rebuild the side view's statics after this much base motion
COLUMNS = ("tip_x_m", "tip_y_m", "tip_z_m", "hand_sep_in", "holding", "near_can", "near_u_m", "near_w_m",
           "can_seen", "can_x", "can_y", "can_disparity")
"""Per tick: the fingertip centre in the world, the finger separation, the can held ("-"
for none), the can nearest the arm's plane and its offsets in the arm frame (u forward of
the body's front, w to the left of the plane), and the striper's last can report."""


def _uses_arm(name: str) -> bool:
    return name.startswith(("arm.", "hand."))


def _uses_striper(name: str) -> bool:
    return name.startswith("can.")


@dataclass(frozen=True)
class Scan:
    """One striper sweep as the LOVP chain saw it (kept for the HTML replay only)."""

    time_s: float
    disparity: np.ndarray  # N_ROWS x N_COLS raw disparities
    report: CanReport


@dataclass(frozen=True)
class CanPlace:
    """Where a can is at the end of a run (world frame)."""

    name: str
    x: float
    y: float
    z: float
    upright: bool
    grasped: bool


class Body:
    """The arm, hand and striper of the robot in `world`; `activate` with the device
    names a circuit binds, then `step()` after every physics step of the world."""

    def __init__(self, world: "OfficeWorld", keep_scans: bool = False,
                 hand_options: Mapping[str, Any] | None = None) -> None:
        self.world = world
        self.hand_options = dict(hand_options or {})  # HandWorld fields (e.g. palm_rocks_wrist=False)
        self.keep_scans = keep_scans  # every sweep's image in `scans` (memory: 8 KB a sweep)
        self.scans: list[Scan] = []
        self.hand: HandWorld | None = None
        self.striper: Striper | None = None
        self.arm_command = "stop"
        self.hand_command = HAND_NONE
        self.report = CanReport(0, 0, 0, 0)
        self._report_step = -1
        self._pose_built = world.pose
        statics = world.scenario.static_solids()
        self._no_cans = [s for s in statics if s.kind != "can"]
        self._start_cans = [s for s in statics if s.kind == "can"]

    # ----------------------------------------------------------------- set-up
    def activate(self, used: Iterable[str]) -> bool:
        """Build what the bound devices need; True if the body has anything to step."""
        used = set(used)
        seed = self.world.scenario.seed
        if any(_uses_arm(n) for n in used) and self.hand is None:
            self.hand = HandWorld(self.world.scenario.static_solids(), self.world.pose,
                                  seed=[seed, BODY_COMPONENT], physics_dt=self.world.dt, **self.hand_options)
            self.world.movable_cans(self.mover_solids)
        if any(_uses_striper(n) for n in used) and self.striper is None:
            self.striper = Striper(rng=np.random.default_rng([seed, STRIPER_COMPONENT]))
        return self.hand is not None or self.striper is not None

    @property
    def active(self) -> bool:
        return self.hand is not None or self.striper is not None

    def devices(self) -> dict[str, Device]:
        """Every arm, hand and striper device (built lazily: naming them costs nothing)."""
        out: dict[str, Device] = {}
        for name, (bits, rate, doc) in SENSOR_DEVICES.items():
            signed = name == "hand.force"
            out[name] = SensorDevice(name, "sint" if signed else ("bit" if bits == 1 else "uint"),
                                     (1,) if bits == 1 else None, rate or MUTANT_HZ,
                                     self._reader(self._hand_value, name, signed), doc)
        for name in CAN_DEVICES:
            out[name] = SensorDevice(name, "bit" if name == "can.seen" else "uint",
                                     (1,) if name == "can.seen" else None, 1.0 / SWEEP_SECONDS,
                                     self._reader(self._can_value, name, False),
                                     "the striper's can report, once per sweep")
        out[ARM_DEVICE] = ActuatorDevice(ARM_DEVICE, ARM_DIRECTIONS, "stop", self._set_arm,
                                         {"hold": "stop", "halt": "stop"}, "hand velocity direction (figure 3-10)")
        out[HAND_DEVICE] = ActuatorDevice(HAND_DEVICE, HAND_COMMANDS, "none", self._set_hand,
                                          {"squeeze": "close", "release": "open"},
                                          "the fingers' two-wire code (§3.3)", both="stay")
        return out

    @staticmethod
    def _reader(value: Callable[[str], int], name: str, signed: bool) -> Callable[[int], int]:
        def read(width: int) -> int:
            return _fit(value(name), width, signed)
        return read

    def _set_arm(self, cmd: str) -> None:
        self.arm_command = cmd

    def _set_hand(self, cmd: str) -> None:
        self.hand_command = HAND_CODES[cmd]

    def _hand_value(self, name: str) -> int:
        return 0 if self.hand is None else self.hand.sensor(name)

    def _can_value(self, name: str) -> int:
        if self.striper is None:
            return 0
        if self._report_step != self.world.steps:
            disparity = self.striper.sweep(self.visible_solids(), self.world.pose)
            self.report = find_cans(disparity)
            self._report_step = self.world.steps
            if self.keep_scans:
                self.scans.append(Scan(self.world.t, disparity, self.report))
        return self.report.sensors()[name]

    # ----------------------------------------------------------------- stepping
    def step(self) -> None:
        """After the world's physics step: the arm's plane follows the base, then the
        side view advances by the same step."""
        hw = self.hand
        if hw is None:
            return
        pose = self.world.pose
        if pose != hw.pose:
            (x0, y0, h0), (x, y, h) = self._pose_built, pose
            rebuild = math.hypot(x - x0, y - y0) > REPOSE[0] or abs(h - h0) > REPOSE[1]
            hw.set_pose(pose, rebuild=rebuild)
            if rebuild:
                self._pose_built = pose
        for name, xy in self.world.pushed_cans().items():  # the base shoved a floor can
            hw.move_can(name, xy)
        hw.step(self.world.dt, self.arm_command, self.hand_command)
        for c in hw.cans:
            self.world.place_can(c.solid.name, *self._can_xy(c))

    # ----------------------------------------------------------------- the world's cans
    def can_solids(self) -> list[Solid]:
        """Every can where it is now."""
        if self.hand is None:
            return list(self._start_cans)
        return [self._can_solid(c) for c in self.hand.cans]

    def _can_xy(self, c: CanState) -> tuple[float, float]:
        """Where a can stands now in the world: `_centre(self._can_solid(c))` without
        building the solid when the can is upright (its centre is the solid's)."""
        hw = self.hand
        assert hw is not None
        if c.upright:
            pos = c.body.position
            return arm_to_world(hw.pose, (pos.x, c.w))
        return _centre(self._can_solid(c))

    def _can_solid(self, c: CanState) -> Solid:
        hw = self.hand
        assert hw is not None
        cu, cz = c.body.position
        x, y = arm_to_world(hw.pose, (cu, c.w))
        s = c.solid
        if c.upright:
            return Solid(s.name, "can", cz - c.height / 2, cz + c.height / 2, s.material, center=(x, y),
                         radius=c.radius)
        # lying along the arm's plane: a box c.height long, 2r wide, 2r tall
        th = hw.pose[2]
        ux, uy, half, r = math.cos(th), math.sin(th), c.height / 2, c.radius
        fp = tuple((x + a * half * ux - b * r * uy, y + a * half * uy + b * r * ux)
                   for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)))
        return Solid(s.name, "can", cz - r, cz + r, s.material, footprint=fp)

    def hand_solid(self) -> Solid | None:
        hw = self.hand
        if hw is None:
            return None
        hg = hw.hand_geometry
        hu, hz = hw.hand_body.position
        x, y = arm_to_world(hw.pose, (hu, 0.0))
        return Solid("hand", "hand", hz, hz + hg.finger_length + hg.palm_height, HAND_MATERIAL,
                     center=(x, y), radius=hw.hand_half_width)

    def mover_solids(self) -> list[Solid]:
        """What the IR rings see move besides people: the cans and the hand, as circles."""
        out = []
        for p, s in zip(self.cans(), self.can_solids()):
            out.append(s if s.is_circle else Solid(s.name, "can", s.z_bottom, s.z_top, s.material,
                                                   center=(p.x, p.y), radius=_length(s) / 2))
        hand = self.hand_solid()
        return out + ([hand] if hand is not None else [])

    def visible_solids(self) -> list[Solid]:
        """The striper's scene now: the still world, the cans where they are, people, the hand."""
        hand = self.hand_solid()
        people = self.world.scenario.people_solids(self.world.t) if self.world.scenario.people else []
        return self._no_cans + self.can_solids() + people + ([hand] if hand is not None else [])

    def cans(self) -> list[CanPlace]:
        if self.hand is None:
            return [CanPlace(s.name, *_centre(s), s.z_bottom, True, False) for s in self._start_cans]
        out = []
        for c, s in zip(self.hand.cans, self.can_solids()):
            out.append(CanPlace(s.name, *_centre(s), s.z_bottom, c.upright, c.grasped))
        return out

    # ----------------------------------------------------------------- trajectory columns
    def row(self) -> list:
        """This tick's extra trajectory columns (COLUMNS)."""
        hw = self.hand
        if hw is not None:
            hu, hz = hw.hand_body.position
            x, y = arm_to_world(hw.pose, (hu, 0.0))
            holding = next((c.solid.name for c in hw.cans if c.grasped), "-")
            near = min(hw.cans, key=lambda c: abs(c.w), default=None)
            head = [x, y, float(hz), hw.gripper.separation / INCH, holding]
            head += ["-", 0.0, 0.0] if near is None else [near.solid.name, float(near.body.position.x), near.w]
        else:
            head = [0.0, 0.0, 0.0, 0.0, "-", "-", 0.0, 0.0]
        r = self.report
        return head + [r.seen, r.x, r.y, r.disparity]


def _centre(s: Solid) -> tuple[float, float]:
    if s.footprint is None:
        assert s.center is not None
        return s.center
    x, y = np.mean(s.footprint, axis=0)
    return float(x), float(y)


def _length(s: Solid) -> float:
    """Longest side of a lying can's footprint."""
    fp = s.footprint
    assert fp is not None
    return max(math.dist(fp[i], fp[(i + 1) % len(fp)]) for i in range(len(fp)))


def _fit(v: int, width: int, signed: bool) -> int:
    """Saturate a device value to a port of `width` bits."""
    if signed:
        lo, hi = -(1 << (width - 1)), (1 << (width - 1)) - 1
    else:
        lo, hi = 0, (1 << width) - 1
    return min(max(int(v), lo), hi)
