"""Scenario files: the robot's world as TOML, loaded into a `Scenario` dataclass tree.

World frame: x east, y north, metres; headings counter-clockwise from east (so
"90 deg" faces north).  Every length carries a unit ("26 in", "2 ft", "0.5 m"),
every angle "deg"; a bare number is an error, because TR 1151 mixes inches and feet
and a silent default unit is how a 26" door becomes a 26 m one.

`Scenario.solids(t)` is the single geometric truth every sensor model reads: walls cut
by door openings, door leaves hinged ajar, boxes, bookcases, tables (legs + a top slab
above the IR rings), chairs (legs + seat + back), cans, and people's legs at time t.
"""
from __future__ import annotations

import dataclasses

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .errors import ScenarioError, from_toml_error
from .reader import TomlReader
from .solids import (CAN_ALUMINIUM, DARK, INCH, LIGHT, Material, Solid, inside_polygon, nearest_on_polygon,
                     penetration, signed_distance)

Point = tuple[float, float]

CAN_RADIUS = 1.3 * INCH  # a 12 oz soda can: 2.6" across, 4.83" tall
CAN_HEIGHT = 4.83 * INCH


# ----------------------------------------------------------------------------- model
@dataclass(frozen=True)
class Pose:
    x: float
    y: float
    heading: float  # radians, counter-clockwise from east


@dataclass(frozen=True)
class Wall:
    name: str
    start: Point
    end: Point
    thickness: float
    height: float
    material: Material


@dataclass(frozen=True)
class Door:
    """An opening in a wall, with a leaf hinged at one jamb and standing ajar.

    at: distance along the wall from its start to the opening's centre.
    hinge: "start" or "end" -- the jamb nearer the wall's start or end.
    swing: leaf angle from closed (0) to flat open (90 deg); side: which side of the
    wall (looking from start to end) the leaf swings into.
    """

    name: str
    wall: int
    at: float
    width: float
    hinge: str
    swing: float
    side: str
    thickness: float
    height: float
    material: Material


@dataclass(frozen=True)
class Block:
    """A box or bookcase: a rectangular prism on the floor, or (a box) on a table."""

    name: str
    kind: str
    center: Point
    size: Point  # (width along the rotated x, depth along the rotated y)
    rotation: float
    height: float
    material: Material
    on: str | None = None  # a table's name (clutter on a bench, figure 4-16)
    z_bottom: float = 0.0


@dataclass(frozen=True)
class Post:
    """A pillar, post or waste bin standing on the floor: round (a cylinder of `size[0]`
    diameter) or square (`size` across, turned by `rotation`)."""

    name: str
    shape: str  # "round" or "square"
    center: Point
    size: Point
    rotation: float
    height: float
    material: Material


@dataclass(frozen=True)
class Table:
    name: str
    center: Point
    size: Point
    rotation: float
    height: float
    top_thickness: float
    leg_size: float
    material: Material


@dataclass(frozen=True)
class Chair:
    name: str
    center: Point
    size: Point
    rotation: float
    seat_height: float
    seat_thickness: float
    back_height: float  # 0: a stool
    leg_size: float
    material: Material


@dataclass(frozen=True)
class Can:
    name: str
    at: Point
    on: str | None  # the table or box it stands on, or None for the floor
    z_bottom: float
    material: Material


@dataclass(frozen=True)
class Person:
    """Someone walking a waypoint path; seen by the robot as two swinging legs."""

    name: str
    path: tuple[Point, ...]
    speed: float
    loop: bool  # True: closed circuit; False: walk to the end and back
    delay: float  # seconds standing at the first waypoint before setting off
    leg_radius: float
    material: Material

    def position(self, t: float) -> tuple[Point, float, float]:
        """(hip centre, walking direction, distance walked) at time t."""
        pts = list(self.path) + ([self.path[0]] if self.loop else [])
        if not self.loop:  # there and back again
            pts = pts + pts[-2::-1]
        seglen = [math.dist(a, b) for a, b in zip(pts, pts[1:])]
        total = sum(seglen)
        walked = max(0.0, t - self.delay) * self.speed
        if total <= 0.0:
            return self.path[0], 0.0, 0.0
        s = walked % total
        for (a, b), length in zip(zip(pts, pts[1:]), seglen):
            if length > 0 and s <= length:
                f = s / length
                d = math.atan2(b[1] - a[1], b[0] - a[0])
                return (a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])), d, walked
            s -= length
        return pts[-1], 0.0, walked

    def legs(self, t: float) -> tuple[Point, Point]:
        """Leg centres: 8" apart side by side, swinging +-6" fore and aft out of phase."""
        (x, y), d, walked = self.position(t)
        stride = 0.7  # m per full gait cycle
        swing = 0.15 * math.sin(2 * math.pi * walked / stride) if self.speed > 0 else 0.0
        c, s = math.cos(d), math.sin(d)
        half = 0.1
        left = (x - s * half + c * swing, y + c * half + s * swing)
        right = (x + s * half - c * swing, y - c * half - s * swing)
        return left, right


