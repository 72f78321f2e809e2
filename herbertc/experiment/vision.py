"""The vision experiments of TR 1151 §4.4 on circuits/vision.hb (the Seek and Lock levels).

* `visual-centring` (figure 4-19): a can on a desk somewhere ahead; success when the
  robot has brought the can's centre into the arm's 3" x 12" grab zone and stopped.
* `phantom`, `phantom-bench` (§4.3-4.4, figures 4-16, 4-17): the clutter scenes with
  their can taken away, the robot started from a pose drawn from the seed.  Every
  candidate the LOVPs report is a phantom; a trial fails when one is "grasped": held in
  the grab window (ALIGN's slice, APPROACH's near/far thresholds) for two scans with the
  base stopped -- the moment TUCK lets the arm go.  Pursuits begun and dropped are
  counted (the oversized printer, the fragmented legs: "as the robot tries to approach
  ... the image of this object will grow in size").

Both run chapter 4's robot: vision.hb with the navigation levels switched off.
Definitions and figures: docs/creature.md.
"""
from __future__ import annotations

import csv
import dataclasses
import io
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .registry import Experiment, Paper, register
from .trial import WorldRun, world_run

INCH = 0.0254
VISION_COMPONENT = 400          # Generator stream id: [seed, VISION_COMPONENT] places the trial's objects
CIRCUIT = "circuits/vision.hb"
GRAB_HALF_WIDTH = 1.5 * INCH    # "the arm's 3" by 12" grab zone"
CAN_X = (34 * INCH, 60 * INCH)  # the can's distance ahead (the desk spans 30"-66")
CAN_BEARING = math.radians(25)  # "within 30 degrees of the robot's direction of travel"
# Chapter 4's robot: vision.hb with navigation's levels switched off ("the default
# behavior for the robot's base is to stay exactly where it is", §4.3)
NAVIGATION_LEVELS = ("Stall", "Avoid", "Thigmo")


def chapter4(variant):
    """The variant with the navigation levels switched off as well."""
    return dataclasses.replace(variant, disable_level=tuple(sorted(set(variant.disable_level) | set(NAVIGATION_LEVELS))))


@dataclass
class SeekRun:
    """A world run with where the trial put its can (None: no can)."""

    run: WorldRun
    can: tuple[float, float] | None
    report: np.ndarray      # per tick: can_seen, can_x, can_y, can_disparity

    @property
    def csv_text(self) -> str:
        return self.run.csv_text


def _report(text: str) -> np.ndarray:
    rows = list(csv.reader(io.StringIO(text)))
    head = rows[0]
    idx = [head.index(c) for c in ("can_seen", "can_x", "can_y", "can_disparity")]
    return np.array([[int(r[i]) for i in idx] for r in rows[1:]], dtype=int)


def _place_can(sc, seed: int):
    """The centring trial's can: a distance and a bearing drawn from the seed."""
    rng = np.random.default_rng([seed, VISION_COMPONENT])
    x = float(rng.uniform(*CAN_X))
    y = x * math.tan(float(rng.uniform(-CAN_BEARING, CAN_BEARING)))
    can = dataclasses.replace(sc.cans[0], at=(x, y))
    return dataclasses.replace(sc, cans=[can], _static=None)


def _no_can_start(sc, seed: int):
    """A phantom trial: no can, the robot 0-24" further back, +-12" aside, +-15 deg."""
    from herbertc.world.scenario import Pose
    rng = np.random.default_rng([seed, VISION_COMPONENT])
    back = float(rng.uniform(0, 24 * INCH))
    side = float(rng.uniform(-12 * INCH, 12 * INCH))
    hd = float(rng.uniform(-math.radians(15), math.radians(15)))
    return dataclasses.replace(sc, cans=[], _static=None, start=Pose(sc.start.x - back, sc.start.y + side, hd))


def centring_trial(exp: Experiment, seed: int, variant, backend: str) -> SeekRun:
    placed: list = []

    def prepare(sc, s):
        sc = _place_can(sc, s)
        placed.append(sc.cans[0].at)
        return sc
    r = world_run(exp, seed, chapter4(variant), backend, prepare=prepare)
    return SeekRun(r, placed[0], _report(r.csv_text))


def phantom_trial(exp: Experiment, seed: int, variant, backend: str) -> SeekRun:
    r = world_run(exp, seed, chapter4(variant), backend, prepare=_no_can_start)
    return SeekRun(r, None, _report(r.csv_text))


def arm_frame(x: float, y: float, heading_rad: float, px: float, py: float) -> tuple[float, float]:
    """A world point in the arm frame: u forward of the body's front edge, w to the left."""
    from herbertc.world.workspace import world_to_arm
    return world_to_arm((x, y, heading_rad), (px, py))


