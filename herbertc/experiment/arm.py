"""The arm experiments of TR 1151 §3.7 on circuits/swivel.hb (the arm's four levels, the
hand's two and Swivel): `swivel` (centring a can offset from the arm's plane) and
`grope` (finding and retrieving a can in the three environments of figures 3-14..3-16).

Each trial's world is one of the arm scenarios with the can placed from the trial's seed
(`default_rng([seed, PLACEMENT])`): TR 1151 gives each environment's layout, not the
exact place of the can, so the can is varied within the workspace (docs/arm.md gives
the ranges).  The measures come from the run's per-tick body columns.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from herbertc.world.arm import ArmGeometry
from herbertc.world.hand_sensors import position_predicates
from herbertc.world.solids import INCH
from herbertc.world.workspace import BODY_RADIUS

from . import registry, trial
from .registry import Experiment, Paper, Variant, register

CIRCUIT = "circuits/swivel.hb"
PLACEMENT = 310  # the can-placement stream: default_rng([seed, PLACEMENT])
SECONDS = 120.0  # grope: TR 1151's "a complete run takes approximately 2 minutes"
SWIVEL_SECONDS = 90.0  # swivel: as measured in the first pass (docs/arm.md gives the grasp times)
SWIVEL_OFFSETS_IN = (-1.5, -0.5, 0.5, 1.5)  # "left and right offsets of 0.5" and 1.5""
ENVIRONMENTS = ("arm-nominal.toml", "arm-edge.toml", "arm-barrier.toml")  # figures 3-14, 3-15 (edge), 3-16
# grope: the can centre's range beyond the body's front edge (in): on the table top, inside
# the workspace (13.75-26.25"), clear of the table's near edge and (barrier) of the book
CAN_RANGE_IN = {"arm-nominal.toml": (17.0, 24.5), "arm-edge.toml": (19.0, 24.5), "arm-barrier.toml": (20.5, 25.0)}
# grope-placed: within 0.5" of where each scenario file stands its can (20", 22", 25")
PLACED_RANGE_IN = {"arm-nominal.toml": (19.5, 20.5), "arm-edge.toml": (21.5, 22.5), "arm-barrier.toml": (24.5, 25.5)}


# ------------------------------------------------------------------------------ placement
def can_place(env: str, seed: int, offset_in: float | None,
              ranges: dict[str, tuple[float, float]] = CAN_RANGE_IN) -> tuple[float, float]:
    """(u, w) of the can's centre in inches: u beyond the body's front edge, w to the left
    of the arm's plane.  Swivel (offset given): the workspace centre +-0.5" in u.  Grope:
    anywhere on the table top in reach of the workspace, w within +-0.5" (the grab zone)."""
    rng = np.random.default_rng([seed, PLACEMENT])
    if offset_in is not None:
        return 20.0 + rng.uniform(-0.5, 0.5), offset_in
    lo, hi = ranges[env]
    return rng.uniform(lo, hi), rng.uniform(-0.5, 0.5)


def placed_scenario(env: str, seed: int, offset_in: float | None = None,
                    ranges: dict[str, tuple[float, float]] = CAN_RANGE_IN):
    """The environment's scenario, loaded with `seed`, its can moved to `can_place`."""
    from herbertc.world.scenario import load_scenario
    sc = load_scenario(registry.scenarios_dir() / env, seed)
    u, w = can_place(env, seed, offset_in, ranges)
    x = sc.start.x + (u * INCH + BODY_RADIUS) * math.cos(sc.start.heading) - w * INCH * math.sin(sc.start.heading)
    y = sc.start.y + (u * INCH + BODY_RADIUS) * math.sin(sc.start.heading) + w * INCH * math.cos(sc.start.heading)
    sc.cans = [dataclasses.replace(c, at=(x, y)) for c in sc.cans[:1]]
    sc._static = None  # the solids are rebuilt with the can where it now stands
    return sc


# ------------------------------------------------------------------------------ world variants
# -P names that switch the hand model instead of the circuit (HandWorld's fields): what
# this project added to the model, each switchable back to the earlier model (docs/arm.md)
def _flag(text: str) -> bool:
    if text not in ("0", "1"):
        raise ValueError("takes 0 or 1")
    return text == "1"


