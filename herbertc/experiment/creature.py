"""The whole creature's experiments (TR 1151 chapters 4-5) on circuits/herbert.hb in the
office (world/scenarios/office.toml).

* `collect`: the full loop -- wander, see a can, align and approach, grope, grasp, turn
  round, travel home by the compass through doors, deposit.  Measures: cans delivered
  home (released in the home zone after being picked up outside it), per simulated
  hour; time per phase; how far the run got when it delivered nothing (its failure
  kind).
* `homing` (figures 5-12, 5-13): the office with its cans taken away, the robot started
  in one of the rooms heading away from home; LOST closes the hand at the first door
  approached from the wrong side, TAIL turns the robot round, and ORIENT/BALK bring it
  south through the doors.  Success: the home zone reached.

Definitions and figures: docs/creature.md.
"""
from __future__ import annotations

import csv
import dataclasses
import io
import math
from dataclasses import dataclass

import numpy as np

from .registry import Experiment, Paper, register
from .trial import WorldRun, world_run

FOOT = 0.3048
CIRCUIT = "circuits/herbert.hb"
SCENARIO = "office.toml"
# office.toml's rooms (x0, y0, x1, y1 in ft, inside the walls' centre lines).  Home is
# room A: "It has arrived at 'home' when it can no longer go any further south" (figure
# 5-12) -- past door-a, the east-west door onto room A's open floor, LIMBO halts it
# wherever that is, so the home zone is the room, not a point.
ROOM_RECTS = {"room A": (0.0, 0.0, 20.0, 10.0), "lab W": (0.0, 10.0, 20.0, 30.0),
              "lab E": (20.0, 0.0, 40.0, 20.0), "room B": (20.0, 20.0, 40.0, 30.0)}
ROOM_NAMES = tuple(ROOM_RECTS)
HOME_ROOM = "room A"
PHASES = ("search", "align", "grope", "travel", "deposit")
FAILURES = ("delivered", "never_sighted", "never_groped", "never_grasped", "carried_not_home", "released_away")
SEEK = ("align", "approach", "stare")
PARKED = ("tuck", "sight")  # the arm's winners that hold it parked
HOMING_COMPONENT = 500   # Generator stream id: [seed, HOMING_COMPONENT] jitters the homing start
COLLECT_COMPONENT = 501  # [seed, COLLECT_COMPONENT] draws the collect start
START_ROOMS = ("room A", "lab W")


@dataclass
class CreatureRun:
    """A world run of the whole robot with its per-tick body columns."""

    run: WorldRun
    home: tuple[float, float, float, float]  # the home zone, x0, y0, x1, y1 in metres
    cols: dict[str, list[str]]

    def at_home(self, x: float, y: float) -> bool:
        x0, y0, x1, y1 = self.home
        return x0 <= x <= x1 and y0 <= y <= y1

    @property
    def csv_text(self) -> str:
        return self.run.csv_text


def _columns(text: str, names: tuple[str, ...]) -> dict[str, list[str]]:
    rows = csv.reader(io.StringIO(text))
    head = next(rows)
    idx = [head.index(n) for n in names]
    out: dict[str, list[str]] = {n: [] for n in names}
    for r in rows:
        for n, i in zip(names, idx):
            out[n].append(r[i])
    return out


_COLS = ("holding", "driver_arm", "driver_rotate", "driver_translate", "tip_x_m", "tip_y_m", "can_seen")


HOME_ZONE = tuple(v * FOOT for v in ROOM_RECTS[HOME_ROOM])


def _pack(r: WorldRun, sc) -> CreatureRun:
    return CreatureRun(r, HOME_ZONE, _columns(r.csv_text, _COLS))