def can_path(r: SeekRun) -> tuple[np.ndarray, np.ndarray]:
    """The can's apparent path in the arm's moving frame (figure 4-19's lines), inches."""
    assert r.can is not None
    w = r.run
    uw = np.array([arm_frame(x, y, math.radians(h), *r.can) for x, y, h in zip(w.x, w.y, w.heading)])
    return uw[:, 0] / INCH, uw[:, 1] / INCH


def _settled_s(w: WorldRun) -> float:
    """Time of the base's last motion (s)."""
    moved = np.r_[False, (np.hypot(np.diff(w.x), np.diff(w.y)) > 1e-5) | (np.abs(np.diff(w.heading)) > 1e-3)]
    return float(w.t[np.nonzero(moved)[0][-1]]) if moved.any() else 0.0


def _pulses(drivers: list) -> int:
    """ALIGN's rotation pulses: runs of ticks on which an align agent drove rotate."""
    on = [str(d).startswith("align") for d in drivers]
    return sum(1 for k, v in enumerate(on) if v and (k == 0 or not on[k - 1]))


def centring_measures(r: SeekRun) -> dict:
    from herbertc.world.arm import ArmGeometry
    u, w = can_path(r)
    u0, u1 = (v / INCH for v in ArmGeometry().ws_u)
    fu, fw = float(u[-1]), float(w[-1])
    return {"u_in": fu, "w_in": fw, "start_u_in": float(u[0]), "start_w_in": float(w[0]),
            "in_zone": bool(u0 <= fu <= u1 and abs(fw) <= GRAB_HALF_WIDTH / INCH),
            "settled_s": _settled_s(r.run), "still_at_end": _settled_s(r.run) < float(r.run.t[-1]) - 2.0,
            "align_pulses": _pulses(r.run.drivers_r)}


@lru_cache(maxsize=1)
def _calibration():
    from herbertc.world.striper_calibration import calibrate
    return calibrate()


def in_window(seen: int, x: int, y: int, disparity: int) -> bool:
    """The report puts the candidate where the arm would be let go on it: in ALIGN's slice
    and between its pixel's far and near thresholds."""
    cal = _calibration()
    if not seen or not cal.ws_left <= x <= cal.ws_right:
        return False
    c = min(range(len(cal.agent_columns())), key=lambda k: abs(cal.agent_columns()[k] - x))
    col = cal.agent_columns()[c]
    near, far = int(cal.near[y, col]) or 255, int(cal.far[y, col])
    return far <= disparity <= near


def phantom_measures(r: SeekRun) -> dict:
    """pursuits: ALIGN/APPROACH episodes; sighted_s: time a candidate was reported;
    grasped: a phantom held in the grab window over two successive scans with the base
    still (the arm would be released on it); dropped: pursuits that ended without that."""
    w, rep = r.run, r.report
    drive = [str(a).startswith(("align", "approach")) or str(b).startswith(("align", "approach"))
             for a, b in zip(w.drivers_r, w.drivers_t)]
    pursuits = sum(1 for k, v in enumerate(drive) if v and (k == 0 or not drive[k - 1]))
    # one sample per scan: where the report changes
    change = np.r_[True, np.any(np.diff(rep, axis=0) != 0, axis=1)]
    scans = [(k, tuple(int(v) for v in rep[k])) for k in np.nonzero(change)[0]]
    held = 0
    grasped = False
    for (k, s), (k2, s2) in zip(scans, scans[1:]):
        if in_window(*s) and in_window(*s2) and not any(drive[k:k2]):
            held += 1
            grasped = True
    dt = float(w.t[1] - w.t[0]) if len(w.t) > 1 else 0.0
    return {"pursuits": pursuits, "grasped": grasped, "held_scans": held,
            "dropped": max(0, pursuits - (1 if grasped else 0)),
            "sighted_s": float(np.sum(rep[:, 0] > 0) * dt)}


_CENTRING_QUOTE = ("Overall, the robot has a 70% success rate. Many of the errors are due to over-rotation of the "
                   "base (e.g. trace \"G\").")

register(Experiment(
    name="visual-centring", title="Visual centring of a can in the grab zone (figure 4-19)",
    circuit=CIRCUIT, scenario="centring.toml", seconds=40.0,
    measure=centring_measures, success=lambda m: bool(m["in_zone"]) and bool(m["still_at_end"]),
    main_measure="in_zone", worse="lower",
    paper=Paper(trials=10, successes=7, claim="the can's centre ends inside the arm's 3\" x 12\" grab zone",
                source="TR 1151 §4.4, figure 4-19", quote=_CENTRING_QUOTE),
    description="a can on a 29\" desk 34\"-60\" ahead within 25 deg of the heading (drawn from the seed); "
                "Seek and Lock run for 40 s; success: the can's centre in the grab zone (|w| <= 1.5\", u within "
                "the workspace's 12.5\") with the base still for the last 2 s.",
    trial=centring_trial, units={"u_in": "in", "w_in": "in", "start_u_in": "in", "start_w_in": "in",
                                 "settled_s": "s"}))