@dataclass(frozen=True)
class IronRegion:
    """Structural iron that pulls the flux-gate compass by up to `strength` near it."""

    name: str
    center: Point
    radius: float
    strength: float  # radians of deflection at the centre (signed: + = counter-clockwise)


@dataclass(frozen=True)
class Light:
    """A bright lamp: IR sensors within `radius` false-trigger `rate` times a second."""

    name: str
    center: Point
    radius: float
    rate: float


@dataclass
class Scenario:
    path: str
    name: str
    seed: int
    duration: float
    floor: str
    start: Pose
    home: Pose
    walls: list[Wall] = field(default_factory=list)
    doors: list[Door] = field(default_factory=list)
    boxes: list[Block] = field(default_factory=list)
    bookcases: list[Block] = field(default_factory=list)
    posts: list[Post] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    chairs: list[Chair] = field(default_factory=list)
    cans: list[Can] = field(default_factory=list)
    people: list[Person] = field(default_factory=list)
    iron: list[IronRegion] = field(default_factory=list)
    lights: list[Light] = field(default_factory=list)
    _static: list[Solid] | None = field(default=None, repr=False, compare=False)

    # ------------------------------------------------------------------ geometry
    def static_solids(self) -> list[Solid]:
        """Everything that does not move, built once."""
        if self._static is None:
            self._static = _static_solids(self)
        return self._static

    def people_solids(self, t: float) -> list[Solid]:
        out = []
        for p in self.people:
            for side, (x, y) in zip(("l", "r"), p.legs(t)):
                out.append(Solid(f"{p.name}.leg_{side}", "leg", 0.0, 0.85, p.material,
                                 center=(x, y), radius=p.leg_radius))
        return out

    def solids(self, t: float = 0.0) -> list[Solid]:
        """Every solid in the world at time t (people move, nothing else does)."""
        return self.static_solids() + self.people_solids(t)

    def bounds(self, margin: float = 0.5) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of everything, for plotting."""
        xs: list[float] = [self.start.x, self.home.x]
        ys: list[float] = [self.start.y, self.home.y]
        for s in self.static_solids():
            if s.is_circle:
                xs += [s.center[0] - s.radius, s.center[0] + s.radius]
                ys += [s.center[1] - s.radius, s.center[1] + s.radius]
            else:
                xs += [p[0] for p in s.footprint]
                ys += [p[1] for p in s.footprint]
        for p in self.people:
            xs += [q[0] for q in p.path]
            ys += [q[1] for q in p.path]
        return min(xs) - margin, min(ys) - margin, max(xs) + margin, max(ys) + margin


def _rect(center: Point, size: Point, rotation: float) -> tuple[Point, ...]:
    cx, cy = center
    hw, hd = size[0] / 2, size[1] / 2
    c, s = math.cos(rotation), math.sin(rotation)
    corners = ((-hw, -hd), (hw, -hd), (hw, hd), (-hw, hd))  # counter-clockwise
    return tuple((cx + c * x - s * y, cy + s * x + c * y) for x, y in corners)


def _slab(a: Point, b: Point, thickness: float) -> tuple[Point, ...]:
    """The rectangle of a wall segment a->b with its centreline on the segment."""
    mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
    return _rect(mid, (math.dist(a, b), thickness), math.atan2(b[1] - a[1], b[0] - a[0]))


def _static_solids(sc: Scenario) -> list[Solid]:
    out: list[Solid] = []
    doors_by_wall: dict[int, list[Door]] = {}
    for d in sc.doors:
        doors_by_wall.setdefault(d.wall, []).append(d)
    mitres = _mitres(sc.walls)
    for wi, w in enumerate(sc.walls):
        length = math.dist(w.start, w.end)
        ux, uy = (w.end[0] - w.start[0]) / length, (w.end[1] - w.start[1]) / length
        cuts = sorted((d.at - d.width / 2, d.at + d.width / 2) for d in doors_by_wall.get(wi, []))
        pos, piece = 0.0, 0
        for lo, hi in cuts + [(length, length)]:
            if lo - pos > 1e-6:
                a = (w.start[0] + ux * pos, w.start[1] + uy * pos)
                b = (w.start[0] + ux * lo, w.start[1] + uy * lo)
                poly = _slab(a, b, w.thickness)
                # a piece that ends at a corner joint takes the mitre's corners there
                at_start = mitres.get((wi, 0)) if pos < 1e-6 else None
                at_end = mitres.get((wi, 1)) if lo > length - 1e-6 else None
                if at_start or at_end:
                    c0, c1, c2, c3 = poly  # start-right, end-right, end-left, start-left
                    if at_start:
                        c0, c3 = at_start
                    if at_end:
                        c1, c2 = at_end
                    poly = (c0, c1, c2, c3)
                out.append(Solid(f"{w.name}.{piece}", "wall", 0.0, w.height, w.material, footprint=poly))
                piece += 1
            pos = max(pos, hi)
        for d in doors_by_wall.get(wi, []):
            out.append(_door_leaf(w, d, ux, uy))
    for b in sc.boxes + sc.bookcases:
        out.append(Solid(b.name, b.kind, b.z_bottom, b.z_bottom + b.height, b.material,
                         footprint=_rect(b.center, b.size, b.rotation)))
    for p in sc.posts:
        if p.shape == "round":
            out.append(Solid(p.name, "post", 0.0, p.height, p.material, center=p.center, radius=p.size[0] / 2))
        else:
            out.append(Solid(p.name, "post", 0.0, p.height, p.material, footprint=_rect(p.center, p.size, p.rotation)))
    for t in sc.tables:
        out += _legged(t.name, "table", t.center, t.size, t.rotation, t.leg_size,
                       t.height - t.top_thickness, t.material)
        out.append(Solid(f"{t.name}.top", "table-top", t.height - t.top_thickness, t.height,
                         t.material, footprint=_rect(t.center, t.size, t.rotation)))
    for c in sc.chairs:
        z_seat = c.seat_height - c.seat_thickness
        out += _legged(c.name, "chair", c.center, c.size, c.rotation, c.leg_size, z_seat, c.material)
        out.append(Solid(f"{c.name}.seat", "chair-seat", z_seat, c.seat_height, c.material,
                         footprint=_rect(c.center, c.size, c.rotation)))
        if c.back_height > c.seat_height:
            back = 1.0 * INCH
            ca, sa = math.cos(c.rotation), math.sin(c.rotation)
            off = -(c.size[1] - back) / 2  # the back stands on the seat's rear edge
            centre = (c.center[0] - sa * off, c.center[1] + ca * off)
            out.append(Solid(f"{c.name}.back", "chair-back", c.seat_height, c.back_height, c.material,
                             footprint=_rect(centre, (c.size[0], back), c.rotation)))
    for can in sc.cans:
        out.append(Solid(can.name, "can", can.z_bottom, can.z_bottom + CAN_HEIGHT, can.material,
                         center=can.at, radius=CAN_RADIUS))
    return out


JOIN = 1e-3  # m: wall ends closer than this meet


def _mitres(walls: list[Wall]) -> dict[tuple[int, int], tuple[Point, Point]]:
    """Corner joints, mitred: where exactly two walls end at the same point and are not
    (nearly) collinear, each wall's end corners move to where its faces meet the other
    wall's faces, so the corner is solid instead of leaving a square notch outside (or,
    for an obtuse corner, inside).  Key (wall index, 0 start / 1 end) -> the end's
    (right, left) corners looking from start to end, as `_slab` orders them."""
    ends: dict[tuple[int, int], list[tuple[int, int]]] = {}
    for wi, w in enumerate(walls):
        for e, p in enumerate((w.start, w.end)):
            ends.setdefault((round(p[0] / JOIN), round(p[1] / JOIN)), []).append((wi, e))
    out: dict[tuple[int, int], tuple[Point, Point]] = {}
    for group in ends.values():
        if len(group) != 2:
            continue
        (wa, ea), (wb, eb) = group
        A, B = walls[wa], walls[wb]
        pa, pb = (A.start, A.end)[ea], (B.start, B.end)[eb]
        ua = _unit(pa, (A.end, A.start)[ea])  # pointing away from the joint, along each wall
        ub = _unit(pb, (B.end, B.start)[eb])
        cross = ua[0] * ub[1] - ua[1] * ub[0]
        if abs(cross) < math.sin(math.radians(20)):  # collinear or too sharp: square ends
            continue
        side = {}
        for (wi, e, w, p, u, v) in ((wa, ea, A, pa, ua, ub), (wb, eb, B, pb, ub, ua)):
            n = (-u[1], u[0])  # left of "away from the joint"
            side[wi] = (p, u, n, w.thickness / 2, 1.0 if n[0] * v[0] + n[1] * v[1] > 0 else -1.0)
        corners = {}
        for wi, other in ((wa, wb), (wb, wa)):
            p, u, n, h, inner = side[wi]
            q, v, m, k, inner_o = side[other]
            got = {}
            for s_ in (1.0, -1.0):  # this wall's face at +n (s_=1) or -n
                same = s_ * inner  # +1: the face towards the other wall (the inner face)
                a0 = (p[0] + s_ * h * n[0], p[1] + s_ * h * n[1])
                b0 = (q[0] + same * inner_o * k * m[0], q[1] + same * inner_o * k * m[1])
                got[s_] = _meet(a0, u, b0, v)
            corners[wi] = got
        for wi, e in ((wa, ea), (wb, eb)):
            got = corners[wi]
            # "away" runs start->end at the start, end->start at the end; left of the wall
            # (start->end) is +n at the start and -n at the end
            left, right = (got[1.0], got[-1.0]) if e == 0 else (got[-1.0], got[1.0])
            out[(wi, e)] = (right, left)
    return out


def _unit(a: Point, b: Point) -> Point:
    d = math.dist(a, b)
    return ((b[0] - a[0]) / d, (b[1] - a[1]) / d)


def _meet(a: Point, u: Point, b: Point, v: Point) -> Point:
    """Where the lines a + s u and b + t v cross (they are not parallel)."""
    den = u[0] * v[1] - u[1] * v[0]
    s_ = ((b[0] - a[0]) * v[1] - (b[1] - a[1]) * v[0]) / den
    return (a[0] + s_ * u[0], a[1] + s_ * u[1])


def _legged(name: str, kind: str, center: Point, size: Point, rotation: float, leg: float,
            z_top: float, material: Material) -> list[Solid]:
    inset = ((size[0] - leg) / 2, (size[1] - leg) / 2)
    c, s = math.cos(rotation), math.sin(rotation)
    out = []
    for i, (sx, sy) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1))):
        x, y = sx * inset[0], sy * inset[1]
        p = (center[0] + c * x - s * y, center[1] + s * x + c * y)
        out.append(Solid(f"{name}.leg{i}", f"{kind}-leg", 0.0, z_top, material,
                         footprint=_rect(p, (leg, leg), rotation)))
    return out


def _door_leaf(w: Wall, d: Door, ux: float, uy: float) -> Solid:
    """The leaf: hinged at one jamb, rotated `swing` out of the wall towards `side`.

    As in a real frame, the hinge sits on the face of the wall the leaf swings out of,
    and the leaf's inner face (the one towards the opening) starts at the jamb's corner:
    the leaf leaves the full `width` clear at that face.
    """
    sign = 1.0 if d.hinge == "start" else -1.0
    hinge_at = d.at - sign * d.width / 2
    towards_left = (d.side == "left")
    nx, ny = (-uy, ux) if towards_left else (uy, -ux)  # unit normal into the swing side
    hx = w.start[0] + ux * hinge_at + nx * w.thickness / 2
    hy = w.start[1] + uy * hinge_at + ny * w.thickness / 2
    base = math.atan2(uy, ux) if d.hinge == "start" else math.atan2(-uy, -ux)
    # left of the wall direction is +90 deg; the leaf turns from `base` towards that side
    turn = d.swing if towards_left == (d.hinge == "start") else -d.swing
    ang = base + turn
    lx, ly = math.cos(ang), math.sin(ang)
    # shift the slab's centre line half a thickness away from the opening
    px, py = -ly, lx
    if px * ux * sign + py * uy * sign > 0:
        px, py = -px, -py
    hx, hy = hx + px * d.thickness / 2, hy + py * d.thickness / 2
    tip = (hx + lx * d.width, hy + ly * d.width)
    return Solid(d.name, "door", 0.0, d.height, d.material, footprint=_slab((hx, hy), tip, d.thickness))


# ----------------------------------------------------------------------------- loading
_SECTIONS = {"scenario", "robot", "walls", "doors", "boxes", "bookcases", "posts", "tables", "chairs",
             "cans", "people", "iron", "lights"}
# The robot the validator checks start poses against: world/robots/herbert.toml's base
# (an 18" disc, 4 ft tall).  A scenario does not name its robot, so this is the default.
ROBOT_RADIUS = 9 * INCH
ROBOT_HEIGHT = 48 * INCH
OVERLAP = 0.005  # m: solids may touch (a bookcase against a wall); deeper is an overlap


def load_scenario(path: str | Path, seed: int | None = None) -> Scenario:
    """Read and validate a scenario file; `seed` overrides the file's seed."""
    path = str(path)
    try:
        source = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise ScenarioError(path, f"cannot read scenario: {e.strerror}") from None
    return parse_scenario(source, path, seed)