def collect_start(sc, seed: int):
    """The trial's start pose: anywhere on free floor in room A (home, where "the cycle
    repeats and the robot ventures forth once again") or lab W, facing anywhere -- so no
    trial starts where the circuit was watched while it was written.  The disc keeps 6"
    clear of every solid, as generated layouts' starts do."""
    from herbertc.world.scenario import ROBOT_HEIGHT, ROBOT_RADIUS, Pose
    from herbertc.world.solids import INCH, signed_distance
    rng = np.random.default_rng([seed, COLLECT_COMPONENT])
    solids = [s for s in sc.static_solids() if s.z_bottom < ROBOT_HEIGHT]
    rooms = [ROOM_RECTS[n] for n in START_ROOMS]
    for _ in range(5000):
        x0, y0, x1, y1 = rooms[int(rng.integers(len(rooms)))]
        p = (float(rng.uniform(x0, x1)) * FOOT, float(rng.uniform(y0, y1)) * FOOT)
        if all(signed_distance(p, s) >= ROBOT_RADIUS + 6 * INCH for s in solids):
            return Pose(p[0], p[1], math.radians(float(rng.uniform(0.0, 360.0))))
    raise RuntimeError(f"{sc.name}: no free floor for a start in {START_ROOMS}")


def collect_trial(exp: Experiment, seed: int, variant, backend: str) -> CreatureRun:
    homes: list = []

    def prepare(sc, s):
        sc = dataclasses.replace(sc, _static=None, start=collect_start(sc, s))
        homes.append(sc)
        return sc
    r = world_run(exp, seed, variant, backend, prepare=prepare)
    return _pack(r, homes[0])


def _phase(holding: str, arm: str, rot: str, tr: str) -> str:
    """What the robot is doing on one tick.  The arm is "out" when neither TUCK nor SIGHT
    (the interlocks that keep it parked) is the arm's winner."""
    carrying = holding != "-"
    arm_out = arm not in PARKED
    if carrying:
        return "deposit" if arm_out else "travel"
    if arm_out:
        return "grope"
    if rot.startswith(SEEK) or tr.startswith(SEEK):
        return "align"
    return "search"


def collect_measures(r: CreatureRun) -> dict:
    c, w = r.cols, r.run
    n = len(c["holding"])
    dt = float(w.t[1] - w.t[0]) if n > 1 else 0.0
    hours = float(w.t[-1] - w.t[0] + dt) / 3600.0 if n else 0.0
    def at_home(k: int) -> bool:  # where the can is: between the fingers
        return r.at_home(float(c["tip_x_m"][k]), float(c["tip_y_m"][k]))
    grasps = delivered = released_away = 0
    picked_home = False
    for k in range(1, n):
        was, now = c["holding"][k - 1], c["holding"][k]
        if was == "-" and now != "-":
            grasps += 1
            picked_home = at_home(k)
        elif was != "-" and now == "-":
            if at_home(k) and not picked_home:
                delivered += 1
            else:
                released_away += 1
    phases = [_phase(c["holding"][k], c["driver_arm"][k], c["driver_rotate"][k], c["driver_translate"][k])
              for k in range(n)]
    out: dict = {"delivered": delivered, "per_hour": delivered / hours if hours else 0.0, "grasps": grasps,
                 "released_away": released_away}
    for p in PHASES:
        out[f"{p}_s"] = phases.count(p) * dt
    sighted = any(v == "1" for v in c["can_seen"])
    if delivered:
        kind = "delivered"
    elif not sighted:
        kind = "never_sighted"
    elif "grope" not in phases and not grasps:
        kind = "never_groped"
    elif not grasps:
        kind = "never_grasped"
    elif c["holding"][-1] != "-":
        kind = "carried_not_home"
    else:
        kind = "released_away"
    out["failure"] = FAILURES.index(kind)  # measures are numbers; FAILURES names them
    return out


_COLLECT_QUOTE = ("The task of our robot is to simply collect cans and bring them back to some central location. "
                  "As long as the robot consistently arrives at home, we are not concerned with how efficiently it "
                  "does this.")

register(Experiment(
    name="collect", title="The full loop: cans collected in the office and delivered home",
    circuit=CIRCUIT, scenario=SCENARIO, seconds=600.0,
    measure=collect_measures, success=lambda m: (m["delivered"] or 0) >= 1, main_measure="delivered", worse="lower",
    paper=Paper(trials=None, successes=None, claim="the robot collects cans and brings them home",
                source="TR 1151 §5.3", quote=_COLLECT_QUOTE),
    description="herbert.hb (41 behaviours and navigation's additions) in office.toml for 10 simulated minutes, "
                "from a start drawn on free floor in room A or lab W, facing anywhere; "
                "a can is delivered when released in the home room (room A, south of the east-west home door) "
                "after being picked up outside it; success: at least one delivered.  Phases per tick: carrying with the arm "
                "tucked = travel, carrying with the arm out = deposit, the arm out = grope, Seek driving the "
                "base = align, else search (TUCK or SIGHT winning the arm: parked).  failure: index into "
                + ", ".join(FAILURES) + ".",
    trial=collect_trial,
    units={**{f"{p}_s": "s" for p in PHASES}, "per_hour": "1/h"}))


