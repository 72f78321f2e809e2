"""The hand's local sensors (§3.2, figure 3-4, 3-5) and the mutant's outputs (§3.1, 3.5).

Everything here is geometry and encoding; the forces that drive the tactile sensors are
measured by the workspace physics (workspace.py) and handed in.

Encodings (all small non-negative integers unless noted; what the circuit compiler sees):

  device              bits  unit / meaning                                   rate
  hand.beam            1    finger beam broken                                9.8 Hz
  hand.tips            4    tip switches: b0 left-front b1 left-back          9.8 Hz
                            b2 right-front b3 right-back (5 oz each)
  hand.tip             1    OR of the four tip switches (§3.2 "we typically OR")  9.8 Hz
  hand.wrist           1    wrist switch (backward torque > 3 oz-in)          9.8 Hz
  hand.ir_left         1    left crossed IR (mounted on the left, looks right) 9.8 Hz
  hand.ir_right        1    right crossed IR                                   9.8 Hz
  arm.x                8    hand (fingertip centre) forward of the body, 1/4" counts 14.3 Hz
  arm.y                8    fingertip height above the floor, 1/4" counts     14.3 Hz
  hand.sep             7    finger separation, 1/16" counts (0..68)            14.3 Hz
  hand.force           8    signed: grip force, 0.1 lb counts, -128..127       14.3 Hz
                            (+ squeezing, - opening)
  hand.force_lo        1    figure 3-7 FORCE-LO  (opening force noticeable)   14.3 Hz
  hand.force_hi        1    figure 3-7 FORCE-HI  (squeeze noticeable)         14.3 Hz
  hand.abs_force_hi    1    figure 3-7 ABS-FORCE-HI (either sign, dangerous)  14.3 Hz
  arm.at_home ... arm.behind_space   the 8 position predicates of figure 3-11  14.3 Hz
  arm.stopped          1    motion predicate: hand moved < 1/2" over the last  every 5 s
                            5 s window (§3.5)
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .arm import ArmGeometry
from .gripper import LBF, OZF
from .solids import INCH

HAND_SENSOR_HZ = 9.8
MUTANT_HZ = 14.3
MOTION_PERIOD = 5.0
MOTION_THRESHOLD = 0.5 * INCH

POSITION_PREDICATES: tuple[str, ...] = (
    "at_home", "in_yard", "above_home", "beyond_home",
    "beyond_space", "above_space", "in_space", "behind_space",
)

SENSOR_DEVICES: dict[str, tuple[int, float | None, str]] = {
    # name: (width in bits, rate Hz (None = every 5 s), description)
    "hand.beam": (1, HAND_SENSOR_HZ, "finger beam broken"),
    "hand.tips": (4, HAND_SENSOR_HZ, "tip switches b0 LF b1 LB b2 RF b3 RB"),
    "hand.tip": (1, HAND_SENSOR_HZ, "OR of the tip switches"),
    "hand.wrist": (1, HAND_SENSOR_HZ, "wrist switch"),
    "hand.ir_left": (1, HAND_SENSOR_HZ, "left crossed IR"),
    "hand.ir_right": (1, HAND_SENSOR_HZ, "right crossed IR"),
    "arm.x": (8, MUTANT_HZ, "hand forward of body, 1/4 inch"),
    "arm.y": (8, MUTANT_HZ, "hand height above floor, 1/4 inch"),
    "hand.sep": (7, MUTANT_HZ, "finger separation, 1/16 inch"),
    "hand.force": (8, MUTANT_HZ, "signed grip force, 0.1 lb"),
    "hand.force_lo": (1, MUTANT_HZ, "FORCE-LO"),
    "hand.force_hi": (1, MUTANT_HZ, "FORCE-HI"),
    "hand.abs_force_hi": (1, MUTANT_HZ, "ABS-FORCE-HI"),
    **{f"arm.{p}": (1, MUTANT_HZ, f"position predicate {p.upper().replace('_', '-')}")
       for p in POSITION_PREDICATES},
    "arm.stopped": (1, None, "hand moved < 1/2 inch in the last ~5 s"),
}


@dataclass(frozen=True)
class HandGeometry:
    """Figure 3-4.  Offsets relative to the hand point H (fingertip centre), metres."""

    finger_depth: float = 2.75 * INCH       # fore-aft extent of the fingers
    finger_length: float = 3.0 * INCH
    finger_thickness: float = 0.5 * INCH    # lateral, rubber tubes included
    palm_height: float = 2.0 * INCH
    beam_height: float = 1.0 * INCH         # "roughly 1 inch up from the tips"
    tip_switch_force: float = 5.0 * OZF     # "about 5 ounces of pressure"
    tip_switch_u: float = 0.9 * INCH        # front (+) / back (-) switch centres, from mid-finger
    tip_switch_radius: float = 3.0 / 16.0 * INCH  # 3/8" diameter
    wrist_torque: float = 3.0 * OZF * INCH  # "in excess of 3 ounce-inches"
    ir_height: float = 4.2 * INCH           # on the palm's leading edge
    ir_lateral: float = 2.3 * INCH          # at the edges of the hand
    ir_yaw: float = math.radians(45.0)      # inward
    ir_pitch: float = math.radians(30.0)    # downward
    ir_range: float = 4.0 * INCH            # tuned down from a foot (§3.2)
    ir_cone: float = math.radians(12.0)     # half-angle of the emitter cone
    ir_rays: int = 7                        # rays per side of the sampled cone
    ir_fraction: float = 0.12               # fraction of the cone that must return

    @property
    def beam_u(self) -> float:
        return -self.finger_depth / 2 + 0.2 * INCH

    @property
    def wrist_pivot(self) -> tuple[float, float]:
        """The finger assembly pivots at its front edge, at the top of the fingers."""
        return (self.finger_depth / 2, self.finger_length)

    def ir_origin(self, side: int) -> np.ndarray:
        """Sensor head in the hand frame (u, w, z); side +1 = left, -1 = right."""
        return np.array([self.finger_depth / 2 + 0.25 * INCH, side * self.ir_lateral, self.ir_height])

    def ir_rays_dirs(self, side: int) -> np.ndarray:
        """Unit ray directions sampling the cone of the sensor on `side` (N x 3; read-only,
        computed once per geometry and side: every hand sample casts them)."""
        return _rays_dirs(self, side)

    def _ir_rays_dirs(self, side: int) -> np.ndarray:
        yaw = -side * self.ir_yaw  # left sensor turns right (towards -w)
        n = self.ir_rays
        a = np.linspace(-self.ir_cone, self.ir_cone, n)
        da, db = np.meshgrid(a, a)
        keep = da ** 2 + db ** 2 <= self.ir_cone ** 2 + 1e-12
        yaws = yaw + da[keep]
        pitches = -self.ir_pitch + db[keep]
        return np.stack([np.cos(pitches) * np.cos(yaws), np.cos(pitches) * np.sin(yaws), np.sin(pitches)], axis=1)



@functools.lru_cache(maxsize=16)
def _rays_dirs(hand: HandGeometry, side: int) -> np.ndarray:
    d = hand._ir_rays_dirs(side)
    d.setflags(write=False)
    return d


# -- IR targets: simple 3D primitives in the arm frame (u, w, z) ----------------------
@dataclass(frozen=True)
class Cylinder:
    u: float
    w: float
    z0: float
    z1: float
    r: float
    albedo: float = 0.6
    specular_top: bool = True  # can tops are "highly specular" (§3.2): no return


@dataclass(frozen=True)
class Prism:
    poly: np.ndarray  # (N, 2) vertices in (u, w)
    z0: float
    z1: float
    albedo: float = 0.6


def _ray_cylinder(o: np.ndarray, d: np.ndarray, c: Cylinder) -> tuple[np.ndarray, np.ndarray]:
    """Distance to first hit and whether it returns light (side) for rays o + t d."""
    t_hit = np.full(len(d), np.inf)
    ret = np.zeros(len(d), dtype=float)
    ou, ow = o[0] - c.u, o[1] - c.w
    a = d[:, 0] ** 2 + d[:, 1] ** 2
    b = 2 * (ou * d[:, 0] + ow * d[:, 1])
    cc = ou * ou + ow * ow - c.r * c.r
    disc = b * b - 4 * a * cc
    ok = (disc >= 0) & (a > 1e-12)
    sq = np.sqrt(np.where(ok, disc, 0.0))
    t1 = np.where(ok, (-b - sq) / (2 * np.where(a > 0, a, 1)), np.inf)
    z = o[2] + t1 * d[:, 2]
    side = ok & (t1 > 0) & (z >= c.z0) & (z <= c.z1)
    if np.any(side):
        p = o[None, :2] + t1[:, None] * d[:, :2]
        n = (p - np.array([c.u, c.w])) / c.r
        cosi = np.clip(-(n[:, 0] * d[:, 0] + n[:, 1] * d[:, 1]), 0, 1)
        t_hit = np.where(side, t1, t_hit)
        ret = np.where(side, c.albedo * cosi, ret)
    # top disk (occludes; returns only if matte)
    with np.errstate(divide="ignore", invalid="ignore"):
        tt = (c.z1 - o[2]) / d[:, 2]
    pt = o[None, :2] + tt[:, None] * d[:, :2]
    top = (tt > 0) & (((pt[:, 0] - c.u) ** 2 + (pt[:, 1] - c.w) ** 2) <= c.r ** 2) & (tt < t_hit)
    t_hit = np.where(top, tt, t_hit)
    ret = np.where(top, 0.0 if c.specular_top else c.albedo * np.abs(d[:, 2]), ret)
    return t_hit, ret


def _ray_prism(o: np.ndarray, d: np.ndarray, p: Prism) -> tuple[np.ndarray, np.ndarray]:
    t_hit = np.full(len(d), np.inf)
    ret = np.zeros(len(d), dtype=float)
    poly = p.poly
    for k in range(len(poly)):
        a0, a1 = poly[k], poly[(k + 1) % len(poly)]
        e = a1 - a0
        # solve o + t d = a0 + s e  (2D)
        den = d[:, 0] * (-e[1]) - d[:, 1] * (-e[0])
        rx, ry = a0[0] - o[0], a0[1] - o[1]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (rx * (-e[1]) - ry * (-e[0])) / den
            s = (d[:, 0] * ry - d[:, 1] * rx) / den
        z = o[2] + t * d[:, 2]
        hit = (np.abs(den) > 1e-12) & (t > 0) & (s >= 0) & (s <= 1) & (z >= p.z0) & (z <= p.z1) & (t < t_hit)
        if np.any(hit):
            n = np.array([e[1], -e[0]]) / (np.hypot(*e) + 1e-12)
            cosi = np.abs(d[:, 0] * n[0] + d[:, 1] * n[1])
            t_hit = np.where(hit, t, t_hit)
            ret = np.where(hit, p.albedo * cosi, ret)
    for zf in (p.z1, p.z0):
        with np.errstate(divide="ignore", invalid="ignore"):
            tt = (zf - o[2]) / d[:, 2]
        pt = o[None, :2] + tt[:, None] * d[:, :2]
        inside = _points_in_poly(pt, poly)
        hit = (tt > 0) & inside & (tt < t_hit)
        t_hit = np.where(hit, tt, t_hit)
        ret = np.where(hit, p.albedo * np.abs(d[:, 2]), ret)
    return t_hit, ret


def _points_in_poly(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    x, y = pts[:, 0], pts[:, 1]
    inside = np.zeros(len(pts), dtype=bool)
    n = len(poly)
    for i in range(n):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % n]
        cond = (y0 > y) != (y1 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
        inside ^= cond & (x < xi)
    return np.where(np.isfinite(x) & np.isfinite(y), inside, False)


def _distance_at_least(u: float, w: float, z: float, tg: Cylinder | Prism) -> float:
    """A lower bound of the distance from (u, w, z) to the target (to its bounding box)."""
    dz = max(tg.z0 - z, 0.0, z - tg.z1)
    if isinstance(tg, Cylinder):
        dh = max(math.hypot(u - tg.u, w - tg.w) - tg.r, 0.0)
    else:
        us, ws = tg.poly[:, 0].tolist(), tg.poly[:, 1].tolist()
        dh = math.hypot(max(min(us) - u, 0.0, u - max(us)), max(min(ws) - w, 0.0, w - max(ws)))
    return math.hypot(dh, dz)


def crossed_ir(hand: HandGeometry, hand_uz: tuple[float, float], targets: list[Cylinder | Prism],
               noise: tuple[float, float] = (0.0, 0.0)) -> tuple[bool, bool]:
    """(left, right) crossed-IR detections for the hand at `hand_uz` among `targets`.

    Returned intensity per ray ~ albedo * cos(incidence) / r^2, thresholded at the tuned
    4" range: a ray returns if r <= range * sqrt(albedo * cos / 0.45).  The sensor fires if
    enough of its cone returns.  The can's specular top gives nothing back, so a can that
    sits below the sensor is only seen where the descending cone reaches its side.
    noise: this sample's (left, right) offsets of the returned-fraction threshold.
    """
    out = []
    # No ray returns from further than the range of the brightest target (r <= albedo);
    # a target wholly beyond it can neither return nor hide one that does, so it is not cast.
    albedo = max([1.0] + [tg.albedo for tg in targets])
    far = hand.ir_range * math.sqrt(albedo / 0.45) * (1 + 1e-9) + 1e-9
    for side, jitter in zip((+1, -1), noise):
        o = hand.ir_origin(side) + np.array([hand_uz[0], 0.0, hand_uz[1]])
        d = hand.ir_rays_dirs(side)
        t_best = np.full(len(d), np.inf)
        r_best = np.zeros(len(d))
        ou, ow, oz = o.tolist()
        for tg in targets:
            if _distance_at_least(ou, ow, oz, tg) > far:
                continue
            t, r = _ray_cylinder(o, d, tg) if isinstance(tg, Cylinder) else _ray_prism(o, d, tg)
            closer = t < t_best
            t_best = np.where(closer, t, t_best)
            r_best = np.where(closer, r, r_best)
        reach = hand.ir_range * np.sqrt(np.clip(r_best, 0, None) / 0.45)
        returns = np.isfinite(t_best) & (t_best <= reach)
        out.append(bool(np.mean(returns) >= hand.ir_fraction + jitter))
    return out[0], out[1]


def ir_region(hand: HandGeometry, height: float, fwd: np.ndarray, lat: np.ndarray,
              can_radius: float = 1.3 * INCH, can_height: float = 4.83 * INCH,
              ) -> tuple[np.ndarray, np.ndarray]:
    """Figure 3-5: for the hand `height` above a table, which can-centre positions
    (forward of the hand point, lateral; grids) light the left and the right IR."""
    left = np.zeros((len(lat), len(fwd)), dtype=bool)
    right = np.zeros_like(left)
    for i, w in enumerate(lat):
        for j, f in enumerate(fwd):
            can = Cylinder(f, w, 0.0, can_height, can_radius)
            left[i, j], right[i, j] = crossed_ir(hand, (0.0, height), [can])
    return left, right


# -- mutant outputs -------------------------------------------------------------------
def position_predicates(geom: ArmGeometry, hand_uz: tuple[float, float]) -> dict[str, bool]:
    """Figure 3-11.  AT-HOME and IN-YARD are rectangles around home; the rest half-planes.
    BEHIND-SPACE (towards the robot from the inner edge) and IN-SPACE (past an inner
    boundary 2" further out) are the two inner-edge lines of §3.5: ENGARDE stops at the
    further one, the cautious retraction ends at the nearer one."""
    u, z = hand_uz
    hu, hz = geom.home
    u0, u1 = geom.ws_u
    z0, z1 = geom.ws_z
    return {
        "at_home": abs(u - hu) <= 2.0 * INCH and abs(z - hz) <= 2.0 * INCH,
        "in_yard": abs(u - hu) <= 5.0 * INCH and abs(z - hz) <= 6.0 * INCH,
        "above_home": z > hz,
        "beyond_home": u > hu,
        "beyond_space": u > u1,
        "above_space": z > z1 - 2.0 * INCH,
        "in_space": u > u0 + 2.0 * INCH,
        "behind_space": u < u0,
    }


def quarter_inch(x: float) -> int:
    return int(min(255, max(0, round(x / (0.25 * INCH)))))


def encode_force(force_n: float) -> int:
    return int(min(127, max(-128, round(force_n / (0.1 * LBF)))))


def encode_separation(sep: float) -> int:
    return int(min(127, max(0, round(sep / (INCH / 16)))))


class MotionPredicate:
    """§3.5: "updated every 5 seconds or so. If the hand has failed to move at least 1/2"
    in this interval, the variable is set true."  Starts false (no evidence yet)."""

    def __init__(self, period: float = MOTION_PERIOD, threshold: float = MOTION_THRESHOLD) -> None:
        self.period = period
        self.threshold = threshold
        self._t_next = period
        self._p_last: np.ndarray | None = None
        self.stopped = False

    def update(self, t: float, hand_uz: np.ndarray) -> None:
        if self._p_last is None:
            self._p_last = np.array(hand_uz, dtype=float)
        if t >= self._t_next:
            # Net displacement between samples: a hand oscillating between nearby
            # positions also reads as stopped (§3 introduction).
            moved = float(np.hypot(*(np.asarray(hand_uz, dtype=float) - self._p_last)))
            self.stopped = moved < self.threshold
            self._p_last = np.array(hand_uz, dtype=float)
            self._t_next += self.period