def parse_scenario(source: str, path: str = "<scenario>", seed: int | None = None,
                   check_start: bool = True) -> Scenario:
    try:
        data = tomllib.loads(source)
    except tomllib.TOMLDecodeError as e:
        raise from_toml_error(path, e, source) from None
    r = TomlReader(path, source)
    for k in data:
        if k not in _SECTIONS:
            raise r.fail(k, "unknown section", hint="sections: " + ", ".join(sorted(_SECTIONS)))
    for k in ("scenario", "robot"):
        if k not in data:
            raise ScenarioError(path, f"missing [{k}] table",
                                hint="a scenario needs [scenario] (name, seed) and [robot] (start, home)")
    head = r.table(data["scenario"], "scenario", {"name", "seed", "duration", "floor"}, {"seed"})
    file_seed = head["seed"]
    if not isinstance(file_seed, int) or isinstance(file_seed, bool) or file_seed < 0:
        raise r.fail("scenario.seed", f"expected a non-negative integer, got {file_seed!r}")
    robot = r.table(data["robot"], "robot", {"start", "home"}, {"start"})
    start = Pose(*r.pose(robot["start"], "robot.start"))
    sc = Scenario(path=path, name=str(head.get("name", Path(path).stem)),
                  seed=file_seed if seed is None else int(seed),
                  duration=r.time(head.get("duration", "60 s"), "scenario.duration"),
                  floor=r.choice(head, "scenario", "floor", ("carpet", "tile", "concrete"), "tile"),
                  start=start, home=Pose(*r.pose(robot["home"], "robot.home")) if "home" in robot else start)

    for i, t in enumerate(r.array(data, "walls")):
        k = f"walls[{i}]"
        r.table(t, k, {"name", "from", "to", "thickness", "height", "material", "finish"}, {"from", "to"})
        a, b = r.point(t["from"], f"{k}.from"), r.point(t["to"], f"{k}.to")
        if math.dist(a, b) < 1e-6:
            raise r.fail(k, "a wall needs distinct `from` and `to` points")
        sc.walls.append(Wall(r.name(t, k, "wall", i), a, b,
                             r.length(t.get("thickness", "4 in"), f"{k}.thickness"),
                             r.length(t.get("height", "8 ft"), f"{k}.height"),
                             r.material(t, k, LIGHT)))
    wall_index = {w.name: i for i, w in enumerate(sc.walls)}

    for i, t in enumerate(r.array(data, "doors")):
        k = f"doors[{i}]"
        r.table(t, k, {"name", "wall", "at", "width", "hinge", "swing", "side", "thickness",
                       "height", "material", "finish"}, {"wall", "at", "width"})
        w = t["wall"]
        if isinstance(w, str) and w in wall_index:
            wi = wall_index[w]
        elif isinstance(w, int) and not isinstance(w, bool) and 0 <= w < len(sc.walls):
            wi = w
        else:
            raise r.fail(f"{k}.wall", f"no wall {w!r}",
                         hint="name a wall (walls have: " + ", ".join(wall_index) + ") or give its index")
        wall = sc.walls[wi]
        at, width = r.length(t["at"], f"{k}.at", False), r.length(t["width"], f"{k}.width")
        length = math.dist(wall.start, wall.end)
        if width > length:
            raise r.fail(f"{k}.width", f"the door ({width / INCH:.0f} in) is wider than wall '{wall.name}' "
                         f"({length / INCH:.0f} in long)")
        if at - width / 2 < 0 or at + width / 2 > length:
            raise r.fail(f"{k}.at", f"the opening [{at - width / 2:.2f} m, {at + width / 2:.2f} m] runs off "
                         f"wall '{wall.name}' ({length:.2f} m long)")
        swing = r.angle(t.get("swing", "30 deg"), f"{k}.swing")
        if not 0 <= swing <= math.pi / 2 + 1e-9:
            raise r.fail(f"{k}.swing", "expected 0 deg (closed) .. 90 deg (flat open)")
        sc.doors.append(Door(r.name(t, k, "door", i), wi, at, width,
                             r.choice(t, k, "hinge", ("start", "end"), "start"), swing,
                             r.choice(t, k, "side", ("left", "right"), "left"),
                             r.length(t.get("thickness", "1.5 in"), f"{k}.thickness"),
                             r.length(t.get("height", "80 in"), f"{k}.height"),
                             r.material(t, k, LIGHT)))

    for kind, plural, height, albedo in (("box", "boxes", "2 ft", LIGHT), ("bookcase", "bookcases", "6 ft", DARK)):
        for i, t in enumerate(r.array(data, plural)):
            k = f"{plural}[{i}]"
            r.table(t, k, {"name", "center", "size", "rotation", "height", "material", "finish"}
                    | ({"on"} if plural == "boxes" else set()), {"center", "size"})
            getattr(sc, plural).append(Block(
                r.name(t, k, kind, i), kind, r.point(t["center"], f"{k}.center"), r.size(t["size"], f"{k}.size"),
                r.angle(t.get("rotation", "0 deg"), f"{k}.rotation"),
                r.length(t.get("height", height), f"{k}.height"), r.material(t, k, albedo), t.get("on")))

    for i, t in enumerate(r.array(data, "posts")):
        k = f"posts[{i}]"
        r.table(t, k, {"name", "center", "shape", "diameter", "size", "rotation", "height", "material",
                       "finish"}, {"center"})
        shape = r.choice(t, k, "shape", ("round", "square"), "round")
        if shape == "round":
            if "size" in t:
                raise r.fail(f"{k}.size", "a round post has a `diameter`, not a `size`")
            d = r.length(t.get("diameter", "1 ft"), f"{k}.diameter")
            size = (d, d)
        else:
            if "diameter" in t:
                raise r.fail(f"{k}.diameter", "a square post has a `size` [width, depth], not a `diameter`")
            size = r.size(t.get("size", ["1 ft", "1 ft"]), f"{k}.size")
        sc.posts.append(Post(r.name(t, k, "post", i), shape, r.point(t["center"], f"{k}.center"), size,
                             r.angle(t.get("rotation", "0 deg"), f"{k}.rotation"),
                             r.length(t.get("height", "8 ft"), f"{k}.height"), r.material(t, k, LIGHT)))

    for i, t in enumerate(r.array(data, "tables")):
        k = f"tables[{i}]"
        r.table(t, k, {"name", "center", "size", "rotation", "height", "top_thickness", "leg_size",
                       "material", "finish"}, {"center", "size"})
        tab = Table(r.name(t, k, "table", i), r.point(t["center"], f"{k}.center"), r.size(t["size"], f"{k}.size"),
                    r.angle(t.get("rotation", "0 deg"), f"{k}.rotation"),
                    r.length(t.get("height", "29 in"), f"{k}.height"),
                    r.length(t.get("top_thickness", "1 in"), f"{k}.top_thickness"),
                    r.length(t.get("leg_size", "2 in"), f"{k}.leg_size"), r.material(t, k, LIGHT))
        if tab.top_thickness >= tab.height:
            raise r.fail(f"{k}.top_thickness", "the top is thicker than the table is tall")
        sc.tables.append(tab)
    table_by_name = {t.name: t for t in sc.tables}

    for i, t in enumerate(r.array(data, "chairs")):
        k = f"chairs[{i}]"
        r.table(t, k, {"name", "center", "size", "rotation", "seat_height", "seat_thickness", "back_height",
                       "leg_size", "material", "finish"}, {"center"})
        sc.chairs.append(Chair(
            r.name(t, k, "chair", i), r.point(t["center"], f"{k}.center"),
            r.size(t.get("size", ["17 in", "17 in"]), f"{k}.size"),
            r.angle(t.get("rotation", "0 deg"), f"{k}.rotation"),
            r.length(t.get("seat_height", "18 in"), f"{k}.seat_height"),
            r.length(t.get("seat_thickness", "1 in"), f"{k}.seat_thickness"),
            r.length(t.get("back_height", "34 in"), f"{k}.back_height", False),
            r.length(t.get("leg_size", "1 in"), f"{k}.leg_size"), r.material(t, k, DARK)))

    for i, b in enumerate(sc.boxes):  # boxes standing on tables, now the tables are known
        if b.on is None:
            continue
        if b.on not in table_by_name:
            raise r.fail(f"boxes[{i}].on", f"no table named {b.on!r}",
                         hint="tables: " + (", ".join(table_by_name) or "(none)") + "; omit `on` for the floor")
        sc.boxes[i] = dataclasses.replace(b, z_bottom=table_by_name[b.on].height)

    box_by_name = {b.name: b for b in sc.boxes}
    for i, t in enumerate(r.array(data, "cans")):
        k = f"cans[{i}]"
        r.table(t, k, {"name", "at", "on", "material", "finish"}, {"at"})
        at = r.point(t["at"], f"{k}.at")
        on = t.get("on")
        z = 0.0
        if on is not None:
            # a table, or a box (a counter, a cabinet: solid to the IRs down to the floor)
            sup = table_by_name.get(on) or box_by_name.get(on)
            if sup is None:
                raise r.fail(f"{k}.on", f"no table or box named {on!r}",
                             hint="tables: " + (", ".join(table_by_name) or "(none)") + "; boxes: "
                             + (", ".join(box_by_name) or "(none)") + "; omit `on` for the floor")
            if not _inside(at, _rect(sup.center, sup.size, sup.rotation)):
                raise r.fail(f"{k}.at", f"the can is not over {'table' if on in table_by_name else 'box'} {on!r}")
            z = sup.height if on in table_by_name else sup.z_bottom + sup.height
        sc.cans.append(Can(r.name(t, k, "can", i), at, on, z, r.material(t, k, CAN_ALUMINIUM)))

    for i, t in enumerate(r.array(data, "people")):
        k = f"people[{i}]"
        r.table(t, k, {"name", "path", "speed", "loop", "delay", "leg_radius", "material", "finish"},
                {"path"})
        pts = t["path"]
        if not isinstance(pts, list) or len(pts) < 1:
            raise r.fail(f"{k}.path", "expected a list of waypoints [[x, y], ...]")
        loop = t.get("loop", False)
        if not isinstance(loop, bool):
            raise r.fail(f"{k}.loop", f"expected true or false, got {loop!r}")
        sc.people.append(Person(r.name(t, k, "person", i),
                                tuple(r.point(p, f"{k}.path[{j}]") for j, p in enumerate(pts)),
                                r.speed(t.get("speed", "1 m/s"), f"{k}.speed"), loop,
                                r.time(t.get("delay", "0 s"), f"{k}.delay"),
                                r.length(t.get("leg_radius", "2.5 in"), f"{k}.leg_radius"),
                                r.material(t, k, DARK)))

    for i, t in enumerate(r.array(data, "iron")):
        k = f"iron[{i}]"
        r.table(t, k, {"name", "center", "radius", "strength"}, {"center", "radius"})
        strength = r.angle(t.get("strength", "25 deg"), f"{k}.strength")
        if abs(strength) > math.radians(45):
            raise r.fail(f"{k}.strength", "TR 1151's compass never deviates more than 45 deg")
        sc.iron.append(IronRegion(r.name(t, k, "iron", i), r.point(t["center"], f"{k}.center"),
                                  r.length(t["radius"], f"{k}.radius"), strength))

    for i, t in enumerate(r.array(data, "lights")):
        k = f"lights[{i}]"
        r.table(t, k, {"name", "center", "radius", "rate"}, {"center", "radius"})
        rate = t.get("rate", 0.5)
        if not isinstance(rate, (int, float)) or isinstance(rate, bool) or rate < 0:
            raise r.fail(f"{k}.rate", f"expected false triggers per second per sensor (>= 0), got {rate!r}")
        sc.lights.append(Light(r.name(t, k, "light", i), r.point(t["center"], f"{k}.center"),
                               r.length(t["radius"], f"{k}.radius"), float(rate)))

    names: dict[str, str] = {}
    for plural in ("walls", "doors", "boxes", "bookcases", "posts", "tables", "chairs", "cans", "people"):
        for i, obj in enumerate(getattr(sc, plural)):
            if obj.name in names:
                raise r.fail(f"{plural}[{i}].name", f"name {obj.name!r} is already used by {names[obj.name]}")
            names[obj.name] = f"{plural}[{i}]"
    _validate_layout(sc, r, names)
    problem = start_problem(sc, sc.start) if check_start else None
    if problem:
        raise r.fail("robot.start", problem, hint="move the start pose into free floor inside the walls")
    return sc