# ------------------------------------------------------------------------------ homing
# Where each homing trial starts (room, x ft, y ft, heading deg CCW from east), heading
# away from home (north) as on an outbound leg, on free floor; the trial's index picks
# the room.  Room B lies behind an east-west door oriented like the home door: §5.3
# predicts the robot leaves it south through that door and stops in lab E, "a different
# final door which happened to be oriented in the same way as the home door".
ROOMS = (("lab W", 12.0, 14.0, 90.0), ("lab E", 24.0, 8.0, 90.0), ("room B", 25.0, 24.0, 90.0),
         ("room A", 14.0, 5.0, 90.0))


def homing_trial(exp: Experiment, seed: int, variant, backend: str, index: int) -> CreatureRun:
    from herbertc.world.scenario import Pose
    room = ROOMS[max(index, 0) % len(ROOMS)]
    rng = np.random.default_rng([seed, HOMING_COMPONENT])
    homes: list = []

    def prepare(sc, s):
        x = room[1] * FOOT + float(rng.uniform(-1, 1)) * FOOT
        y = room[2] * FOOT + float(rng.uniform(-1, 1)) * FOOT
        hd = math.radians(room[3] + float(rng.uniform(-20, 20)))
        sc = dataclasses.replace(sc, cans=[], _static=None, start=Pose(x, y, hd))
        homes.append(sc)
        return sc
    r = world_run(exp, seed, variant, backend, prepare=prepare)
    out = _pack(r, homes[0])
    return out


def homing_measures(r: CreatureRun) -> dict:
    """reached: the robot's centre entered the home room (and, for a start there, it is
    there at the end); start_room/end_room: indices into ROOM_NAMES."""
    w = r.run
    inside = np.array([r.at_home(float(x), float(y)) for x, y in zip(w.x, w.y)])
    start, end = _room_index(float(w.x[0]), float(w.y[0])), _room_index(float(w.x[-1]), float(w.y[-1]))
    if ROOM_NAMES[start] == HOME_ROOM:
        reached = np.nonzero(inside)[0][-1:] if inside[-1] else np.array([], dtype=int)
    else:
        reached = np.nonzero(inside)[0][:1]
    return {"reached": bool(len(reached)), "time_s": float(w.t[reached[0]]) if len(reached) else None,
            "start_room": start, "end_room": end, "end_y_ft": float(w.y[-1] / FOOT)}


def _room_index(x: float, y: float) -> int:
    """Index into ROOM_NAMES of the room a point (metres) is in; -1 outside them all."""
    xf, yf = x / FOOT, y / FOOT
    for k, (x0, y0, x1, y1) in enumerate(ROOM_RECTS.values()):
        if x0 <= xf <= x1 and y0 <= yf <= y1:
            return k
    return -1


_HOMING_QUOTE = ("In our navigation scheme, the robot always turns south to get home (left). It has arrived at "
                 "\"home\" when it can no longer go any further south.")

register(Experiment(
    name="homing", title="Homing by the compass through doors (figures 5-12, 5-13)",
    circuit=CIRCUIT, scenario=SCENARIO, seconds=300.0,
    measure=homing_measures, success=lambda m: bool(m["reached"]), main_measure="reached", worse="lower",
    paper=Paper(trials=None, successes=None, claim="always travelling south, the robot reaches home",
                source="TR 1151 §5.3, figures 5-12, 5-13", quote=_HOMING_QUOTE),
    description="office.toml with its cans taken away; trial i starts in "
                + ", ".join(f"{k}: {r[0]}" for k, r in enumerate(ROOMS))
                + " (i mod 4), heading north +-20 deg, +-1 ft (from the seed); 5 simulated minutes; success: "
                  "the home room (room A) entered; start_room, end_room: indices into "
                + ", ".join(ROOM_NAMES) + ".",
    trial=homing_trial, indexed=True, units={"time_s": "s", "end_y_ft": "ft"}))