def _noise(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ValueError("takes a number (the threshold's standard deviation, 0 for none)") from None
    if not 0.0 <= v <= 0.2:
        raise ValueError("takes 0 to 0.2 (a fraction of the IR cone)")
    return v


WORLD_PARAMS = {"world.palm_rocks_wrist": _flag,  # 0: a load on the palm is felt by no sensor
                "world.ir_noise": _noise}         # 0: the hand IRs are noiseless
# The experiments' hand model.  The IR noise stays off: on --seed 100 (the tuning seeds)
# the noiseless model retrieved more cans than ir_noise 0.03 (docs/arm.md).
WORLD_DEFAULTS = {"world.palm_rocks_wrist": "1", "world.ir_noise": "0"}


def hand_options(params: tuple[tuple[str, str], ...]) -> dict[str, object]:
    """HandWorld fields: the experiments' defaults, overridden by the variant's world -P
    values (checked by the runner)."""
    given = dict(WORLD_DEFAULTS) | {k: v for k, v in params if k in WORLD_PARAMS}
    return {k.removeprefix("world."): WORLD_PARAMS[k](v) for k, v in given.items()}


def default_world(p: dict[str, str]) -> dict[str, str]:
    """A variant's -P without the world values that equal the defaults (the same runs)."""
    return {k: v for k, v in p.items() if WORLD_DEFAULTS.get(k) != v}


# ------------------------------------------------------------------------------ a trial's run
@dataclass
class ArmRun:
    """A trial's run: the per-tick columns the measures need, and where the can ended."""

    env: str
    offset_in: float | None
    t: np.ndarray
    u: np.ndarray        # fingertip centre, metres beyond the body's front edge
    z: np.ndarray        # fingertip height, metres
    holding: np.ndarray  # bool per tick: the can is grasped
    heading: np.ndarray  # degrees
    twist: np.ndarray    # bool per tick: TWIST drives the base's rotation
    driver_arm: list
    can_upright: bool
    csv_text: str


def run_arm(exp: Experiment, seed: int, variant: Variant, backend: str, index: int) -> ArmRun:
    """One trial: the environment and offset from the index (swivel: offsets in turn;
    grope: environments in turn), the can's place from the seed."""
    from herbertc.runtime.cosim import run
    k = index if index >= 0 else seed
    if exp.name == "swivel":
        env, offset = "arm-nominal.toml", SWIVEL_OFFSETS_IN[k % len(SWIVEL_OFFSETS_IN)]
    else:
        env, offset = ENVIRONMENTS[k % len(ENVIRONMENTS)], None
    path = str(registry.circuit_path(exp))
    params = exp.circuit_params(variant.params)
    c = trial.compile_circuit(path, params)
    disabled = frozenset(trial.expand_kill(c, variant.kill) | set(variant.disable_level))
    ctl = trial._controller(path, params, disabled, backend)
    ranges = PLACED_RANGE_IN if exp.name == "grope-placed" else CAN_RANGE_IN
    r = run(placed_scenario(env, seed, offset, ranges), ctl,
            duration=variant.seconds if variant.seconds is not None else exp.seconds, progress=False,
            hand_options=hand_options(variant.params))
    return arm_run_of(r, env, offset)


def arm_run_of(r, env: str, offset_in: float | None) -> ArmRun:
    """The ArmRun of a cosim Result (the body columns of world/body.py)."""
    col = {n: i for i, n in enumerate(r.columns)}
    rows = r.rows
    a = np.array([[row[col[k]] for k in ("time_s", "x_m", "y_m", "heading_deg", "tip_x_m", "tip_y_m", "tip_z_m")]
                  for row in rows], dtype=float)
    t, x, y, hd, tx, ty, tz = a.T
    h = np.radians(hd)
    u = (tx - x) * np.cos(h) + (ty - y) * np.sin(h) - BODY_RADIUS
    rot = col.get("driver_rotate")
    return ArmRun(env, offset_in, t, u, tz, np.array([row[col["holding"]] != "-" for row in rows]), hd,
                  np.array([rot is not None and row[rot] == "twist" for row in rows]),
                  [row[col["driver_arm"]] for row in rows], bool(r.cans[0].upright) if r.cans else False,
                  r.csv_text())


# ------------------------------------------------------------------------------ measures
def in_yard(u: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Figure 3-11's IN-YARD, per tick (the arm has been parked)."""
    g = ArmGeometry()
    return np.array([position_predicates(g, (float(a), float(b)))["in_yard"] for a, b in zip(u, z)], dtype=bool)


def rising(x: np.ndarray) -> int:
    return int(np.count_nonzero(x[1:] & ~x[:-1]) + (1 if len(x) and x[0] else 0))


def arm_measures(r: ArmRun) -> dict:
    """grasped: the can was held at some tick; parked_s: the first time the hand is in
    the yard holding it (None: never); held_end: holding it when the run ends; knocked:
    the can ends lying down; turns: TWIST's turns; heading_deg: the base's net turn."""
    parked = r.holding & in_yard(r.u, r.z)
    k = int(np.argmax(parked)) if parked.any() else None
    first_hold = int(np.argmax(r.holding)) if r.holding.any() else None
    return {"env": ENVIRONMENTS.index(r.env) if r.env in ENVIRONMENTS else -1,
            "offset_in": r.offset_in,
            "grasped": bool(r.holding.any()),
            "grasp_s": None if first_hold is None else float(r.t[first_hold]),
            "parked_s": None if k is None else float(r.t[k]),
            "held_end": bool(r.holding[-1]),
            "knocked": not r.can_upright,
            "turns": rising(r.twist),
            "heading_deg": float(((r.heading[-1] - r.heading[0] + 180.0) % 360.0) - 180.0)}


def reliable_grasp(m) -> bool:
    """Swivel's success: "the robot eventually achieved a reliable grasp on the can" --
    held when the run ends (carried home, not dropped)."""
    return bool(m["held_end"])


def retrieved(m) -> bool:
    """Grope's success: the can grasped and the arm parked with it."""
    return m["parked_s"] is not None


# ------------------------------------------------------------------------------ entries
_UNITS = {"grasp_s": "s", "parked_s": "s", "offset_in": "in", "heading_deg": "deg"}

def _entry(name: str, title: str, paper: Paper, success, main_measure: str, worse: str, description: str,
           seconds: float = SECONDS) -> None:
    register(Experiment(name=name, title=title, circuit=CIRCUIT, scenario=None, measure=arm_measures,
                        success=success, main_measure=main_measure, worse=worse, seconds=seconds, trial=run_arm,
                        indexed=True, paper=paper, description=description, units=_UNITS,
                        world_params=WORLD_PARAMS))


_GROPE_PAPER = Paper(trials=30, successes=27, claim="the can grasped and brought home", source="TR 1151 §3.7",
                     quote="On 30 consecutive trials, evenly distributed between the three environments shown in "
                           "this section, the hand achieved a 90% overall success rate.")

_entry("swivel", "Swivel centring of a can offset from the arm's plane (§3.7)",
       Paper(trials=40, successes=36, claim="a reliable grasp on the can", source="TR 1151 §3.7",
             quote="In a series of 40 consecutive trials the robot achieved a 90% overall success rate. "
                   "A trial was considered successful if the robot eventually achieved a reliable grasp "
                   "on the can."),
       reliable_grasp, "turns", "higher",
       "arm-nominal.toml, the can at the workspace centre (+-0.5\" in depth) offset -1.5, -0.5, +0.5, "
       "+1.5 in from the arm's plane (trial i: offset i mod 4); success: the can held when the run "
       "ends (90 s).  Also: TWIST's turns per trial (TR 1151: a second turn on 25% of the successes), "
       "knocked-over cans.", seconds=SWIVEL_SECONDS)

_entry("grope", "Groping for a can in the three environments (§3.7, figures 3-14..3-16)", _GROPE_PAPER,
       retrieved, "parked_s", "higher",
       "trial i in environment i mod 3: arm-nominal (figure 3-14), arm-edge (the hand just misses "
       "the table's edge), arm-barrier (figure 3-16, the can behind a book); the can anywhere on the "
       "table within the workspace, within the grab zone of the arm's plane.  Success: the hand "
       "parked in the yard holding the can within 120 s; parked_s is the time that took "
       "(TR 1151: a complete run takes approximately 2 minutes).")

_entry("grope-placed", "Groping, the can where each environment's scenario file stands it (+-0.5\")", _GROPE_PAPER,
       retrieved, "parked_s", "higher",
       "as grope, but the can within 0.5\" (depth and side) of the scenario file's place: 20\" "
       "(nominal), 22\" (edge), 25\" (barrier) beyond the body.  TR 1151 does not say where its "
       "cans stood; grope's wider placement finds where the circuit fails (docs/arm.md).")