# ----------------------------------------------------------------------------- validation
def _key_of(solid_name: str, names: dict[str, str]) -> str:
    """The key path of the scenario entry a solid comes from ("tables[0]" for "desk.leg2")."""
    if solid_name in names:
        return names[solid_name]
    head = solid_name.rsplit(".", 1)[0]
    return names.get(head, solid_name)


def _validate_layout(sc: Scenario, r: TomlReader, names: dict[str, str]) -> None:
    """Worlds that cannot exist: duplicate or overlapping walls, overlapping door
    openings, solids standing in one another (or in a wall, or in a door's swing)."""
    for i, a in enumerate(sc.walls):
        for j in range(i + 1, len(sc.walls)):
            b = sc.walls[j]
            overlap = _collinear_overlap(a, b)
            if overlap > max(a.thickness, b.thickness):
                raise r.fail(f"walls[{j}]", f"wall '{b.name}' lies along wall '{a.name}' for "
                             f"{overlap / INCH:.0f} in (a duplicate wall)", hint="remove one of them, or shorten it")
    for i, a in enumerate(sc.doors):
        for j in range(i + 1, len(sc.doors)):
            b = sc.doors[j]
            if a.wall == b.wall and abs(a.at - b.at) < (a.width + b.width) / 2:
                raise r.fail(f"doors[{j}].at", f"door '{b.name}' overlaps door '{a.name}' in wall "
                             f"'{sc.walls[a.wall].name}'", hint="doors in one wall need separate openings")
    solids = [s for s in sc.static_solids() if s.z_bottom < s.z_top]
    walls = [s for s in solids if s.kind == "wall"]
    things = [s for s in solids if s.kind != "wall"]
    for i, a in enumerate(things):
        others = things[i + 1:] + (walls if a.kind != "door" else [])
        for b in others:
            if _key_of(a.name, names) == _key_of(b.name, names) and a.kind != "door":
                continue  # a table's own legs and top
            if min(a.z_top, b.z_top) - max(a.z_bottom, b.z_bottom) <= 0.01:
                continue  # one above the other (a box on a table, a chair under its top)
            depth = penetration(a, b)
            if depth > OVERLAP:
                ka, kb = _key_of(a.name, names), _key_of(b.name, names)
                what = "the swing of door" if a.kind == "door" else ""
                raise r.fail(ka, f"{what + ' ' if what else ''}'{a.name}' overlaps '{b.name}' ({kb}) by "
                             f"{depth / INCH:.1f} in", hint="solids may touch but not stand in one another")


