"""The simulated world: a pymunk space built from a scenario, with Herbert in it.

Static geometry comes from `Scenario.static_solids()` (everything that reaches below the
robot's 4 ft top blocks it, table tops included: the 18" x 4 ft body cannot duck under
a table); people are kinematic bodies moved along their paths; the robot is a dynamic
disc towed by a kinematic "drive" body through a traction-limited pivot and gear joint,
the usual pymunk top-down vehicle: the drive imposes the base's velocities, contacts
stay hard, and pushing into a wall leaves the wheels spinning (a stall) rather than
tunnelling through.

Replay = rebuild: pymunk caches contact impulses, so a saved space does not reproduce a
run; the same scenario and seed rebuilt from scratch does, bit for bit.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np
import pymunk

from .base import ROTATE, ROTATE_ALIASES, TRANSLATE, TRANSLATE_ALIASES, Base
from .compass import Compass
from .devices import ActuatorDevice, Device, SensorDevice
from .infrared import IRRing, RingSlice, pack_bins, pack_bits
from .robot import RobotSpec
from .scenario import Scenario
from .solids import CAN_MASS, Solid

ROBOT, STATIC, PERSON = 1, 2, 3  # pymunk collision types
TRACTION = 3.0  # m/s^2 the wheels can exert before slipping (>> the base's 0.4 m/s^2 ramp)
PEOPLE_EVERY = 4  # physics steps between re-aiming the people along their paths


def _floor_friction(body: pymunk.Body, gravity, damping, dt: float) -> None:
    """A can sliding on the floor: its speed decays with a 50 ms time constant."""
    pymunk.Body.update_velocity(body, (0.0, 0.0), math.exp(-dt / 0.05), dt)
    body.angular_velocity = 0.0


class OfficeWorld:
    """One run's world.  `step()` advances physics by 1/physics_hz."""

    def __init__(self, scenario: Scenario, robot: RobotSpec | None = None, physics_hz: float = 200.0) -> None:
        self.scenario = scenario
        self.robot = robot or RobotSpec()
        self.dt = 1.0 / physics_hz
        self.steps = 0
        self.contacts = 0  # robot-vs-anything contact begin events, cumulative
        self.touched: list[tuple[float, str]] = []  # (time, solid name) of each contact
        self.base = Base(self.robot.base)
        seed = scenario.seed
        self.radius = self.robot.base.diameter / 2
        self.rings = {spec.name: IRRing(spec, self.radius, seed, i) for i, spec in enumerate(self.robot.rings)}
        self.compass = Compass(self.robot.compass, scenario.iron, seed)
        statics = scenario.static_solids()
        self._static_slices = {name: RingSlice.cut(statics, r.spec.height) for name, r in self.rings.items()}
        self._ring_cache: dict[str, tuple[int, np.ndarray]] = {}
        self._ring_last: dict[str, tuple[float, tuple[float, float, float]]] = {}  # time, pose
        self._movers: Callable[[], list[Solid]] | None = None  # the body's cans and hand, once they move
        self._can_bodies: dict[str, pymunk.Body] = {}
        self._can_placed: dict[str, tuple[float, float]] = {}
        self._build_space()

    # ----------------------------------------------------------------- construction
    def _build_space(self) -> None:
        sc, spec = self.scenario, self.robot.base
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        self.space = space
        self._names: dict[pymunk.Shape, str] = {}
        self._can_shapes: dict[str, pymunk.Shape] = {}
        for s in sc.static_solids():
            if s.z_bottom >= spec.height:
                continue  # above the robot's head
            if s.is_circle:
                shape = pymunk.Circle(space.static_body, s.radius, s.center)
            else:
                shape = pymunk.Poly(space.static_body, list(s.footprint))
            shape.friction, shape.collision_type = 0.5, STATIC
            self._names[shape] = s.name
            space.add(shape)
            if s.kind == "can":
                self._can_shapes[s.name] = shape
        self.people: list[tuple[pymunk.Body, pymunk.Body]] = []
        for p in sc.people:
            pair = []
            for leg_name, (x, y) in zip(("leg_l", "leg_r"), p.legs(0.0)):
                body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
                body.position = (x, y)
                shape = pymunk.Circle(body, p.leg_radius)
                shape.friction, shape.collision_type = 0.5, PERSON
                self._names[shape] = f"{p.name}.{leg_name}"
                space.add(body, shape)
                pair.append(body)
            self.people.append((pair[0], pair[1]))
        start = sc.start
        moment = 0.5 * spec.mass * self.radius ** 2
        self.body = pymunk.Body(spec.mass, moment)
        self.body.position, self.body.angle = (start.x, start.y), start.heading
        self.shape = pymunk.Circle(self.body, self.radius)
        self.shape.friction, self.shape.collision_type = 0.5, ROBOT
        self.drive = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.drive.position, self.drive.angle = (start.x, start.y), start.heading
        pivot = pymunk.PivotJoint(self.drive, self.body, (0, 0), (0, 0))
        pivot.max_bias, pivot.max_force = 0.0, spec.mass * TRACTION
        gear = pymunk.GearJoint(self.drive, self.body, 0.0, 1.0)
        gear.max_bias, gear.max_force = 0.0, moment * 20.0
        space.add(self.body, self.shape, self.drive, pivot, gear)
        space.on_collision(ROBOT, None, begin=self._on_contact)
        self._drive_set: tuple[float, float, float] | None = None

    def movable_cans(self, movers: Callable[[], list[Solid]]) -> None:
        """Cans become objects that move (the body's arm and hand move them, the base
        pushes floor cans): each is a disc placed by `place_can` -- on the floor a light
        dynamic one the base can shove (the floor's friction stops it within a
        centimetre or so), on a table a kinematic one -- and the IR rings see `movers()` (the cans and the hand
        where they are) instead of the cans in the static slices.  Called only when a
        circuit uses the arm, so a navigation run is untouched."""
        self._movers = movers
        floor = {s.name for s in self.scenario.static_solids() if s.kind == "can" and s.z_bottom < 0.01}
        for name, shape in self._can_shapes.items():
            self.space.remove(shape)
            if name in floor:
                body = pymunk.Body(CAN_MASS, pymunk.moment_for_circle(CAN_MASS, 0.0, shape.radius))
                body.velocity_func = _floor_friction
            else:
                body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            body.position = shape.offset
            disc = pymunk.Circle(body, shape.radius)
            disc.friction, disc.collision_type = 0.5, STATIC
            self._names[disc] = name
            self.space.add(body, disc)
            self._can_bodies[name] = body
            self._can_placed[name] = tuple(shape.offset)
        still = [s for s in self.scenario.static_solids() if s.kind != "can"]
        self._static_slices = {name: RingSlice.cut(still, r.spec.height) for name, r in self.rings.items()}

    def place_can(self, name: str, x: float, y: float) -> None:
        body = self._can_bodies.get(name)
        if body is None:
            return
        if tuple(body.position) != (x, y):
            body.position = (x, y)
            self.space.reindex_shapes_for_body(body)
        self._can_placed[name] = (x, y)

    def pushed_cans(self) -> dict[str, tuple[float, float]]:
        """Cans the base has shoved since they were last placed: name -> new (x, y)."""
        out: dict[str, tuple[float, float]] = {}
        for name, body in self._can_bodies.items():
            x, y = body.position
            if math.dist((x, y), self._can_placed[name]) > 1e-7:
                out[name] = (x, y)
        return out

    def _on_contact(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: object) -> None:
        self.contacts += 1
        other = arbiter.shapes[1] if arbiter.shapes[0] is self.shape else arbiter.shapes[0]
        self.touched.append((self.t, self._names.get(other, "?")))

    # ----------------------------------------------------------------- state
    @property
    def t(self) -> float:
        return self.steps * self.dt

    @property
    def pose(self) -> tuple[float, float, float]:
        """(x m, y m, heading rad CCW from east)."""
        p = self.body.position
        return p.x, p.y, self.body.angle

    @property
    def stalled(self) -> bool:
        return self.base.stalled

    # ----------------------------------------------------------------- dynamics
    def step(self) -> None:
        dt = self.dt
        if self.people and self.steps % PEOPLE_EVERY == 0:
            self._aim_people()
        v, w = self.base.step(self.t, dt)
        a = self.body.angle
        c, s = math.cos(a), math.sin(a)
        if (v, w, a) != self._drive_set:  # pymunk's attribute setters are slow; skip repeats
            self.drive.velocity = (v * c, v * s)
            self.drive.angular_velocity = w
            self._drive_set = (v, w, a)
        self.space.step(dt)
        self.steps += 1
        vel = self.body.velocity
        self.base.observe(vel.x * c + vel.y * s, dt)

    def _aim_people(self) -> None:
        """Snap each leg to its path and give it the velocity to reach the next point."""
        t, span = self.t, PEOPLE_EVERY * self.dt
        for p, (lb, rb) in zip(self.scenario.people, self.people):
            now, nxt = p.legs(t), p.legs(t + span)
            for body, a, b in ((lb, now[0], nxt[0]), (rb, now[1], nxt[1])):
                body.position = a
                body.velocity = ((b[0] - a[0]) / span, (b[1] - a[1]) / span)

    # ----------------------------------------------------------------- sensors
    def ring_bins(self, name: str) -> np.ndarray:
        """Range bins of ring `name` now (one reading per physics step, shared by its devices)."""
        hit = self._ring_cache.get(name)
        if hit is not None and hit[0] == self.steps:
            return hit[1]
        ring = self.rings[name]
        t = self.t
        moving = self.scenario.people_solids(t) if self.scenario.people else []
        if self._movers is not None:
            moving = moving + self._movers()
        x, y, h = self.pose
        last_t, last_pose = self._ring_last.get(name, (t - 0.1, None))
        bins = ring.read(x, y, h, self._static_slices[name], dt=t - last_t,
                         extra_false_rate=self._light_rate(ring, x, y, h), moving=moving, since=last_pose)
        self._ring_last[name] = (t, (x, y, h))
        self._ring_cache[name] = (self.steps, bins)
        return bins

    def last_bins(self, name: str) -> np.ndarray | None:
        """The ring's most recent reading, without taking a new one (a new reading would
        consume noise draws and so change the run)."""
        hit = self._ring_cache.get(name)
        return None if hit is None else hit[1]

    def _light_rate(self, ring: IRRing, x: float, y: float, h: float) -> np.ndarray | float:
        """Extra false triggers/s for sensors facing a bright lamp they are near."""
        if not self.scenario.lights:
            return 0.0
        rate = np.zeros(ring.spec.count)
        dirs = h + ring.beam_directions()
        for lamp in self.scenario.lights:
            dx, dy = lamp.center[0] - x, lamp.center[1] - y
            if dx * dx + dy * dy <= lamp.radius ** 2:
                facing = np.cos(dirs - math.atan2(dy, dx)) > 0.5
                rate = rate + lamp.rate * facing
        return rate

    def read_compass(self, bits: int) -> int:
        x, y, h = self.pose
        return self.compass.read(self.t, x, y, h, bits)

    # ----------------------------------------------------------------- devices
    def devices(self) -> dict[str, Device]:
        """Every device the binding can name."""
        out: dict[str, Device] = {}
        for name, ring in self.rings.items():
            spec, present = ring.spec, np.array(ring.spec.present)

            def seen(width: int, name: str = name, n: int = spec.count, present=present, level: int = 1) -> int:
                mask = self.ring_bins(name) >= level
                return pack_bits(mask if width == n else mask[present])

            widths = tuple(sorted({spec.count, len(spec.present)}))
            out[f"ir.{name}"] = SensorDevice(f"ir.{name}", "bits", widths, 10.0, seen,
                                             f"{name} ring: bit i = sensor i sees something")
            for level in (2, 3):
                out[f"ir.{name}.level{level}"] = SensorDevice(
                    f"ir.{name}.level{level}", "bits", widths, 10.0,
                    lambda w, f=seen, lv=level: f(w, level=lv), f"{name} ring: sensors at range bin >= {level}")
            out[f"ir.{name}.range"] = SensorDevice(
                f"ir.{name}.range", "uint", (2 * spec.count,), 10.0,
                lambda w, name=name: pack_bins(self.ring_bins(name)), "2-bit range bin per sensor, sensor i at bits 2i")
            for i in range(spec.count):
                out[f"ir.{name}.{i}"] = SensorDevice(
                    f"ir.{name}.{i}", "uint", (2,), 10.0,
                    lambda w, name=name, i=i: int(self.ring_bins(name)[i]), f"range bin 0..3 of {name} sensor {i}")
        bits = self.robot.compass.bits
        out["compass"] = SensorDevice("compass", "uint", tuple(range(1, bits + 1)), 10.0,
                                      lambda w: self.read_compass(bits) >> (bits - w),
                                      "bearing clockwise from north, 2^width codes per turn")
        out["base.stalled"] = SensorDevice("base.stalled", "bit", (1,), 10.0, lambda w: int(self.base.stalled),
                                           "the base is driving but the robot is not moving")
        out["contacts"] = SensorDevice("contacts", "uint", None, 200.0,
                                       lambda w: min(self.contacts, (1 << w) - 1), "robot contact count (saturating)")
        out["base.translate"] = ActuatorDevice("base.translate", TRANSLATE, "hold", self._set_translate,
                                               TRANSLATE_ALIASES, "drive forward / back / hold")
        out["base.rotate"] = ActuatorDevice("base.rotate", ROTATE, "hold", self._set_rotate,
                                            ROTATE_ALIASES, "turn left (CCW) / right / hold; graded: a rate",
                                            rate=self._set_rotate_rate, rate_signs={"left": 1, "right": -1})
        return out

    def _set_translate(self, cmd: str) -> None:
        self.base.command(self.t, translate=cmd)

    def _set_rotate(self, cmd: str) -> None:
        self.base.command(self.t, rotate=cmd)

    def _set_rotate_rate(self, d: float) -> None:
        self.base.command(self.t, rotate=d)
