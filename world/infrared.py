"""The body IR proximity rings (§5.1, figures 5-1..5-3).

Each sensor is a narrow horizontal beam at its ring's height.  The returned intensity
falls off as 1/distance (figure 5-1 left) and, for matte surfaces, as the cosine of the
incidence angle (figure 5-1 right); it also scales with albedo, so black objects look
further away than white ones.  The signal passes 3 logarithmically spaced thresholds
(each a factor `threshold_ratio` apart) giving 4 range bins: 0 nothing, 1 far .. 3 near.

The flaws are the specification (figure 5-3):
  * per-sensor range spread: each sensor's white-paper range is drawn (lognormal) with
    std `range_spread` (~40%) about the ring's nominal range (bottom 2 ft, top 1 ft);
  * radial misalignment: each beam points off its radial by a random angle whose mean
    absolute value is `misalign` (~5 deg);
  * dead sensors (bottom ring: two near 4 o'clock) and blocked ones (top ring: the front
    two, behind the hand) never report anything;
  * narrow beams leave dead zones between positions, so skinny things "sparkle";
  * obstacles entirely above or below the ring's height are not seen (table tops,
    chair seats); a partially filled beam returns proportionally less (small items
    are harder to detect);
  * occasional false triggers from bright light (an ambient rate, more near lamps);
  * the sensors fire one after another over the sensing period, so a moving robot's
    pattern is swept over the ground it covered (§5.2's door runs).
Every random figure is drawn from the sensor's own Generator, seeded from the scenario
seed, the ring and the sensor index, so changing one sensor never reshuffles another.

Positions: sensor i sits at bearing (i + 0.5) * 360/n degrees counter-clockwise from
straight ahead, so sensors 0 (front-left) and n-1 (front-right) are "the forward two
sensor positions" of §5.2's BLOCK, and the top ring's front two (0 and 15) are the ones
the hand blocks.  Bit i of a ring's bit vector is sensor i.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .solids import FOOT, INCH, Solid

REF_ALBEDO = 0.9  # figure 5-3's ranges are for white paper
IR_COMPONENT = 100  # Generator stream ids: [seed, IR_COMPONENT + ring index, sensor]


@dataclass(frozen=True)
class RingSpec:
    name: str
    count: int = 16
    height: float = 7 * INCH
    range: float = 2 * FOOT
    range_spread: float = 0.4
    misalign: float = math.radians(5)
    dead: tuple[int, ...] = ()
    blocked: tuple[int, ...] = ()
    beam_width: float = math.radians(4)
    rays: int = 3  # rays across the beam; partial fill returns proportionally less
    threshold_ratio: float = 2.0  # the 3 thresholds at 1, r, r^2 times the detection level
    false_rate: float = 0.02  # spurious triggers per second per sensor (ambient light)
    noise: float = 0.05  # relative intensity noise per reading
    offset: float = 0.0  # extra rotation of the whole ring, rad (0: front between sensors 0 and n-1)

    @property
    def present(self) -> tuple[int, ...]:
        """Indices of sensors physically mounted (not blocked by the hand)."""
        return tuple(i for i in range(self.count) if i not in self.blocked)


# Ring heights are not in TR 1151; chosen so that, as figure 5-2 says, chair seats
# (16-18") pass between the rings and table tops (28-29") above both, while table and
# chair legs cross both beams.
BOTTOM = RingSpec("bottom", dead=(10, 11))
TOP = RingSpec("top", height=22 * INCH, range=1 * FOOT, blocked=(0, 15))


@dataclass
class RingSlice:
    """The solids cut by one horizontal plane, as arrays for vectorised ray casting."""

    seg: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))  # x0 y0 x1 y1
    seg_albedo: np.ndarray = field(default_factory=lambda: np.zeros(0))
    seg_glossy: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    circ: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))  # cx cy r
    circ_albedo: np.ndarray = field(default_factory=lambda: np.zeros(0))
    circ_glossy: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    _edges: tuple | None = field(default=None, repr=False, compare=False)  # edges()'s arrays, for `seg`

    def edges(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
        """x0, y0, ex, ey (each segment's start and extent), its length and whether any is
        glossy: made once per slice (the cull keeps a slice for half a metre of motion)."""
        if self._edges is None or self._edges[0] is not self.seg:
            x0, y0, x1, y1 = self.seg.T
            ex, ey = x1 - x0, y1 - y0
            self._edges = (self.seg, (x0, y0, ex, ey, np.hypot(ex, ey), bool(self.seg_glossy.any())))
        return self._edges[1]

    @classmethod
    def cut(cls, solids: list[Solid], z: float) -> "RingSlice":
        segs, sa, sg, circs, ca, cg = [], [], [], [], [], []
        for s in solids:
            if not s.z_bottom <= z <= s.z_top:
                continue  # entirely above or below the beam
            if s.is_circle:
                circs.append((*s.center, s.radius))
                ca.append(s.material.albedo)
                cg.append(s.material.glossy)
            else:
                pts = s.footprint
                for a, b in zip(pts, pts[1:] + pts[:1]):
                    segs.append((*a, *b))
                    sa.append(s.material.albedo)
                    sg.append(s.material.glossy)
        return cls(np.array(segs, float).reshape(-1, 4), np.array(sa, float), np.array(sg, bool),
                   np.array(circs, float).reshape(-1, 3), np.array(ca, float), np.array(cg, bool))

    def near(self, x: float, y: float, reach: float) -> "RingSlice":
        """Only the parts whose bounding box comes within `reach` of (x, y): the rest
        cannot return enough light to cross the first threshold."""
        seg, circ = self.seg, self.circ
        keep_s = ((np.minimum(seg[:, 0], seg[:, 2]) <= x + reach) & (np.maximum(seg[:, 0], seg[:, 2]) >= x - reach)
                  & (np.minimum(seg[:, 1], seg[:, 3]) <= y + reach) & (np.maximum(seg[:, 1], seg[:, 3]) >= y - reach))
        keep_c = (np.abs(circ[:, 0] - x) <= reach + circ[:, 2]) & (np.abs(circ[:, 1] - y) <= reach + circ[:, 2])
        if keep_s.all() and keep_c.all():
            return self
        return RingSlice(seg[keep_s], self.seg_albedo[keep_s], self.seg_glossy[keep_s],
                         circ[keep_c], self.circ_albedo[keep_c], self.circ_glossy[keep_c])

    def plus_circles(self, solids: list[Solid], z: float) -> "RingSlice":
        """This slice with some (moving) circular solids added."""
        extra = [s for s in solids if s.is_circle and s.z_bottom <= z <= s.z_top]
        if not extra:
            return self
        return RingSlice(self.seg, self.seg_albedo, self.seg_glossy,
                         np.vstack([self.circ, [(*s.center, s.radius) for s in extra]]),
                         np.concatenate([self.circ_albedo, [s.material.albedo for s in extra]]),
                         np.concatenate([self.circ_glossy, [s.material.glossy for s in extra]]),
                         self._edges)  # the same segments: the same edges


def cast(ox: np.ndarray, oy: np.ndarray, dx: np.ndarray, dy: np.ndarray,
         sl: RingSlice) -> tuple[np.ndarray, np.ndarray]:
    """Nearest hit of each ray (origin ox, oy; unit direction dx, dy): (distance,
    returned-light factor albedo * f(incidence)).

    Misses give distance inf and factor 0.  Matte surfaces return cos(incidence)
    (Lambertian, figure 5-1); glossy ones return little off-normal (cos^8).
    On the hot path: few, whole-array operations and no divisions that can warn.
    """
    n = len(ox)
    rows = np.arange(n)
    best = np.full(n, np.inf)
    light = np.zeros(n)
    if len(sl.seg):
        x0, y0, ex, ey, length, glossy = sl.edges()
        px = x0[None, :] - ox[:, None]
        py = y0[None, :] - oy[:, None]
        cdx, cdy = dx[:, None], dy[:, None]
        denom = cdx * ey - cdy * ex  # = |E| cos(incidence), signed
        num_t = px * ey - py * ex
        num_u = px * cdy - py * cdx
        # hit when 0 <= u <= 1 and t > 0, tested without dividing
        ok = (num_u * denom >= 0) & (np.abs(num_u) <= np.abs(denom)) & (num_t * denom > 0)
        t = np.divide(num_t, denom, out=np.full(denom.shape, np.inf), where=ok)
        j = np.argmin(t, axis=1)
        best = t[rows, j]  # inf where nothing is hit
        hit = best < np.inf
        cos = np.abs(denom[rows, j]) / length[j]
        light = np.where(hit, sl.seg_albedo[j] * (np.where(sl.seg_glossy[j], cos ** 8, cos) if glossy else cos), 0.0)
    if len(sl.circ):
        cx, cy, r = sl.circ.T
        qx = ox[:, None] - cx[None, :]
        qy = oy[:, None] - cy[None, :]
        b = qx * dx[:, None] + qy * dy[:, None]
        disc = b * b - (qx * qx + qy * qy - r * r)
        root = np.sqrt(np.maximum(disc, 0.0))
        t = np.where((disc >= 0) & (root - b > 0) & (-b - root > 0), -b - root, np.inf)
        j = np.argmin(t, axis=1)
        tj = t[rows, j]
        closer = tj < best
        hx = qx[rows, j] + tj * dx
        hy = qy[rows, j] + tj * dy
        cos = np.abs(np.where(closer, hx * dx + hy * dy, 0.0)) / r[j]
        best = np.where(closer, tj, best)
        light = np.where(closer, sl.circ_albedo[j] * np.where(sl.circ_glossy[j], cos ** 8, cos), light)
    return best, light


class IRRing:
    """One ring: fixed per-sensor flaws drawn at construction, `read()` per sample."""

    def __init__(self, spec: RingSpec, body_radius: float, seed: int, ring_id: int) -> None:
        self.spec = spec
        n = spec.count
        self.rngs = [np.random.default_rng([seed, IR_COMPONENT + ring_id, i]) for i in range(n)]
        sigma = spec.misalign * math.sqrt(math.pi / 2)  # mean |N(0, s)| = s * sqrt(2/pi)
        draws = np.array([[g.standard_normal(), g.standard_normal()] for g in self.rngs])
        # A sensor's range is its gain (emitter power x detector sensitivity), a product of
        # positive factors: lognormal, with mean `range` and standard deviation
        # `range_spread` of it.  (A normal draw needs a floor, and at 40% it put 1 working
        # sensor in 60 below 15% of nominal -- a blind sensor figure 5-3 does not show;
        # TR 1151 lists exactly two non-operational ones.)
        ln_sigma = math.sqrt(math.log1p(spec.range_spread ** 2))
        self.ranges = spec.range * np.exp(ln_sigma * draws[:, 0] - ln_sigma ** 2 / 2)
        self.misalignment = sigma * draws[:, 1]
        self.bearings = spec.offset + (np.arange(n) + 0.5) * (2 * math.pi / n)
        self.working = np.array([i not in spec.dead and i not in spec.blocked for i in range(n)])
        self.body_radius = body_radius
        fan = np.linspace(-spec.beam_width / 2, spec.beam_width / 2, spec.rays) if spec.rays > 1 else np.zeros(1)
        # per ray: its sensor's mounting bearing and its pointing direction (body frame)
        self._ray_sensor = np.repeat(np.arange(n), len(fan))
        self._ray_mount = self.bearings[self._ray_sensor]
        self._ray_dir = (self.bearings + self.misalignment)[self._ray_sensor] + np.tile(fan, n)
        self.thresholds = spec.threshold_ratio ** np.arange(3)
        # body-frame ray origins (on the rim) and unit directions, rotated per reading
        self._mount_xy = body_radius * np.array([np.cos(self._ray_mount), np.sin(self._ray_mount)])
        self._dir_xy = np.array([np.cos(self._ray_dir), np.sin(self._ray_dir)])
        # nothing further than this can reach the first threshold (albedo <= 1, cos <= 1)
        self.reach = body_radius + float(self.ranges.max()) / REF_ALBEDO * (1 + 4 * spec.noise) + 0.01
        self._ray_gain = (self.ranges / REF_ALBEDO / len(fan))[self._ray_sensor]
        self._cull: tuple | None = None
        self._fire_frac = (self._ray_sensor + 1) / n  # when in the period each ray's sensor fires
        self._noise = np.zeros((n, 0, 2))
        self._next = 0

    def _draws(self) -> np.ndarray:
        """This reading's two uniform draws per sensor, each from the sensor's own
        Generator (drawn in blocks: one call per sensor per 256 readings)."""
        if self._next >= self._noise.shape[1]:
            self._noise = np.stack([g.random((256, 2)) for g in self.rngs])
            self._next = 0
        k = self._next
        self._next += 1
        return self._noise[:, k, :]

    def beam_directions(self) -> np.ndarray:
        """Each sensor's pointing direction in the body frame (rad, CCW from ahead)."""
        return self.bearings + self.misalignment

    def read(self, x: float, y: float, heading: float, sl: RingSlice, dt: float = 0.1,
             extra_false_rate: np.ndarray | float = 0.0, moving: list[Solid] | tuple = (),
             since: tuple[float, float, float] | None = None) -> np.ndarray:
        """Range bins 0..3 of every sensor for the robot at (x, y, heading).

        sl: the static world cut at this ring's height; moving: solids that move (people's
        legs), added after culling.  dt: time since this ring's previous reading (scales
        the false-trigger chance).  extra_false_rate: false triggers/s per sensor from
        bright lamps nearby.  since: the pose at the previous reading; the sensors fire
        one after another over the period (sensor 0 first, sensor n-1 now), so a moving
        robot's readings are swept across the ground it covered (§5.2: "its sensors sweep
        over a small area during each sensing period"). None: all fire now.
        """
        s = self.spec
        mx, my, bx, by = self._mount_xy[0], self._mount_xy[1], self._dir_xy[0], self._dir_xy[1]
        if since is None or since == (x, y, heading):
            c, sn = math.cos(heading), math.sin(heading)
            px, py = x, y
        else:
            f = self._fire_frac  # heading is unwrapped (pymunk's body angle), so lerp is safe
            h = since[2] + f * (heading - since[2])
            c, sn = np.cos(h), np.sin(h)
            px, py = since[0] + f * (x - since[0]), since[1] + f * (y - since[1])
        dist, light = cast(px + c * mx - sn * my, py + sn * mx + c * my, c * bx - sn * by, sn * bx + c * by,
                           self._nearby(sl, x, y).plus_circles(moving, s.height))
        # normalised signal: 1.0 = white paper at normal incidence at this sensor's range;
        # the beam's rays are averaged, so a half-filled beam returns half the light
        per_ray = light * self._ray_gain / np.maximum(dist, 0.01)
        signal = per_ray.reshape(s.count, -1).sum(axis=1)
        u = self._draws()
        signal *= 1.0 + s.noise * math.sqrt(3) * (2 * u[:, 0] - 1)
        r1, r2, r3 = self.thresholds
        bins = (signal >= r1).astype(np.int64) + (signal >= r2) + (signal >= r3)
        rate = s.false_rate + extra_false_rate
        false = u[:, 1] < 1.0 - np.exp(-rate * dt)
        if false.any():  # a bright flash reads as something at a random range
            bins = np.where(false, np.maximum(bins, 1 + (u[:, 1] * 1e6).astype(np.int64) % 3), bins)
        return bins * self.working

    def _nearby(self, sl: RingSlice, x: float, y: float) -> RingSlice:
        """`sl` culled to what can be seen from near (x, y); re-culled only after the
        robot has moved half a metre (the cull keeps that much spare reach)."""
        key = id(sl)
        hit = self._cull
        if hit is not None and hit[0] == key and abs(x - hit[1]) < 0.5 and abs(y - hit[2]) < 0.5:
            return hit[3]
        near = sl.near(x, y, self.reach + 0.75)  # 0.5 m in x and y is at most 0.71 m away
        self._cull = (key, x, y, near, sl)  # holding sl keeps its id from being reused
        return near


def pack_bits(mask: np.ndarray) -> int:
    """Bit i = element i."""
    return int(np.dot(mask.astype(np.int64), 1 << np.arange(len(mask), dtype=np.int64)))


def pack_bins(bins: np.ndarray) -> int:
    """2 bits per sensor, sensor i in bits 2i..2i+1."""
    return int(np.dot(bins.astype(np.int64), 1 << (2 * np.arange(len(bins), dtype=np.int64))))