_PHANTOM_QUOTE = ("Imagine that the robot erroneously latches on to some oversized object such as a printer. As the "
                  "robot tries to approach to the correct grasping distance, the image of this object will grow in "
                  "size. Long before the robot actually reaches the object, its visual width will exceed the "
                  "specified limit and the robot will lose interest in it.")
_PHANTOM_UNITS = {"sighted_s": "s"}

for _name, _scene, _what in (("phantom", "clutter.toml", "a printer on a stand, a bench's legs half hidden behind "
                              "it, a carton (figures 4-16 third panel, 4-17 top)"),
                             ("phantom-bench", "bench.toml", "a squat box, a tall carton and a printer on a glossy "
                              "bench (figure 4-16)")):
    register(Experiment(
        name=_name, title=f"Phantom cans dropped on approach: {_scene}",
        circuit=CIRCUIT, scenario=_scene, seconds=40.0,
        measure=phantom_measures, success=lambda m: not m["grasped"], main_measure="grasped", worse="higher",
        paper=Paper(trials=None, successes=None, claim="phantoms are pursued, then dropped as they grow",
                    source="TR 1151 §4.3, §4.4 (figures 4-16, 4-17)", quote=_PHANTOM_QUOTE),
        description=f"{_what}, the can taken away; the robot starts 0-24\" further back, +-12\" aside, "
                    "+-15 deg (from the seed); success: no phantom held in the grab window for two scans with the "
                    "base still.",
        trial=phantom_trial, units=_PHANTOM_UNITS))


# ------------------------------------------------------------------------------ figure
def plot_creature(store: str, out: str, base_seeds: tuple[int, ...] = ()) -> None:
    """docs/creature.md's composite: figure 4-19 (each centring trial's can path in the
    arm's moving frame, its end marked, the grab zone drawn) beside the phantom trials'
    pursuits begun and phantoms grasped.  Reads the store (and its trajectory CSVs)."""
    import json
    import sqlite3

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from herbertc.world.arm import ArmGeometry
    from herbertc.world.scenario import load_scenario
    from .registry import scenarios_dir

    con = sqlite3.connect(store)
    rows = con.execute("select experiment, base_seed, seed, success, measures, files from trials "
                       "order by experiment, base_seed, trial").fetchall()
    if base_seeds:
        rows = [r for r in rows if r[1] in base_seeds]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 5.2), gridspec_kw={"width_ratios": [1.4, 1]})
    u0, u1 = (v / INCH for v in ArmGeometry().ws_u)
    hw = GRAB_HALF_WIDTH / INCH
    ax.add_patch(plt.Rectangle((-hw, u0), 2 * hw, u1 - u0, fill=False, lw=2, color="black", label="grab zone"))
    base = load_scenario(scenarios_dir() / "centring.toml")
    from .trial import WorldRun
    for exp, _bs, seed, ok, m, files in rows:
        if exp != "visual-centring":
            continue
        path = json.loads(files).get("trajectory")
        if not path:
            continue
        a = np.genfromtxt(path, delimiter=",", names=True, usecols=(0, 1, 2, 3))
        can = _place_can(base, seed).cans[0].at
        w = WorldRun(seed, a["time_s"], a["x_m"], a["y_m"], a["heading_deg"], 0, [], [], [], "")
        u, wl = can_path(SeekRun(w, can, np.zeros((0, 4))))
        colour = "tab:green" if ok else "tab:red"
        ax.plot(-wl, u, color=colour, lw=0.8, alpha=0.7)
        ax.plot(-wl[-1], u[-1], "o", mfc="none", color=colour, ms=7)
    ax.set_xlabel("to the right of the arm's plane (in)")
    ax.set_ylabel("beyond the body's front edge (in)")
    ax.set_title("visual-centring: the can's apparent path (figure 4-19)\ngreen: centred, red: not", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlim(-30, 30)
    ax.set_ylim(0, 56)
    ax.legend(loc="upper right", fontsize=8)
    names = [n for n in ("phantom", "phantom-bench") if any(r[0] == n for r in rows)]
    pursued = [sum(json.loads(r[4])["pursuits"] > 0 for r in rows if r[0] == n) for n in names]
    grasped = [sum(bool(json.loads(r[4])["grasped"]) for r in rows if r[0] == n) for n in names]
    trials = [sum(1 for r in rows if r[0] == n) for n in names]
    x = np.arange(len(names))
    bx.bar(x - 0.2, trials, 0.2, label="trials", color="0.8")
    bx.bar(x, pursued, 0.2, label="a phantom pursued", color="tab:orange")
    bx.bar(x + 0.2, grasped, 0.2, label="a phantom grasped", color="tab:red")
    bx.set_xticks(x, names)
    bx.set_title("phantoms: pursued, then dropped", fontsize=9)
    bx.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