def _collinear_overlap(a: Wall, b: Wall) -> float:
    """Length two walls share along one line (0 unless they are collinear)."""
    L = math.dist(a.start, a.end)
    ux, uy = (a.end[0] - a.start[0]) / L, (a.end[1] - a.start[1]) / L
    tol = max(a.thickness, b.thickness) / 2
    along = []
    for p in (b.start, b.end):
        dx, dy = p[0] - a.start[0], p[1] - a.start[1]
        if abs(dx * uy - dy * ux) > tol:
            return 0.0
        along.append(dx * ux + dy * uy)
    lo, hi = sorted(along)
    return max(0.0, min(hi, L) - max(lo, 0.0))


def start_problem(sc: Scenario, pose: Pose) -> str | None:
    """Why the robot cannot start at `pose` (None: it can): its disc stands in a solid,
    or the pose is outside the building its walls close."""
    p = (pose.x, pose.y)
    for s in sc.static_solids():
        if s.z_bottom >= ROBOT_HEIGHT or s.z_top <= 0:
            continue
        d = signed_distance(p, s)
        if d < ROBOT_RADIUS - OVERLAP:
            where = (f"centre is inside '{s.name}'" if d < 0 else
                     f"18 in disc overlaps '{s.name}' by {(ROBOT_RADIUS - d) / INCH:.1f} in")
            return f"the start pose ({pose.x:.2f} m, {pose.y:.2f} m) is not free: the robot's {where}"
    if _closed(sc.walls) and not _enclosed(sc.walls, p):
        return f"the start pose ({pose.x:.2f} m, {pose.y:.2f} m) is outside the walls"
    return None


