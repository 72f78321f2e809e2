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
HOME_RADIUS = 4 * FOOT   # the home zone: within 4 ft of the scenario's home pose (the south wall of room A)
PHASES = ("search", "align", "grope", "travel", "deposit")
FAILURES = ("delivered", "never_sighted", "never_groped", "never_grasped", "carried_not_home", "released_away")
SEEK = ("align", "approach", "stare")
PARKED = ("tuck", "sight")  # the arm's winners that hold it parked
HOMING_COMPONENT = 500   # Generator stream id: [seed, HOMING_COMPONENT] jitters the homing start


@dataclass
class CreatureRun:
    """A world run of the whole robot with its per-tick body columns."""

    run: WorldRun
    home: tuple[float, float]
    cols: dict[str, list[str]]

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


def _pack(r: WorldRun, sc) -> CreatureRun:
    return CreatureRun(r, (sc.home.x, sc.home.y), _columns(r.csv_text, _COLS))


def collect_trial(exp: Experiment, seed: int, variant, backend: str) -> CreatureRun:
    homes: list = []

    def prepare(sc, s):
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
    hx, hy = r.home

    def at_home(k: int) -> bool:
        return math.hypot(float(c["tip_x_m"][k]) - hx, float(c["tip_y_m"][k]) - hy) <= HOME_RADIUS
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
    description="herbert.hb (41 behaviours and navigation's additions) in office.toml for 10 simulated minutes; "
                "a can is delivered when released within 4 ft of the home pose (room A's south wall) after being "
                "picked up outside it; success: at least one delivered.  Phases per tick: carrying with the arm "
                "tucked = travel, carrying with the arm out = deposit, the arm out = grope, Seek driving the "
                "base = align, else search (TUCK or SIGHT winning the arm: parked).  failure: index into "
                + ", ".join(FAILURES) + ".",
    trial=collect_trial,
    units={**{f"{p}_s": "s" for p in PHASES}, "per_hour": "1/h"}))


# ------------------------------------------------------------------------------ homing
# Where each homing trial starts (room, x ft, y ft, heading deg CCW from east), heading
# away from home (north) as on an outbound leg; the trial's index picks the room.
ROOMS = (("corridor", 22.0, 13.0, 90.0), ("room B", 20.0, 23.0, 90.0), ("room C", 28.0, 6.0, 90.0),
         ("room A", 12.0, 5.0, 90.0))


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
    w = r.run
    hx, hy = r.home
    d = np.hypot(w.x - hx, w.y - hy)
    reached = np.nonzero(d <= HOME_RADIUS)[0]
    return {"reached": bool(len(reached)), "time_s": float(w.t[reached[0]]) if len(reached) else None,
            "closest_ft": float(d.min() / FOOT), "start_room": _room_index(float(w.x[0]), float(w.y[0])),
            "end_y_ft": float(w.y[-1] / FOOT)}


def _room_index(x: float, y: float) -> int:
    """Index into ROOMS of the room a point is in (office.toml's walls)."""
    xf, yf = x / FOOT, y / FOOT
    if 10 <= yf <= 16:
        return 0
    if yf > 16:
        return 1
    return 2 if xf > 18 else 3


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
                  "within 4 ft of the home pose.",
    trial=homing_trial, indexed=True, units={"time_s": "s", "closest_ft": "ft", "end_y_ft": "ft"}))
