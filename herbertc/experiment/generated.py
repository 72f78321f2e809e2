"""Navigation over generated office layouts (world/generate.py): circuits/navigation.hb
on layouts nobody tuned it on.

A trial's seed is the layout's seed and the world's: `generate_layout(seed)` draws the
rooms, doors, furniture and start pose, and the world's sensors draw their flaws from
the same seed.  `generated` uses light materials only (the targets of
docs/navigation.md); `generated-dark` makes half the items (and some walls) dark.

Measures (docs/navigation.md, "Generated layouts"):
* contacts: contact begin events; contact_s: seconds with the rim within 3 mm of a
  solid (a long scrape is one event but many seconds); stalled_s: seconds the base's
  stall sensor is on;
* locked: some 60 s in which the robot's centre never got 0.5 m from where it was;
* door episodes: the robot's centre comes within 30 in of a door's wall line in front of
  the opening (reached), approaching with the wall on its left, on its right, or head on
  (travel within 45 deg of the door's axis); passed: it gets its whole body to the other
  side before going 4 ft from the opening.  Counted by width: 26 (26-27 in) or wide;
* clearance while following (moving, something within 2 ft), by what is nearest: a
  wall face, a convex corner (an exposed vertex of any footprint: door jambs, box and
  desk corners), a post (round or square), furniture faces, a door leaf.  Per run: the
  median of each kind and its sample count.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from .navigation import CIRCUIT, INCH, RADIUS
from .registry import Experiment, Paper, register
from .trial import WorldRun, world_run

FT = 12 * INCH
LOCK_S = 60.0
LOCK_RADIUS = 0.5
CONTACT_GAP = 0.003
FOLLOW = 24 * INCH
SIDES = ("left", "right", "head")
CLASSES = ("26", "wide")
KINDS = ("wall", "corner", "post", "furniture", "door")
# What each contact was with (contact_classes): the IR cannot see `hidden` solids at all
# (desk tops and chair seats lie between or above the rings' planes, figure 5-2) and sees
# `legs` (1-2 in) in one beam at most; `leaf` is a door leaf, `corner` an exposed convex
# vertex of any footprint (jambs, box and desk corners), `post` a round or square post or
# a bin; `furniture` the faces of boxes, bookcases, piers and chair backs.
CONTACT_CLASSES = ("wall", "corner", "post", "furniture", "leaf", "legs", "hidden")
BACKING = ("stuck", "unwedge", "retrace")  # translate drivers that drive the robot backwards
DURATION = 150.0
DARK = {"generated": 0.0, "generated-dark": 0.5}


@lru_cache(maxsize=64)
def layout(seed: int, dark: float):
    from herbertc.world.generate import generate_layout
    return generate_layout(seed, dark=dark, duration=DURATION).scenario()


def _trial(exp: Experiment, seed: int, variant, backend: str) -> WorldRun:
    return world_run(exp, seed, variant, backend, scenario=layout(seed, DARK[exp.name]))


# ------------------------------------------------------------------------------ geometry
@lru_cache(maxsize=64)
def geometry(seed: int, dark: float):
    """Edges (x0, y0, x1, y1), their kind index and whether each end is an exposed convex
    vertex; circles (x, y, r) and their kind index."""
    sc = layout(seed, dark)
    solids = [s for s in sc.static_solids() if s.z_bottom < 4 * FT]

    def kind(s) -> int:
        if s.kind == "post":
            return KINDS.index("post")
        if s.kind == "wall":
            return KINDS.index("wall")
        if s.kind == "door":
            return KINDS.index("door")
        return KINDS.index("furniture")

    edges, ekind, exposed = [], [], []
    circles, ckind = [], []
    for s in solids:
        if s.is_circle:
            circles.append((*s.center, s.radius))
            ckind.append(kind(s))
            continue
        poly = s.footprint
        vis = exposed_vertices(s, solids)
        for k in range(len(poly)):
            edges.append((*poly[k], *poly[(k + 1) % len(poly)]))
            ekind.append(kind(s))
            exposed.append((vis[k], vis[(k + 1) % len(poly)]))
    return (np.array(edges), np.array(ekind), np.array(exposed, dtype=bool),
            np.array(circles).reshape(-1, 3), np.array(ckind, dtype=int))


def nearest(seed: int, dark: float, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per sample: the rim's clearance to the nearest solid (m) and what it is (KINDS
    index, with exposed vertices as "corner" and posts always "post")."""
    e, ek, ex, c, ck = geometry(seed, dark)
    px, py = x[:, None], y[:, None]
    x0, y0, x1, y1 = (e[:, k][None, :] for k in range(4))
    vx, vy = x1 - x0, y1 - y0
    raw = ((px - x0) * vx + (py - y0) * vy) / (vx * vx + vy * vy)
    u = np.clip(raw, 0.0, 1.0)
    d = np.hypot(px - (x0 + u * vx), py - (y0 + u * vy))
    k = d.argmin(axis=1)
    rows = np.arange(len(x))
    best = d[rows, k]
    what = ek[k].copy()
    uk = raw[rows, k]
    at_vertex = ((uk <= 0) & ex[k, 0]) | ((uk >= 1) & ex[k, 1])
    what[at_vertex & (what != KINDS.index("post"))] = KINDS.index("corner")
    if len(c):
        dc = np.hypot(px - c[:, 0][None, :], py - c[:, 1][None, :]) - c[:, 2][None, :]
        kc = dc.argmin(axis=1)
        closer = dc[rows, kc] < best
        best = np.where(closer, dc[rows, kc], best)
        what = np.where(closer, ck[kc], what)
    return best - RADIUS, what