def _closed(walls: list[Wall]) -> bool:
    """Every wall end meets another wall (at its end or along it): the walls close rooms."""
    if len(walls) < 3:
        return False
    for i, w in enumerate(walls):
        for p in (w.start, w.end):
            if not any(_on_wall(p, o) for j, o in enumerate(walls) if j != i):
                return False
    return True


def _on_wall(p: Point, w: Wall) -> bool:
    d, _ = nearest_on_polygon(p, (w.start, w.end))
    return d <= w.thickness / 2 + JOIN


def _enclosed(walls: list[Wall], p: Point) -> bool:
    """Every ray from p (16 directions) meets a wall's centreline (doors ignored)."""
    for k in range(16):
        a = 2 * math.pi * (k + 0.5) / 16
        dx, dy = math.cos(a), math.sin(a)
        hit = False
        for w in walls:
            (x0, y0), (x1, y1) = w.start, w.end
            ex, ey = x1 - x0, y1 - y0
            den = dx * ey - dy * ex
            if abs(den) < 1e-12:
                continue
            t = ((x0 - p[0]) * ey - (y0 - p[1]) * ex) / den
            u = ((x0 - p[0]) * dy - (y0 - p[1]) * dx) / den
            if t > 0 and -1e-9 <= u <= 1 + 1e-9:
                hit = True
                break
        if not hit:
            return False
    return True


def _inside(p: Point, poly: tuple[Point, ...]) -> bool:
    """Point in convex counter-clockwise polygon."""
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        if (x1 - x0) * (p[1] - y0) - (y1 - y0) * (p[0] - x0) < -1e-9:
            return False
    return True
