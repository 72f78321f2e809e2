"""The arm's workspace: a pymunk side view through the arm's plane, coupled to the robot
pose in the top-down world (§3, figures 3-2, 3-9, 3-12, 3-16).

The scene arrives as the same list of `Solid`s every other model reads plus a robot pose
(x, y, heading).  We move it into the arm frame (u forward of the body's front edge,
w lateral to the left, z up) and build:

  * static boxes for every non-can solid that cuts the slab swept by the hand
    (|w| <= hand half-width): table tops and their edges, books and barriers, pedestals,
    walls.  A solid is represented by the u-extent of its footprint inside the slab
    (a concave footprint with two separate runs becomes one box -- a simplification).
  * a dynamic box per can (side view of an upright cylinder), carrying its lateral
    offset w from the arm plane as extra state.  Fingers only touch a can whose lateral
    span overlaps a finger; a can between the fingers passes between them.  The grab
    zone is +-0.75" (4.25" opening, 2.6" can); the crossed IRs see about three times
    wider (figure 3-5).
  * the hand: a rotation-locked body (parallelogram linkage) pulled by a spring towards
    the arm servos' target -- the spring force is the servo error of figure 3-3, which is
    what presses on tables and cans.

Turning the base (`set_pose`) re-expresses every free can and the statics in the new arm
frame, so a can's lateral offset changes exactly as the rotation dictates.
Determinism: one `numpy.random.Generator` per component, all derived from `seed`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np
import pymunk

from .arm import Arm, ArmGeometry
from .gripper import LBF, Gripper
from .hand_sensors import (
    HAND_SENSOR_HZ, MUTANT_HZ, POSITION_PREDICATES, Cylinder, HandGeometry, MotionPredicate, Prism,
    crossed_ir, encode_force, encode_separation, position_predicates, quarter_inch,
)
from .solids import CAN_MASS, INCH, Solid

Pose = tuple[float, float, float]

BODY_RADIUS = 9.0 * INCH  # 18" diameter robot (§1)
CAN_HEIGHT = 4.83 * INCH

# The side view keeps solids within this of the base's centre (_StillSolids.near): its reach
# (u <= 2 m beyond the body, |w| <= the hand's half width) and the hand IRs' 12" around a
# hand within the arm's ~1 m, with a margin.
CULL_RADIUS = 3.0

CT_STATIC, CT_CAN, CT_FINGER, CT_PALM = 1, 2, 3, 4
_UPRIGHT = math.radians(25)  # a can tipped less than this stands


def world_to_arm(pose: Pose, xy: tuple[float, float]) -> tuple[float, float]:
    """World point -> (u, w) in the arm frame."""
    x, y, th = pose
    dx, dy = xy[0] - x, xy[1] - y
    c, s = math.cos(th), math.sin(th)
    return (c * dx + s * dy - BODY_RADIUS, -s * dx + c * dy)


def arm_to_world(pose: Pose, uw: tuple[float, float]) -> tuple[float, float]:
    x, y, th = pose
    fx, fy = uw[0] + BODY_RADIUS, uw[1]
    c, s = math.cos(th), math.sin(th)
    return (x + c * fx - s * fy, y + s * fx + c * fy)


def slab_extent(pose: Pose, s: Solid, half: float, poly: np.ndarray | None = None) -> tuple[float, float] | None:
    """The u-extent of solid `s` inside the hand's slab |w| <= half of the arm plane at
    `pose` (None: it does not cut the slab, or lies outside the side view's reach).
    `poly`: its footprint already in the arm frame, when the caller has it."""
    if s.footprint is None:
        assert s.center is not None and s.radius is not None  # a round solid
        cu, cw = world_to_arm(pose, s.center)
        r = float(s.radius)
        if abs(cw) - r > half:
            return None
        du = math.sqrt(max(0.0, r * r - max(0.0, abs(cw) - half) ** 2))
        ext: tuple[float, float] | None = (cu - du, cu + du)
    else:
        if poly is None:
            poly = np.array([world_to_arm(pose, p) for p in s.footprint])
        ext = _clip_slab(poly, half)
    if ext is None or ext[1] < -0.3 or ext[0] > 2.0:
        return None
    return ext


def _still(body: pymunk.Body, gravity, damping, dt) -> None:
    """velocity_func of a frozen can: no gravity, no motion."""
    body.velocity = (0.0, 0.0)


def _clip_slab(poly: np.ndarray, half: float) -> tuple[float, float] | None:
    """u-extent of a polygon (u, w vertices) inside |w| <= half (Sutherland-Hodgman)."""
    ws = poly[:, 1]
    if ws.min() > half or ws.max() < -half:  # wholly to one side: clipped to nothing
        return None
    if ws.min() >= -half and ws.max() <= half:  # wholly inside: the clip keeps every vertex
        return (float(poly[:, 0].min()), float(poly[:, 0].max()))
    return _clip_points(poly.tolist(), half)  # Python floats: the same doubles, without numpy's per-scalar cost


def _clip_points(pts: list, half: float) -> tuple[float, float] | None:
    """_clip_slab's Sutherland-Hodgman on a list of (u, w) vertices."""
    for sign in (+1, -1):
        out: list = []
        n = len(pts)
        for i in range(n):
            a, b = pts[i], pts[(i + 1) % n]
            ina, inb = sign * a[1] <= half, sign * b[1] <= half
            if ina:
                out.append(a)
            if ina != inb:
                t = (sign * half - a[1]) / (b[1] - a[1])
                out.append((a[0] + t * (b[0] - a[0]), sign * half))
        pts = out
        if not pts:
            return None
    us = [p[0] for p in pts]
    return (min(us), max(us))


@dataclass(frozen=True)
class _StillSolids:
    """The scene's non-can solids as arrays for `HandWorld._build_statics`: every
    footprint's vertices in one array (polygon p is vertices[starts[p]:ends[p]]) and every
    solid's world bounding box."""

    solids: list[Solid]
    poly_of: list[int]      # solid i's polygon index, -1 for a round solid
    vertices: np.ndarray    # (V, 2) world
    starts: np.ndarray      # (P,)
    ends: list[int]
    boxes: np.ndarray       # (len(solids), 4) xmin, ymin, xmax, ymax
    polygonal: np.ndarray   # mask of the solids with a footprint (the rest are round)

    @classmethod
    def of(cls, solids: Sequence[Solid]) -> "_StillSolids":
        keep = [s for s in solids if s.kind != "can"]
        rows: list[tuple[float, float, float, float]] = []
        poly_of: list[int] = []
        verts: list[tuple[float, float]] = []
        starts: list[int] = []
        ends: list[int] = []
        for s in keep:
            if s.footprint is None:
                assert s.center is not None and s.radius is not None  # a round solid
                r = float(s.radius)
                rows.append((s.center[0] - r, s.center[1] - r, s.center[0] + r, s.center[1] + r))
                poly_of.append(-1)
            else:
                xs, ys = [p[0] for p in s.footprint], [p[1] for p in s.footprint]
                rows.append((min(xs), min(ys), max(xs), max(ys)))
                poly_of.append(len(starts))
                starts.append(len(verts))
                verts += [tuple(p) for p in s.footprint]
                ends.append(len(verts))
        return cls(keep, poly_of, np.array(verts, dtype=float).reshape(-1, 2), np.array(starts, dtype=np.intp),
                   ends, np.array(rows, dtype=float).reshape(-1, 4), np.array(poly_of, dtype=np.intp) >= 0)

    def near(self, x: float, y: float) -> np.ndarray:
        """Mask of the solids whose bounding box comes within CULL_RADIUS of (x, y).
        Farther ones neither cut the slab within its reach (u <= 2 m) nor come within the
        hand IRs' 12" of a hand the arm can carry, so the statics built from the
        survivors are the ones built from all of them."""
        box = self.boxes
        dx = np.maximum(np.maximum(box[:, 0] - x, 0.0), x - box[:, 2])
        dy = np.maximum(np.maximum(box[:, 1] - y, 0.0), y - box[:, 3])
        return np.hypot(dx, dy) <= CULL_RADIUS


@dataclass
class CanState:
    solid: Solid
    body: pymunk.Body
    shape: pymunk.Poly
    w: float
    radius: float
    height: float
    joint: pymunk.Constraint | None = None
    lock: pymunk.Constraint | None = None  # the grip's friction against the can turning in the fingers
    frozen: bool = False  # off the arm's plane: held still (HandWorld._freeze_far_cans)

    @property
    def grasped(self) -> bool:
        return self.joint is not None

    @property
    def upright(self) -> bool:
        a = (self.body.angle + math.pi) % (2 * math.pi) - math.pi
        return abs(a) < _UPRIGHT


@dataclass
class HandWorld:
    """Arm + gripper + hand sensors in a side-view physics world.

    step(dt, arm_command, hand_command): arm_command is an index into ARM_DIRECTIONS
    (0 = stop), hand_command the two-wire code (0b01 close, 0b10 open, 0b11 stay).
    sensors() -> {device name: int} (see hand_sensors.py for the encodings).
    """

    solids: Sequence[Solid]
    pose: Pose = (0.0, 0.0, 0.0)
    seed: int | Sequence[int] = 0  # an int or a [seed, component] list (numpy SeedSequence entropy)
    arm_geometry: ArmGeometry = field(default_factory=ArmGeometry)
    hand_geometry: HandGeometry = field(default_factory=HandGeometry)
    physics_dt: float = 1.0 / 240.0
    servo_stiffness: float = 1600.0   # N/m: ~4.5 lb at the 1/2" integrator limit
    hand_mass: float = 0.5
    grip_friction: float = 0.8
    tips_before_wrist: bool = True  # False: the wrist feels every fingertip load (the earlier model)
    palm_rocks_wrist: bool = True  # False: a load on the palm is felt by no sensor (the earlier model)
    # Not in TR 1151 as a number: the hand IRs' "high levels of electrical and motor noise"
    # (§3.2), as a Gaussian offset (this standard deviation) of each sensor's threshold on
    # the returned fraction of its cone, drawn per sample.  0: noiseless (the earlier model).
    ir_noise: float = 0.0

    def __post_init__(self) -> None:
        seeds = np.random.SeedSequence(self.seed).spawn(3)  # the first two as before: arm, gripper
        self.arm = Arm(self.arm_geometry, rng=np.random.default_rng(seeds[0]))
        self.gripper = Gripper(rng=np.random.default_rng(seeds[1]))
        self._ir_rng = np.random.default_rng(seeds[2])
        self.time = 0.0
        self.space = pymunk.Space()
        self.space.gravity = (0.0, -9.81)
        self.space.iterations = 20
        self._statics: list[pymunk.Shape] = []
        self._targets: list[Cylinder | Prism] | None = None  # _static_targets, made on first use
        self._targets_of: tuple[Pose, np.ndarray, np.ndarray, np.ndarray] | None = None  # what they are made from
        self._fixed: list[pymunk.Shape] | None = None  # the statics that do not move with the pose
        self._still: _StillSolids | None = None  # the non-can solids as arrays, built on first use
        self.swept: set[str] = set()  # solids left out at the last rebuild: they came in sideways through the arm
        self.cans: list[CanState] = []
        self._finger_contacts: dict[int, tuple[bool, bool]] = {}
        self._tips: list[bool] = [False] * 4   # LF LB RF RB, from the last physics step
        self._wrist = False
        self._build_hand()
        self._build_statics()
        for s in self.solids:
            if s.kind == "can":
                self._add_can(s)
        self.space.on_collision(CT_FINGER, CT_CAN, pre_solve=self._finger_can)
        self.space.on_collision(CT_PALM, CT_CAN, pre_solve=self._palm_can)
        self.motion = MotionPredicate()
        self._raw: dict[str, int] = {}
        self._sampled: dict[str, int] = {}
        self._next_hand = 0.0
        self._next_mutant = 0.0
        self._sample(force=True)

    # -- construction ---------------------------------------------------------------
    @property
    def hand_half_width(self) -> float:
        return self.gripper.max_separation / 2 + self.hand_geometry.finger_thickness

    def _build_hand(self) -> None:
        hg = self.hand_geometry
        self.hand_body = pymunk.Body(self.hand_mass, float("inf"))
        self.hand_body.position = tuple(self.arm.hand)

        damping = 2.0 * math.sqrt(self.servo_stiffness * self.hand_mass)

        def servo_damping(body: pymunk.Body, gravity, _damping, dt) -> None:
            # pymunk's DampedSpring damps only along its axis; with a zero rest length the
            # motion across it was undamped and the hand orbited its target (0.07" at
            # 5 Hz after every change of direction).  The servo damps every direction:
            # here the component across the error, at the spring's own coefficient.
            vx, vy = body.velocity
            tx, ty = self.target_body.position
            px, py = body.position
            ex, ey = tx - px, ty - py
            n2 = ex * ex + ey * ey
            along = (vx * ex + vy * ey) / n2 if n2 > 1e-18 else 0.0
            g = -damping / self.hand_mass
            pymunk.Body.update_velocity(body, (g * (vx - along * ex), g * (vy - along * ey)), 1.0, dt)

        self.hand_body.velocity_func = servo_damping
        d = hg.finger_depth
        self.finger_shape = pymunk.Poly(self.hand_body, [(-d / 2, 0), (d / 2, 0), (d / 2, hg.finger_length),
                                                          (-d / 2, hg.finger_length)], radius=0.0)
        z0, z1 = hg.finger_length, hg.finger_length + hg.palm_height
        # The palm sits just behind the fingers' leading edge, so the fingers (on the wrist
        # pivot) are what runs into things first (§3.4 UNCRASH).
        self.palm_shape = pymunk.Poly(self.hand_body, [(-d / 2 - 0.5 * INCH, z0), (d / 2 - 0.1 * INCH, z0),
                                                        (d / 2 - 0.1 * INCH, z1), (-d / 2 - 0.5 * INCH, z1)])
        for sh, ct in ((self.finger_shape, CT_FINGER), (self.palm_shape, CT_PALM)):
            sh.collision_type = ct
            sh.friction = 0.6
            sh.filter = pymunk.ShapeFilter(group=1)
        self.target_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.target_body.position = tuple(self.arm.target)
        self.servo_spring = pymunk.DampedSpring(self.target_body, self.hand_body, (0, 0), (0, 0), 0.0,
                                                self.servo_stiffness, damping)
        self.space.add(self.hand_body, self.finger_shape, self.palm_shape, self.target_body, self.servo_spring)

    def _still_solids(self) -> "_StillSolids":
        if self._still is None:
            self._still = _StillSolids.of(self.solids)
        return self._still

    def _build_statics(self) -> None:
        """Rebuild the side view's statics at the current pose.  The footprints are moved
        into the arm frame all at once and clipped to the slab by their bounds (most lie
        wholly inside or beside it); only those that straddle an edge of the slab go
        through the polygon clip.  The same operations per vertex, so the same numbers.
        The hand IRs' targets (`_static_targets`) are made from the same arrays when a
        hand sensor sample first asks for them: a rebuild happens every millimetre of base
        motion, a sample 10 times a second."""
        for sh in self._statics:
            self.space.remove(sh)
        if self._fixed is None:  # the floor and the body's front: the same in every arm frame
            self._fixed = [pymunk.Segment(self.space.static_body, (-1.0, 0.0), (3.0, 0.0), 0.0),
                           pymunk.Poly(self.space.static_body, [(-0.5, 0), (0, 0), (0, 44 * INCH), (-0.5, 44 * INCH)])]
        extras = list(self._fixed)
        half = self.hand_half_width
        still = self._still_solids()
        x, y, th = self.pose
        c, sn = math.cos(th), math.sin(th)
        dx, dy = still.vertices[:, 0] - x, still.vertices[:, 1] - y
        u, w = c * dx + sn * dy - BODY_RADIUS, -sn * dx + c * dy
        near = still.near(x, y)
        self._targets_of = (self.pose, u, w, near)
        self._targets = None
        cut = near.copy()  # the solids that may cut the slab within reach
        swept: set[str] = set()
        band = self._hand_band()
        if len(u):
            starts = still.starts
            wmin, wmax = np.minimum.reduceat(w, starts), np.maximum.reduceat(w, starts)
            umin, umax = np.minimum.reduceat(u, starts), np.maximum.reduceat(u, starts)
            # not wholly beside the slab, nor wholly behind or beyond its reach (with a margin
            # for the clip's rounding: a clipped vertex lies between two of the polygon's)
            cut[still.polygonal] &= ((wmin <= half) & (wmax >= -half)
                                     & (umax >= -0.3 - 1e-9) & (umin <= 2.0 + 1e-9))
            inside = ((wmin >= -half) & (wmax <= half)).tolist()
            umin, umax = umin.tolist(), umax.tolist()
        for i in np.nonzero(cut)[0].tolist():
            s = still.solids[i]
            p = still.poly_of[i]
            ext: tuple[float, float] | None
            if p < 0:
                ext = slab_extent(self.pose, s, half)
            else:
                if inside[p]:  # wholly inside: the clip keeps every vertex
                    ext = (umin[p], umax[p])
                else:
                    a, b = still.starts[p], still.ends[p]
                    ext = _clip_points(list(zip(u[a:b].tolist(), w[a:b].tolist())), half)
                if ext is None or ext[1] < -0.3 or ext[0] > 2.0:
                    continue
            if ext is None:
                continue
            if _between_body_and_hand(ext, s, band):
                swept.add(s.name)
                continue
            extras.append(pymunk.Poly(self.space.static_body, [(ext[0], s.z_bottom), (ext[1], s.z_bottom),
                                                               (ext[1], s.z_top), (ext[0], s.z_top)]))
        for sh in extras:
            sh.collision_type = CT_STATIC
            sh.friction = 0.6
        self.space.add(*extras)
        self._statics = extras
        self.swept = swept

    def _hand_band(self) -> tuple[float, float, float]:
        """The hand's u (its centre) and the heights it spans, for `_between_body_and_hand`."""
        hg = self.hand_geometry
        hx, hz = self.hand_body.position
        return hx, hz, hz + hg.finger_length + hg.palm_height

    @property
    def _static_targets(self) -> list[Cylinder | Prism]:
        """3D primitives (arm frame) of the still solids near the base at the last rebuild."""
        if self._targets is None:
            assert self._targets_of is not None  # __post_init__ builds the statics
            pose, u, w, near = self._targets_of
            still = self._still_solids()
            out: list[Cylinder | Prism] = []
            for i in np.nonzero(near)[0].tolist():
                s = still.solids[i]
                p = still.poly_of[i]
                if p < 0:
                    cu, cw = world_to_arm(pose, s.center)
                    m = s.material
                    out.append(Cylinder(cu, cw, s.z_bottom, s.z_top, float(s.radius), m.albedo,
                                        m.top_glossy or m.glossy))
                else:
                    a, b = still.starts[p], still.ends[p]
                    out.append(Prism(np.column_stack((u[a:b], w[a:b])), s.z_bottom, s.z_top, s.material.albedo))
            self._targets = out
        return self._targets

    def _add_can(self, s: Solid) -> None:
        r = float(s.radius) if s.radius else 1.3 * INCH
        h = s.z_top - s.z_bottom
        u, w = world_to_arm(self.pose, s.center)
        body = pymunk.Body(CAN_MASS, pymunk.moment_for_box(CAN_MASS, (2 * r, h)))
        body.position = (u, s.z_bottom + h / 2)
        shape = pymunk.Poly.create_box(body, (2 * r, h))
        shape.collision_type = CT_CAN
        shape.friction = 0.8  # x 0.6 on tables: pushed low it slides, hit high it tips
        self.space.add(body, shape)
        self.cans.append(CanState(s, body, shape, w, r, h))
        self._freeze_far_cans()

    # -- lateral collision filtering (the side view hides w) -------------------------------
    def _can_of(self, arbiter: pymunk.Arbiter) -> CanState | None:
        for sh in arbiter.shapes:
            for c in self.cans:
                if c.shape is sh:
                    return c
        return None

    def _finger_can(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        c = self._can_of(arbiter)
        if c is None or c.grasped:
            arbiter.process_collision = False
            return
        half, t = self.gripper.separation / 2, self.hand_geometry.finger_thickness
        lo, hi = c.w - c.radius, c.w + c.radius
        left = hi > half and lo < half + t
        right = lo < -half and hi > -half - t
        self._finger_contacts[id(c)] = (left, right)
        arbiter.process_collision = left or right

    def _palm_can(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data) -> None:
        c = self._can_of(arbiter)
        ok = c is not None and not c.grasped and abs(c.w) - c.radius < self.hand_half_width
        arbiter.process_collision = bool(ok)

    # -- pose coupling --------------------------------------------------------------------
    def set_pose(self, pose: Pose, rebuild: bool = True) -> None:
        """The base moved: re-express free cans (and, with `rebuild`, the statics) in the
        new arm frame.  The co-simulation rebuilds the statics only every millimetre or
        so of base motion; the cans move exactly every step."""
        old = self.pose
        for c in self.cans:
            if c.grasped:
                continue
            pos = c.body.position
            xy = arm_to_world(old, (pos.x, c.w))
            u, w = world_to_arm(pose, xy)
            c.body.position = (u, pos.y)
            c.w = w
            self.space.reindex_shapes_for_body(c.body)
        self.pose = pose
        if rebuild:
            self._build_statics()
        self._freeze_far_cans()

    def _freeze_far_cans(self) -> None:
        """A can well off the arm's plane stands on a support the side view does not
        contain (only solids cutting the hand's slab are built): hold it still and out of
        every collision until the base turns it back towards the plane."""
        reach = self.hand_half_width + 1.0 * INCH
        for c in self.cans:
            if c.grasped:
                continue
            u = c.body.position.x
            far = abs(c.w) - c.radius > reach or not -0.3 < u < 2.0
            if far == c.frozen:
                continue
            c.frozen = far
            if far:
                c.body.velocity, c.body.angular_velocity = (0.0, 0.0), 0.0
                c.body.velocity_func = _still
                c.shape.filter = pymunk.ShapeFilter(categories=0, mask=0)
            else:
                c.body.velocity_func = pymunk.Body.update_velocity
                c.shape.filter = pymunk.ShapeFilter()

    def move_can(self, name: str, xy: tuple[float, float]) -> None:
        """Something outside the side view (the base) moved a free can to world `xy`."""
        for c in self.cans:
            if c.solid.name == name and not c.grasped:
                u, w = world_to_arm(self.pose, xy)
                c.body.position = (u, c.body.position.y)
                c.w = w
                self.space.reindex_shapes_for_body(c.body)
        self._freeze_far_cans()

    def can_world_position(self, c: CanState) -> tuple[float, float, float]:
        x, y = arm_to_world(self.pose, (c.body.position.x, c.w))
        return (x, y, c.body.position.y - c.height / 2)

    # -- stepping ---------------------------------------------------------------------------
    def step(self, dt: float, arm_command: int | str, hand_command: int) -> None:
        n = max(1, int(round(dt / self.physics_dt)))
        h = dt / n
        for _ in range(n):
            self._substep(h, arm_command, hand_command)

    def _substep(self, dt: float, arm_command: int | str, hand_command: int) -> None:
        self.arm.step(dt, arm_command)
        self.target_body.position = tuple(self.arm.target)
        self.target_body.velocity = (0.0, 0.0)
        self._update_grasp()
        self.gripper.step(dt, hand_command)
        self._finger_contacts.clear()
        self.space.step(dt)
        self.arm.set_actual(np.array(self.hand_body.position))
        self.time += dt
        self._measure(dt)
        self._sample()

    def _in_jaws(self, c: CanState) -> bool:
        """An upright can between the fingers.  A can knocked over is not graspable (the
        swivel failures of §3.7): lying, it is wider than the fingers' reach round it."""
        if not abs(c.w) < self.gripper.separation / 2 or not c.upright:  # the cheap tests first
            return False
        hx, hz = self.hand_body.position
        d = self.hand_geometry.finger_depth
        cx, cz = c.body.position
        return (abs(cx - hx) < d / 2 and cz - c.height / 2 < hz + self.hand_geometry.finger_length
                and cz + c.height / 2 > hz + 0.3 * INCH and abs(c.w) < self.gripper.separation / 2)

    def _update_grasp(self) -> None:
        g = self.gripper
        holder = next((c for c in self.cans if c.grasped), None)
        if holder is not None:
            assert holder.joint is not None and holder.lock is not None
            if g.separation > 2 * holder.radius + 0.05 * INCH:
                self.space.remove(holder.joint, holder.lock)
                holder.joint = holder.lock = None
                holder.shape.filter = pymunk.ShapeFilter()
                g.obstacle = None
            else:
                holder.joint.max_force = self.grip_friction * 2 * max(g.grip_force, 0.2 * LBF)
                holder.lock.max_force = holder.joint.max_force * holder.radius
            return
        g.obstacle = None
        for c in self.cans:
            if not self._in_jaws(c):
                continue
            half = g.separation / 2
            if abs(c.w) + c.radius > half:  # a closing finger pushes the can to the middle
                c.w = math.copysign(max(0.0, half - c.radius), c.w)
            if g.separation <= 2 * c.radius + 0.02 * INCH:
                g.obstacle = 2 * c.radius * 0.98  # rubber tubes give a little
                c.w = 0.0
                j = pymunk.PivotJoint(self.hand_body, c.body, tuple(c.body.position))
                j.max_force = self.grip_friction * 2 * max(g.grip_force, 0.2 * LBF)
                j.collide_bodies = False
                c.joint = j
                # the rubber-tubed fingers also resist the can turning between them
                c.lock = pymunk.GearJoint(self.hand_body, c.body, c.body.angle, 1.0)
                c.lock.max_force = j.max_force * c.radius
                c.lock.collide_bodies = False
                c.shape.filter = pymunk.ShapeFilter(group=1)
                self.space.add(j, c.lock)
            break

    # -- sensing -------------------------------------------------------------------------------
    def _measure(self, dt: float) -> None:
        """Turn this step's contact impulses into tip and wrist switch states."""
        hg = self.hand_geometry
        hx, hz = self.hand_body.position
        pivot = np.array([hx + hg.wrist_pivot[0], hz + hg.wrist_pivot[1]])
        tips = [0.0, 0.0, 0.0, 0.0]  # LF LB RF RB
        torque = 0.0

        def visit(arb: pymunk.Arbiter) -> None:
            nonlocal torque
            a, b = arb.shapes
            mine = a if a.body is self.hand_body else b
            palm = mine is self.palm_shape
            if mine is not self.finger_shape and not (palm and self.palm_rocks_wrist):
                return
            J = arb.total_impulse
            f = np.array([J.x, J.y]) / dt
            if a.body is not self.hand_body:
                f = -f
            pts = [np.array(p.point_a if a.body is self.hand_body else p.point_b) for p in arb.contact_point_set.points]
            if not pts:
                return
            c = self._can_of(arb)
            fingers = self._finger_contacts.get(id(c), (True, True)) if c is not None else (True, True)
            # Tip switches: one near the front and one near the back of each fingertip
            # (3/8" buttons); the contact patch spans the contact points' u-range.
            # Not in TR 1151 as a mechanism: the palm (the cross-piece the fingers hang
            # from, the IRs on its leading edge) is part of the finger assembly "pivoted
            # at its front edge", so a can top pushing up under it, behind the pivot,
            # rocks the wrist back like a fingertip load.  TR 1151 counts "the whole
            # area above and behind the soda can" as the pre-image; without this a hand
            # that came down over a can rested on its top, felt by nothing (docs/arm.md).
            low = [] if palm else [p for p in pts if p[1] < hz + 0.2 * INCH]
            carried = 0.0  # the part of a fingertip load the pressed tip switches take
            if low and f[1] > 0:
                u0 = min(p[0] for p in low) - hg.tip_switch_radius
                u1 = max(p[0] for p in low) + hg.tip_switch_radius
                pressed = [k for k, su in enumerate((hx + hg.tip_switch_u, hx - hg.tip_switch_u))
                           if u0 <= su <= u1]
                on = [k for k, touching in enumerate(fingers) if touching]
                if pressed and on:
                    for k in on:
                        for fb in pressed:
                            tips[2 * k + fb] += f[1] / (len(on) * len(pressed))
                    carried = min(1.0, hg.tip_switch_force * len(on) * len(pressed) / f[1]) \
                        if self.tips_before_wrist else 0.0
            # Not in TR 1151: a fingertip load reaches the wrist only beyond what closes
            # the tip switches it presses -- TR 1151's wrist is "also triggered if a
            # *significant* upward force is applied to the fingertips" (§3.2).  Without
            # this the wrist fired 0.07 s (straight down) to 0.5 s (skim) before the tips
            # on every landing: UNCRASH's pattern, wrist without tips.
            share = f * (1.0 - carried) / len(pts)
            for p in pts:
                r = p - pivot
                torque += r[0] * share[1] - r[1] * share[0]

        self.hand_body.each_arbiter(visit)
        for c in self.cans:
            if c.joint is not None:
                # A held can pressed onto a surface pushes up on the fingers through the
                # grip, at the can's centre: behind the front-edge pivot, so it rocks the
                # wrist back (§3.3 DEPOSIT, §3.4 DIAGONAL).
                up = self._support_force(c, dt)
                torque += (c.body.position.x - pivot[0]) * up
        self._tips = [t >= hg.tip_switch_force for t in tips]
        self._wrist = -torque > hg.wrist_torque

    def _support_force(self, c: CanState, dt: float) -> float:
        """Upward force that the surfaces under a held can push back with (N)."""
        total = 0.0

        def visit(arb: pymunk.Arbiter) -> None:
            nonlocal total
            a, b = arb.shapes
            J = arb.total_impulse
            fy = J.y if a.body is c.body else -J.y  # total_impulse acts on shapes[0]
            total += max(0.0, fy)

        c.body.each_arbiter(visit)
        return total / dt

    def ir_targets(self, near: float = 12.0 * INCH) -> list[Cylinder | Prism]:
        """3D primitives (arm frame) within `near` of the hand: what the crossed IRs can see."""
        hx, hz = self.hand_body.position

        def close(t: Cylinder | Prism) -> bool:
            if t.z0 > hz + near or t.z1 < hz - near:
                return False
            if isinstance(t, Cylinder):
                return math.hypot(t.u - hx, t.w) - t.r < near
            lo, hi = t.poly.min(axis=0), t.poly.max(axis=0)
            du = max(lo[0] - hx, 0.0, hx - hi[0])
            dw = max(lo[1], 0.0, -hi[1])
            return math.hypot(du, dw) < near

        out: list[Cylinder | Prism] = [t for t in self._static_targets if close(t)]
        for c in self.cans:
            if c.grasped:
                continue
            cu, cz = c.body.position
            if c.upright:
                m = c.solid.material
                out.append(Cylinder(cu, c.w, cz - c.height / 2, cz + c.height / 2, c.radius,
                                    m.albedo, m.top_glossy or m.glossy))
            else:
                hl = c.height / 2
                poly = np.array([(cu - hl, c.w - c.radius), (cu + hl, c.w - c.radius),
                                 (cu + hl, c.w + c.radius), (cu - hl, c.w + c.radius)])
                out.append(Prism(poly, cz - c.radius, cz + c.radius, c.solid.material.albedo))
        return out

    def _beam(self) -> bool:
        hg = self.hand_geometry
        hx, hz = self.hand_body.position
        p = (hx + hg.beam_u, hz + hg.beam_height)
        half = self.gripper.separation / 2
        for c in self.cans:
            if abs(c.w) - c.radius < half and c.shape.point_query(p).distance <= 0:
                return True
        for sh in self._statics:
            if sh.point_query(p).distance <= 0:
                return True
        return False

    def _sample(self, force: bool = False) -> None:
        hand_uz = np.array(self.hand_body.position)
        self.motion.update(self.time, hand_uz)
        if force or self.time >= self._next_hand:
            self._next_hand += 1.0 / HAND_SENSOR_HZ
            tips = self._tips
            noise = (tuple(self.ir_noise * self._ir_rng.standard_normal(2)) if self.ir_noise > 0
                     else (0.0, 0.0))
            left, right = crossed_ir(self.hand_geometry, tuple(hand_uz), self.ir_targets(), noise)
            bits = sum(1 << k for k, on in enumerate(tips) if on)
            self._sampled.update({
                "hand.beam": int(self._beam()), "hand.tips": bits, "hand.tip": int(bits != 0),
                "hand.wrist": int(self._wrist),
                "hand.ir_left": int(left), "hand.ir_right": int(right),
            })
        if force or self.time >= self._next_mutant:
            self._next_mutant += 1.0 / MUTANT_HZ
            g = self.gripper
            lo, hi, ab = g.regions.classify(g.force)
            # arm.x/arm.y come from the joint angles (the pots), i.e. the actual hand.
            xy = self.arm.geometry.fk(self.arm.q_actual)
            preds = position_predicates(self.arm.geometry, (float(xy[0]), float(xy[1])))
            self._sampled.update({
                "arm.x": quarter_inch(float(xy[0])), "arm.y": quarter_inch(float(xy[1])),
                "hand.sep": encode_separation(g.separation), "hand.force": encode_force(g.force),
                "hand.force_lo": int(lo), "hand.force_hi": int(hi), "hand.abs_force_hi": int(ab),
                **{f"arm.{p}": int(preds[p]) for p in POSITION_PREDICATES},
            })
        self._sampled["arm.stopped"] = int(self.motion.stopped)

    def sensors(self) -> dict[str, int]:
        return dict(self._sampled)

    def sensor(self, name: str) -> int:
        """One device's held value (`sensors()[name]` without copying them all)."""
        return self._sampled[name]

    # -- conveniences for tests and scenarios ------------------------------------------------
    def place_hand(self, hand: tuple[float, float]) -> None:
        """Teleport the arm (servos at rest) and the hand body."""
        self.arm.place(hand)
        self.hand_body.position = tuple(self.arm.hand)
        self.hand_body.velocity = (0.0, 0.0)
        self.target_body.position = tuple(self.arm.target)
        self.space.reindex_shapes_for_body(self.hand_body)
        self._sample(force=True)


HandController = Callable[[Mapping[str, int]], int]


def run_hand_loop(world: HandWorld, controller: HandController, seconds: float,
                  arm_command: int | str | Callable[[Mapping[str, int]], int | str] = "stop",
                  tick: float = 1.0 / HAND_SENSOR_HZ,
                  trace: list[dict[str, int]] | None = None) -> None:
    """Couple a hand controller (sensors -> two-wire code) to the gripper.  This is the
    single seam the compiled circuits/hand.hb will be swapped in at."""
    t_end = world.time + seconds
    while world.time < t_end - 1e-9:
        s = world.sensors()
        cmd = controller(s)
        a = arm_command(s) if callable(arm_command) else arm_command
        world.step(tick, a, cmd)
        if trace is not None:
            trace.append({**world.sensors(), "cmd": cmd, "t_ms": int(world.time * 1000)})


def _between_body_and_hand(ext: tuple[float, float], s: Solid, band: tuple[float, float, float]) -> bool:
    """A solid at the hand's height whose near face is nearer the body than the hand's
    centre can only have come in sideways, through the hand or the arm's links, as
    the base turned or moved (the hand reaches nothing from behind): in the robot it
    would have struck them and stopped the base.  The side view cannot show a sideways
    blow, and building the solid there put it between the body and the hand, which
    pymunk then pushed out beyond it where nothing could bring it back (a wall beside a
    doorway, swept in by TAIL's turn, held the hand out for the last 170 s of a collect
    run).  Such a solid is left out of the side view while it is there -- a
    simplification, not TR 1151's robot (docs/arm-and-striper.md).  1 cm of height
    apart: fingertips pressed onto a top, or a palm on a can's top, are not beside it."""
    hx, z0, z1 = band
    return ext[0] < hx and s.z_bottom < z1 - 0.01 and s.z_top > z0 + 0.01