def contact_class(sc, name: str, x: float, y: float) -> str:
    """The CONTACT_CLASSES entry of a contact with solid `name` while the robot's centre
    was at (x, y)."""
    from herbertc.world.solids import nearest_on_polygon
    s = _solids_by_name(sc).get(name)
    if s is None:
        return "furniture"
    if s.kind in ("table-top", "chair-seat"):
        return "hidden"
    if s.kind.endswith("-leg"):
        return "legs"
    if s.kind == "door":
        return "leaf"
    if s.kind == "post":
        return "post"
    _, q = nearest_on_polygon((x, y), s.footprint)
    for v, vis in zip(s.footprint, _exposed(sc, name)):
        if vis and math.dist(q, v) < 1.5 * INCH:
            return "corner"
    return "wall" if s.kind == "wall" else "furniture"


_BY_NAME: dict[int, dict] = {}


def _solids_by_name(sc) -> dict:
    key = id(sc)
    if key not in _BY_NAME:
        _BY_NAME[key] = {s.name: s for s in sc.static_solids()}
    return _BY_NAME[key]


_EXPOSED: dict[tuple[int, str], list[bool]] = {}


def _exposed(sc, name: str) -> list[bool]:
    """Per vertex of solid `name`'s footprint: not covered by another solid (a convex
    corner the robot can meet)."""
    key = (id(sc), name)
    if key not in _EXPOSED:
        solids = [o for o in _solids_by_name(sc).values() if o.z_bottom < 4 * FT]
        _EXPOSED[key] = exposed_vertices(_solids_by_name(sc)[name], solids)
    return _EXPOSED[key]


def exposed_vertices(s, solids) -> list[bool]:
    """Per vertex of polygon solid `s`: a point 1 cm outward from it lies in none of the
    other `solids` (an exposed convex vertex, not a joint buried in a wall)."""
    from herbertc.world.solids import inside_polygon
    poly = s.footprint
    cx, cy = sum(p[0] for p in poly) / len(poly), sum(p[1] for p in poly) / len(poly)
    out = []
    for p in poly:
        dx, dy = p[0] - cx, p[1] - cy
        d = math.hypot(dx, dy) or 1.0
        q = (p[0] + 0.01 * dx / d, p[1] + 0.01 * dy / d)
        out.append(not any(o is not s and (math.dist(q, o.center) < o.radius if o.is_circle
                                           else inside_polygon(q, o.footprint)) for o in solids))
    return out


def contact_classes(sc, r: WorldRun) -> dict:
    """Contact events by class (contacts_<class>) and how many began while the robot was
    being driven backwards (contacts_backing)."""
    out = {f"contacts_{k}": 0 for k in CONTACT_CLASSES}
    out["contacts_backing"] = 0
    for tc, name in r.touched:
        i = min(int(np.searchsorted(r.t, tc)), len(r.t) - 1)
        out[f"contacts_{contact_class(sc, name, float(r.x[i]), float(r.y[i]))}"] += 1
        out["contacts_backing"] += int(r.drivers_t[max(i - 1, 0)] in BACKING)
    return out


