"""Seeded office layouts for navigation experiments (`herbertc world generate`).

A layout is a grid of rooms under one roof, in the spirit of TR 1151 chapter 5: plain
rooms, 3-5 ft corridors (a corridor row and/or column, so L, T and + junctions occur),
a pier that narrows a corridor, doors 26-36" in both wall orientations with the hinge on
either jamb and the leaf swung into either room, furniture (desks with legs, chairs,
bookcases, waste bins, cartons), round and square posts, light and dark materials, and a
start pose anywhere on free floor.  The output is ordinary scenario TOML, so a layout is
checked by the same validator as a hand-written file; `generate_layout` loads what it
wrote and would raise if it were not valid (tests/world/test_world_generate.py runs
hundreds of seeds).

Every draw comes from `default_rng([seed, GENERATE_COMPONENT])`: the same seed gives the
same file, byte for byte.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .scenario import ROBOT_RADIUS, Scenario, parse_scenario
from .solids import FOOT, INCH, Solid, penetration, signed_distance

GENERATE_COMPONENT = 300  # Generator stream id: [seed, GENERATE_COMPONENT]
WALL = 4 * INCH
DOOR_WIDTHS = (26, 26, 26, 28, 30, 32, 34, 36)  # in; 26" (figure 5-16's, 4" clearance) is the common one
PASSAGE = 26 * INCH  # free floor kept between furniture: the robot (18") fits with 4" a side
# A leaf ajar at `swing` leaves width * sin(swing) between its tip and the far jamb: at
# 30 deg a 26" door leaves 13", which the 18" robot cannot pass.  The leaf swings at least
# far enough to leave the robot 2" a side there (26": 58 deg; figure 5-16's door: 60 deg).
LEAF_GAP = 2 * ROBOT_RADIUS + 4 * INCH
SWING_MAX = 80.0  # deg
START_CLEAR = 6 * INCH  # free floor round the robot's rim at the start


@dataclass
class Layout:
    """A generated layout: the scenario TOML and what it was built from."""

    seed: int
    text: str
    rooms: int
    corridor: str  # "", "row", "column", "L", "T", "+"
    notes: list[str] = field(default_factory=list)

    def scenario(self, seed: int | None = None) -> Scenario:
        return parse_scenario(self.text, f"<generated layout {self.seed}>", seed)


def _q(v: float) -> str:
    return f'"{v / INCH:.2f} in"'


def _pt(p: tuple[float, float]) -> str:
    return f"[{_q(p[0])}, {_q(p[1])}]"


class _Builder:
    def __init__(self, seed: int, rooms: int | None, dark: float, duration: float) -> None:
        self.rng = np.random.default_rng([seed, GENERATE_COMPONENT])
        self.seed, self.dark, self.duration = seed, dark, duration
        self.rooms = rooms
        self.walls: list[dict] = []
        self.doors: list[dict] = []
        self.items: list[tuple[str, dict, Solid]] = []  # (section, entry, footprint)
        self.keep_clear: list[tuple[float, float, float]] = []  # (x, y, radius) kept free (doorways)
        self.n = 0

    def name(self, kind: str) -> str:
        self.n += 1
        return f"{kind}{self.n}"

    def material(self) -> str:
        return "dark" if self.rng.random() < self.dark else "light"

    # -------------------------------------------------------------- the grid of rooms
    def grid(self) -> None:
        rng = self.rng
        n = self.rooms if self.rooms is not None else int(rng.integers(2, 7))
        shapes = [(c, r) for c in range(1, 5) for r in range(1, 4) if c * r == n] or [(n, 1)]
        cols, rows = shapes[int(rng.integers(len(shapes)))]
        self.cols, self.rows = cols, rows
        widths = [float(rng.integers(32, 57)) * 3 * INCH for _ in range(cols)]  # 8-14 ft
        heights = [float(rng.integers(32, 53)) * 3 * INCH for _ in range(rows)]  # 8-13 ft
        corr_row = corr_col = None
        if rows >= 2 and rng.random() < 0.6:
            corr_row = int(rng.integers(rows))
            heights[corr_row] = float(rng.integers(12, 21)) * 3 * INCH  # 3-5 ft
        if cols >= 2 and rng.random() < (0.5 if corr_row is not None else 0.6):
            corr_col = int(rng.integers(cols))
            widths[corr_col] = float(rng.integers(12, 21)) * 3 * INCH
        self.corr_row, self.corr_col = corr_row, corr_col
        self.xs = np.concatenate([[0.0], np.cumsum(widths)])
        self.ys = np.concatenate([[0.0], np.cumsum(heights)])
        self.corr = {(c, r) for c in range(cols) for r in range(rows) if r == corr_row or c == corr_col}
        if corr_row is not None and corr_col is not None:
            edge = (corr_row in (0, rows - 1)) + (corr_col in (0, cols - 1))
            self.corridor = {2: "L", 1: "T", 0: "+"}[edge]
        else:
            self.corridor = "row" if corr_row is not None else ("column" if corr_col is not None else "")
        W, H = float(self.xs[-1]), float(self.ys[-1])
        wall_mat = "dark" if rng.random() < self.dark / 2 else "light"
        for a, b, nm in (((0, 0), (W, 0), "south"), ((W, 0), (W, H), "east"), ((W, H), (0, H), "north"),
                         ((0, H), (0, 0), "west")):
            self.walls.append({"name": nm, "from": a, "to": b, "material": wall_mat})
        # interior segments: one per pair of neighbouring cells, none inside a corridor
        segs = []
        for c in range(1, cols):
            for r in range(rows):
                segs.append(((c - 1, r), (c, r), (self.xs[c], self.ys[r]), (self.xs[c], self.ys[r + 1])))
        for r in range(1, rows):
            for c in range(cols):
                segs.append(((c, r - 1), (c, r), (self.xs[c], self.ys[r]), (self.xs[c + 1], self.ys[r])))
        # a random spanning tree over the cells: corridor-to-corridor joins are open floor
        parent = {cell: cell for cell in ((c, r) for c in range(cols) for r in range(rows))}

        def root(x):
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        order = list(rng.permutation(len(segs)))
        open_joins = [k for k in order if segs[k][0] in self.corr and segs[k][1] in self.corr]
        for k in open_joins:
            parent[root(segs[k][0])] = root(segs[k][1])
        for k in order:
            a, b, p, q = segs[k]
            if k in open_joins:
                continue
            nm = self.name("wall")
            self.walls.append({"name": nm, "from": tuple(map(float, p)), "to": tuple(map(float, q)),
                               "material": wall_mat})
            joined = root(a) != root(b)
            if joined or rng.random() < 0.3:
                if self.door(nm, p, q, a, b):
                    parent[root(a)] = root(b)
        for k in order:  # still apart (a wall too short for a door): open the join
            a, b, p, q = segs[k]
            if root(a) != root(b):
                self.walls = [w for w in self.walls if not (w["from"] == tuple(map(float, p))
                                                            and w["to"] == tuple(map(float, q)))]
                parent[root(a)] = root(b)
                self.notes.append(f"open join between {a} and {b}")

    notes: list[str]

    def door(self, wall: str, p, q, a, b) -> bool:
        rng = self.rng
        length = math.dist(p, q)
        width = float(DOOR_WIDTHS[int(rng.integers(len(DOOR_WIDTHS)))]) * INCH
        margin = WALL + 6 * INCH
        if length < width + 2 * margin:
            return False
        at = float(rng.uniform(margin + width / 2, length - margin - width / 2))
        # the leaf swings into a room, not into a corridor it could span
        if (a in self.corr) != (b in self.corr):
            side = "left" if self.left_of(p, q, b if a in self.corr else a) else "right"
        else:
            side = "left" if rng.random() < 0.5 else "right"
        # one integers() draw as before the LEAF_GAP rule (the rest of the layout keeps its
        # draws), mapped onto the passable range of this width
        lo = math.degrees(math.asin(min(1.0, LEAF_GAP / width)))
        swing = math.ceil(10 * (lo + (float(rng.integers(30, 76)) - 30) / 45 * (SWING_MAX - lo))) / 10
        self.doors.append({"name": self.name("door"), "wall": wall, "at": at, "width": width,
                           "hinge": "start" if rng.random() < 0.5 else "end", "side": side,
                           "swing": swing, "material": "light" if rng.random() >= self.dark else "dark"})
        ux, uy = (q[0] - p[0]) / length, (q[1] - p[1]) / length
        cx, cy = p[0] + ux * at, p[1] + uy * at
        for s_ in (1, -1):  # the floor either side of the opening stays clear (and the leaf's sweep)
            self.keep_clear.append((cx - s_ * uy * 2 * FOOT, cy + s_ * ux * 2 * FOOT, width / 2 + 2.5 * FOOT))
        return True

    def left_of(self, p, q, cell) -> bool:
        """Is the cell's centre on the left of the wall p -> q?"""
        c, r = cell
        cx, cy = (self.xs[c] + self.xs[c + 1]) / 2, (self.ys[r] + self.ys[r + 1]) / 2
        return (q[0] - p[0]) * (cy - p[1]) - (q[1] - p[1]) * (cx - p[0]) > 0

    # -------------------------------------------------------------- furniture and posts
    def cell_box(self, cell) -> tuple[float, float, float, float]:
        c, r = cell
        h = WALL / 2
        return self.xs[c] + h, self.ys[r] + h, self.xs[c + 1] - h, self.ys[r + 1] - h

    def fits(self, s: Solid) -> bool:
        for _, _, o in self.items:
            if penetration(s, o) > -PASSAGE:
                return False
        for x, y, rad in self.keep_clear:
            if signed_distance((x, y), s) < rad:
                return False
        return True

    def furnish(self) -> None:
        rng = self.rng
        for cell in ((c, r) for c in range(self.cols) for r in range(self.rows)):
            x0, y0, x1, y1 = self.cell_box(cell)
            if cell in self.corr:
                if not (cell[0] == self.corr_col and cell[1] == self.corr_row) and rng.random() < 0.35:
                    self.pier(x0, y0, x1, y1)
                continue
            for _ in range(int(rng.integers(0, 5))):
                kind = ("desk", "chair", "bookcase", "bin", "carton", "post", "post")[int(rng.integers(7))]
                for _attempt in range(20):
                    if self.place(kind, x0, y0, x1, y1):
                        break

    def pier(self, x0, y0, x1, y1) -> None:
        """A pier along one side of a corridor cell: the corridor narrows by 6-12 in."""
        rng = self.rng
        depth = float(rng.integers(6, 13)) * INCH
        horizontal = self.corr_row is not None and (y0 + y1) / 2 > self.ys[self.corr_row] \
            and (y0 + y1) / 2 < self.ys[self.corr_row + 1]
        if horizontal:
            span = x1 - x0 - 2 * FOOT
            if span < 2 * FOOT or (y1 - y0) - depth < 30 * INCH:
                return
            cy = y0 + depth / 2 if rng.random() < 0.5 else y1 - depth / 2
            centre, size = ((x0 + x1) / 2, cy), (span, depth)
        else:
            span = y1 - y0 - 2 * FOOT
            if span < 2 * FOOT or (x1 - x0) - depth < 30 * INCH:
                return
            cx = x0 + depth / 2 if rng.random() < 0.5 else x1 - depth / 2
            centre, size = (cx, (y0 + y1) / 2), (depth, span)
        s = _rect_solid(centre, size, 0.0)
        if self.fits(s):
            self.items.append(("boxes", {"name": self.name("pier"), "center": centre, "size": size,
                                         "height": 8 * FOOT, "material": "light"}, s))

    def place(self, kind: str, x0, y0, x1, y1) -> bool:
        rng = self.rng
        mat = self.material()
        if kind in ("bin", "post") and (kind == "bin" or rng.random() < 0.6):
            d = 12 * INCH if kind == "bin" else float(rng.integers(6, 15)) * INCH
            r = d / 2
            against = kind == "bin" and rng.random() < 0.5
            c = self.spot(x0, y0, x1, y1, r, r, against)
            if c is None:
                return False
            s = Solid("", "post", 0, 1, center=c, radius=r)
            entry = {"name": self.name(kind), "shape": "round", "center": c, "diameter": d,
                     "height": (2 * FOOT if kind == "bin" else 8 * FOOT), "material": mat}
            section = "posts"
        else:
            size = {"desk": (60 * INCH, 30 * INCH), "chair": (17 * INCH, 17 * INCH),
                    "bookcase": (36 * INCH, 12 * INCH),
                    "carton": (float(rng.integers(12, 25)) * INCH, float(rng.integers(12, 25)) * INCH),
                    "post": (12 * INCH, 12 * INCH)}[kind]
            against = kind == "bookcase" or (kind in ("desk", "carton") and rng.random() < 0.6)
            turn = rng.random() < 0.5
            w, d = (size[1], size[0]) if turn else size
            c = self.spot(x0, y0, x1, y1, w / 2, d / 2, against)
            if c is None:
                return False
            rot = 90.0 if turn else 0.0
            s = _rect_solid(c, size, math.radians(rot))
            entry = {"name": self.name(kind), "center": c, "size": size, "rotation": rot, "material": mat}
            if kind == "post":
                entry["shape"] = "square"
                entry["height"] = 8 * FOOT
                section = "posts"
            elif kind == "desk":
                section = "tables"
            elif kind == "chair":
                section = "chairs"
            elif kind == "bookcase":
                section = "bookcases"
            else:
                section = "boxes"
                entry["height"] = 18 * INCH
        if not self.fits(s):
            return False
        self.items.append((section, entry, s))
        return True

    def spot(self, x0, y0, x1, y1, hw, hd, against: bool):
        """A centre for a footprint of half-size (hw, hd): flush against one of the cell's
        walls (half an inch off it) or free-standing with a passage all round."""
        rng = self.rng
        gap = 0.5 * INCH if against else PASSAGE
        lo_x, hi_x, lo_y, hi_y = x0 + gap + hw, x1 - gap - hw, y0 + gap + hd, y1 - gap - hd
        if lo_x > hi_x or lo_y > hi_y:
            return None
        x, y = float(rng.uniform(lo_x, hi_x)), float(rng.uniform(lo_y, hi_y))
        if against:
            side = int(rng.integers(4))
            x = (lo_x, hi_x, x, x)[side]
            y = (y, y, lo_y, hi_y)[side]
            # along its wall, keep the passage from the corners' walls
            if side < 2:
                y = float(np.clip(y, y0 + PASSAGE + hd, y1 - PASSAGE - hd)) if y1 - y0 > 2 * (PASSAGE + hd) else y
            else:
                x = float(np.clip(x, x0 + PASSAGE + hw, x1 - PASSAGE - hw)) if x1 - x0 > 2 * (PASSAGE + hw) else x
        return (x, y)

    # -------------------------------------------------------------- the start pose
    def start(self, sc: Scenario) -> tuple[float, float, float]:
        rng = self.rng
        solids = [s for s in sc.static_solids() if s.z_bottom < 4 * FOOT]
        W, H = float(self.xs[-1]), float(self.ys[-1])
        for _ in range(2000):
            p = (float(rng.uniform(0, W)), float(rng.uniform(0, H)))
            if all(signed_distance(p, s) >= ROBOT_RADIUS + START_CLEAR for s in solids):
                return p[0], p[1], float(rng.integers(0, 360))
        raise RuntimeError(f"layout {self.seed}: no free floor for the start")  # never seen

    # -------------------------------------------------------------- the file
    def toml(self, start=None) -> str:
        out = [f"# A generated office layout: herbertc world generate --seed {self.seed}"
               + (f" --rooms {self.rooms}" if self.rooms is not None else "") + f" (dark {self.dark:g}).",
               f"# {self.cols}x{self.rows} rooms" + (f", corridor {self.corridor}" if self.corridor else ""),
               "[scenario]", f'name = "generated-{self.seed}"', f"seed = {self.seed}",
               f'duration = "{self.duration:g} s"', 'floor = "tile"', "", "[robot]"]
        x, y, h = start if start is not None else (float(self.xs[1]) / 2, float(self.ys[1]) / 2, 0.0)
        out.append(f'start = {{ x = {_q(x)}, y = {_q(y)}, heading = "{h:g} deg" }}')
        for w in self.walls:
            out += ["", "[[walls]]", f'name = "{w["name"]}"', f"from = {_pt(w['from'])}", f"to = {_pt(w['to'])}",
                    f'material = "{w["material"]}"']
        for d in self.doors:
            out += ["", "[[doors]]", f'name = "{d["name"]}"', f'wall = "{d["wall"]}"', f"at = {_q(d['at'])}",
                    f"width = {_q(d['width'])}", f'hinge = "{d["hinge"]}"', f'side = "{d["side"]}"',
                    f'swing = "{d["swing"]:g} deg"', f'material = "{d["material"]}"']
        for section, e, _ in self.items:
            out += ["", f"[[{section}]]", f'name = "{e["name"]}"']
            if "shape" in e:
                out.append(f'shape = "{e["shape"]}"')
            out.append(f"center = {_pt(e['center'])}")
            if "diameter" in e:
                out.append(f"diameter = {_q(e['diameter'])}")
            if "size" in e:
                out.append(f"size = {_pt(e['size'])}")
            if e.get("rotation"):
                out.append(f'rotation = "{e["rotation"]:g} deg"')
            if "height" in e:
                out.append(f"height = {_q(e['height'])}")
            out.append(f'material = "{e["material"]}"')
        return "\n".join(out) + "\n"


def _rect_solid(center, size, rotation) -> Solid:
    from .scenario import _rect
    return Solid("", "box", 0, 1, footprint=_rect(center, size, rotation))


def generate_layout(seed: int, rooms: int | None = None, dark: float = 0.3, duration: float = 150.0) -> Layout:
    """The layout of `seed`: `rooms` grid cells (default 2-6, drawn), each item dark with
    probability `dark`; the robot starts anywhere on free floor.  Raises ValueError for
    impossible options; the layout itself is valid by construction (and re-checked)."""
    if rooms is not None and not 1 <= rooms <= 12:
        raise ValueError("rooms: 1 to 12")
    if not 0.0 <= dark <= 1.0:
        raise ValueError("dark: a fraction 0..1")
    b = _Builder(int(seed), rooms, dark, duration)
    b.notes = []
    b.grid()
    b.furnish()
    draft = parse_scenario(b.toml(), f"<generated layout {seed}>", check_start=False)  # valid but for the start
    text = b.toml(b.start(draft))
    parse_scenario(text, f"<generated layout {seed}>")  # the validator passes it, start included
    return Layout(int(seed), text, b.cols * b.rows, b.corridor, b.notes)