# ------------------------------------------------------------------------------ measures
def locked(t: np.ndarray, x: np.ndarray, y: np.ndarray, span: float = LOCK_S, radius: float = LOCK_RADIUS) -> bool:
    """Some `span` seconds in which the centre never got `radius` from where it was."""
    if len(t) < 2 or t[-1] - t[0] < span:
        return False
    n = int(round(span / (t[1] - t[0])))
    for i in range(0, len(t) - n, max(1, n // 60)):
        if np.hypot(x[i:i + n + 1] - x[i], y[i:i + n + 1] - y[i]).max() < radius:
            return True
    return False


def door_episodes(sc, t, x, y, heading_deg) -> list[dict]:
    """Every approach to every door: width class, side the wall was on, passed or not."""
    out = []
    for d in sc.doors:
        w = sc.walls[d.wall]
        L = math.dist(w.start, w.end)
        ux, uy = (w.end[0] - w.start[0]) / L, (w.end[1] - w.start[1]) / L
        nx, ny = -uy, ux
        cx, cy = w.start[0] + ux * d.at, w.start[1] + uy * d.at
        a = (x - cx) * ux + (y - cy) * uy
        s = (x - cx) * nx + (y - cy) * ny
        far = np.hypot(x - cx, y - cy) > 4 * FT
        clear = w.thickness / 2 + RADIUS + 1 * INCH
        zone = (np.abs(a) < d.width / 2 + 3 * INCH) & (np.abs(s) < 30 * INCH) & (np.abs(s) > 0)
        i, n = 0, len(t)
        while i < n:
            if not zone[i] or i == 0 and zone[0]:
                i += 1
                continue
            sigma = 1.0 if s[i] > 0 else -1.0
            j0 = max(0, i - 20)
            dx, dy = x[i] - x[j0], y[i] - y[j0]
            if math.hypot(dx, dy) < 0.05:
                h = math.radians(heading_deg[i])
                dx, dy = math.cos(h), math.sin(h)
            m = math.hypot(dx, dy)
            dx, dy = dx / m, dy / m
            if abs(dx * nx + dy * ny) > math.cos(math.radians(45)):
                side = "head"
            else:
                wx, wy = -sigma * nx, -sigma * ny  # towards the wall
                side = "left" if dx * wy - dy * wx > 0 else "right"
            passed = False
            j = i
            while j < n and not far[j]:
                if sigma * s[j] < -clear:
                    passed = True
                    break
                j += 1
            while j < n and not far[j]:  # the episode lasts until the robot leaves
                j += 1
            out.append({"door": d.name, "cls": "26" if d.width <= 27.5 * INCH else "wide", "side": side,
                        "passed": passed, "t": float(t[i])})
            i = j + 1
    return out


def measures_of(r: WorldRun, dark: float) -> dict:
    sc = layout(r.seed, dark)
    dt = float(r.t[1] - r.t[0]) if len(r.t) > 1 else 0.05
    c, what = nearest(r.seed, dark, r.x, r.y)
    speed = np.r_[0.0, np.hypot(np.diff(r.x), np.diff(r.y)) / dt]
    follow = (speed > 0.02) & (c < FOLLOW)
    m: dict = {"contacts": int(r.contacts), "contact_s": float((c < CONTACT_GAP).sum() * dt),
               "stalled_s": float(np.sum(r.stalled) * dt) if r.stalled is not None else None,
               "locked": bool(locked(r.t, r.x, r.y)), "min_clearance_in": float(c.min() / INCH),
               "following_frac": float(follow.mean())}
    for ki, kind in enumerate(KINDS):
        sel = c[follow & (what == ki)]
        m[f"{kind}_n"] = int(len(sel))
        m[f"{kind}_median_in"] = float(np.median(sel) / INCH) if len(sel) else None
    conv = c[follow & ((what == KINDS.index("corner")) | (what == KINDS.index("post")))]
    m["convex_n"] = int(len(conv))
    m["convex_median_in"] = float(np.median(conv) / INCH) if len(conv) else None
    m.update(contact_classes(sc, r))
    for cls in CLASSES:
        for side in SIDES:
            m[f"door_{cls}_{side}_reached"] = 0
            m[f"door_{cls}_{side}_passed"] = 0
    for ep in door_episodes(sc, r.t, r.x, r.y, r.heading):
        m[f"door_{ep['cls']}_{ep['side']}_reached"] += 1
        m[f"door_{ep['cls']}_{ep['side']}_passed"] += int(ep["passed"])
    return m


def clean(m) -> bool:
    return m["contacts"] == 0 and not m["locked"]


_QUOTE = ("Thus, we can follow walls without having to make any planarity assumptions and without explicitly "
          "fitting the data to a model over time. This is especially useful for the irregular walls formed by the "
          "piles of terminals, repair carts, bicycles, and bookcases typically found in academic institutions.")

for _name, _title, _desc in (
        ("generated", "Generated office layouts, light materials: contact-free and never locked",
         "world/generate.py layouts (rooms, 3-5 ft corridors with L/T junctions, 26-36 in doors, desks, chairs, "
         "bookcases, bins, cartons, posts), light materials; success: no contact and no 60 s without progress."),
        ("generated-dark", "Generated office layouts, half the items dark: contact-free and never locked",
         "as `generated` with each item (and some walls) dark with probability 0.5.")):
    register(Experiment(
        name=_name, title=_title, circuit=CIRCUIT, scenario=None,
        measure=lambda r, _d=DARK[_name]: measures_of(r, _d), success=clean, main_measure="contact_s",
        worse="higher",
        paper=Paper(trials=None, successes=None, claim="follows walls, corridors and furniture without hitting them",
                    source="TR 1151 §5.2, figure 5-10", quote=_QUOTE),
        seconds=DURATION, description=_desc, trial=_trial,
        units={"contact_s": "s", "stalled_s": "s", "min_clearance_in": "in", "wall_median_in": "in",
               "corner_median_in": "in", "post_median_in": "in", "convex_median_in": "in"}))


# ------------------------------------------------------------------------------ summary
def summary(rows: list[dict]) -> dict:
    """The figures docs/navigation.md tables: over trial rows (`measures` each)."""
    ms = [r["measures"] for r in rows]
    n = len(ms)
    out: dict = {"runs": n,
                 "contact_free": sum(m["contacts"] == 0 for m in ms),
                 "never_locked": sum(not m["locked"] for m in ms),
                 "contacts": sum(m["contacts"] for m in ms),
                 "contact_s_mean": float(np.mean([m["contact_s"] for m in ms])) if n else None,
                 "contact_s_max": float(max((m["contact_s"] for m in ms), default=0.0)),
                 "stalled_s_mean": float(np.mean([m["stalled_s"] or 0 for m in ms])) if n else None}
    for k in CONTACT_CLASSES + ("backing",):
        out[f"contacts_{k}"] = sum(m.get(f"contacts_{k}", 0) for m in ms)
    # runs whose every contact is with something the rings cannot see (hidden) or barely (legs)
    out["contact_free_but_unseen"] = sum(
        m["contacts"] == 0 or m.get("contacts_hidden", 0) + m.get("contacts_legs", 0) == m["contacts"] for m in ms)
    for kind in KINDS + ("convex",):
        vals = [m[f"{kind}_median_in"] for m in ms if m.get(f"{kind}_median_in") is not None]
        out[f"{kind}_median_in"] = float(np.median(vals)) if vals else None
        out[f"{kind}_runs"] = len(vals)
    for cls in CLASSES:
        for side in SIDES:
            out[f"door_{cls}_{side}"] = (sum(m[f"door_{cls}_{side}_passed"] for m in ms),
                                         sum(m[f"door_{cls}_{side}_reached"] for m in ms))
    return out


def format_summary(s: dict) -> str:
    n = s["runs"]
    pct = (lambda a, b: f"{a}/{b} ({100 * a / b:.0f}%)" if b else "0/0")
    lines = [f"runs {n}: contact-free {pct(s['contact_free'], n)}, never locked 60 s {pct(s['never_locked'], n)}; "
             f"contacts {s['contacts']}, contact s/run mean {s['contact_s_mean']:.1f} max {s['contact_s_max']:.1f}; "
             f"stalled s/run {s['stalled_s_mean']:.1f}",
             "clearance while following, median of run medians (runs): " + ", ".join(
                 f"{k} {s[f'{k}_median_in']:.1f} in ({s[f'{k}_runs']})" if s[f"{k}_median_in"] is not None
                 else f"{k} -" for k in KINDS + ("convex",))]
    lines.append("contacts by class: " + ", ".join(f"{k} {s[f'contacts_{k}']}" for k in CONTACT_CLASSES)
                 + f"; while backing {s['contacts_backing']}; runs contact-free but for unseen solids "
                 f"{pct(s['contact_free_but_unseen'], n)}")
    for cls in CLASSES:
        lines.append(f"doors {cls}: " + ", ".join(f"{side} {pct(*s[f'door_{cls}_{side}'])}" for side in SIDES))
    return "\n".join(lines)
