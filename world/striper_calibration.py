"""Calibrating the Seek level's space tables the way TR 1151 calibrated Herbert (§4.3).

  "We merely take a laser image of a plane at the near and far boundaries of the
   workspace and then use the raw disparity values generated as the thresholds for
   the comparison."

So: a tall matte plane square to the robot's heading at the workspace's near boundary,
one sweep, and the raw disparity of every pixel; the same at the far boundary.  APPROACH
(figure 4-13) has one agent per pixel of the can-ness map in its response region
(figure 4-14), each comparing the can's raw disparity with its own pixel's two numbers.

ALIGN's regions come from "several images of a vertical post placed in the appropriate
region" (§4.3): here a can standing at the grab zone's left and right edges (3" wide,
centred on the arm's plane, at the workspace's middle depth) on a desk, imaged through
the LOVP chain; the scan lines it is reported at bound the slice ALIGN ignores.

`write_table` renders the result as a `.hb` file of constants that circuits/vision.hb
imports (`herbertc striper --calibrate -o circuits/devices/striper-calibration.hb`); the test
recalibrates and compares with the committed file.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .arm import ArmGeometry
from .lovp import find_cans
from .scenario import CAN_RADIUS
from .solids import CAN_ALUMINIUM, INCH, Material, Solid
from .striper import N_COLS, N_ROWS, Striper, StriperGeometry
from .workspace import BODY_RADIUS, CAN_HEIGHT

PLANE_MATERIAL = Material(0.6)      # matte card of a painted can's albedo
POST_TABLE_HEIGHT = 29.0 * INCH     # a desk (office.toml's desk-a)
GRAB_HALF_WIDTH = 1.5 * INCH        # figure 4-19: "the arm's 3" by 12" grab zone"
APPROACH_BINS = 8                   # agents per row of APPROACH's region (8 x 32 = 256, E0108's limit)
APPROACH_WIDEN = 2.0                # APPROACH's region / ALIGN's slice, in scan lines (figure 4-14)


@dataclass(frozen=True)
class Calibration:
    """What the Seek level's space tables are built from (all raw sensor numbers)."""

    near_m: float               # workspace near / far boundary, from the robot's centre
    far_m: float
    near: np.ndarray            # (32, 256) raw disparity of the plane at the near boundary
    far: np.ndarray             # (32, 256) ... at the far boundary
    ws_left: int                # can.x of a can at the grab zone's left edge
    ws_right: int               # ... right edge
    x0: int                     # APPROACH region: first scan line
    bin_width: int              # scan lines per agent

    def agent_columns(self) -> list[int]:
        """The scan line each APPROACH agent's thresholds are read at (its bin's centre)."""
        return [min(N_COLS - 1, self.x0 + b * self.bin_width + self.bin_width // 2) for b in range(APPROACH_BINS)]

    def thresholds(self, img: np.ndarray, none: int) -> list[int]:
        """Row-major (row j, bin i -> j * APPROACH_BINS + i) thresholds of one plane image.
        Where the plane gave no return the threshold is `none`, chosen so the agent never
        fires that way: the near plane is out of the camera's view in the top rows (a can
        seen there is beyond it: NEAR 255, never retreat), the far plane in the bottom rows
        (a can seen there is nearer: FAR 0, never advance)."""
        cols = self.agent_columns()
        return [int(img[j, c]) or none for j in range(N_ROWS) for c in cols]


def _plane(dist: float) -> Solid:
    """A tall plane square to the heading, `dist` forward of the robot's centre."""
    d, t, h = dist, 0.02, 3.0
    fp = ((d, -h), (d + t, -h), (d + t, h), (d, h))
    return Solid("calibration-plane", "wall", 0.0, 2.0, PLANE_MATERIAL, footprint=fp)


def _post(u: float, w: float) -> list[Solid]:
    """A can on a desk at (u, w) of the arm frame; the desk's edge 6" nearer."""
    x = BODY_RADIUS + u
    top = POST_TABLE_HEIGHT
    near_edge = x - 6.0 * INCH
    desk = ((near_edge, -0.5), (near_edge + 0.6, -0.5), (near_edge + 0.6, 0.5), (near_edge, 0.5))
    return [Solid("desk", "table-top", top - 1.0 * INCH, top, Material(0.6, top_glossy=True), footprint=desk),
            Solid("post", "can", top, top + CAN_HEIGHT, CAN_ALUMINIUM, center=(x, w), radius=CAN_RADIUS)]


def calibrate(geometry: StriperGeometry | None = None, arm: ArmGeometry | None = None, seed: int = 0) -> Calibration:
    g = geometry or StriperGeometry()
    a = arm or ArmGeometry()
    u0, u1 = a.ws_u
    near_m, far_m = BODY_RADIUS + u0, BODY_RADIUS + u1
    pose = (0.0, 0.0, 0.0)
    sweep = Striper(g, np.random.default_rng([seed, 0])).sweep
    near = sweep([_plane(near_m)], pose)
    far = sweep([_plane(far_m)], pose)
    cols = []
    for w in (GRAB_HALF_WIDTH, -GRAB_HALF_WIDTH):     # left edge (w > 0 is left) first
        rep = find_cans(Striper(g, np.random.default_rng([seed, 1])).sweep(_post(a.ws_center_u, w), pose))
        if not rep.seen:
            raise RuntimeError("calibration post not found by the LOVP chain")  # a model change broke calibration
        cols.append(rep.x)
    ws_left, ws_right = cols
    half = (ws_right - ws_left + 1) * APPROACH_WIDEN / 2
    centre = (ws_left + ws_right) / 2
    bin_width = max(1, math.ceil(2 * half / APPROACH_BINS))
    x0 = max(0, int(round(centre - bin_width * APPROACH_BINS / 2)))
    return Calibration(near_m, far_m, near, far, ws_left, ws_right, x0, bin_width)


def _table(name: str, values: list[int], per_line: int, comment: str) -> str:
    lines = [f"# {comment}", f"const {name} : u8 = ["]
    for k in range(0, len(values), per_line):
        row = ", ".join(f"{v:3d}" for v in values[k:k + per_line])
        lines.append(f"  {row},  # row {k // per_line}")
    lines[-1] = lines[-1].replace(",  # row", "   # row")
    lines.append("]")
    return "\n".join(lines)


def write_table(cal: Calibration) -> str:
    """The constants circuits/vision.hb imports, as `.hb` text."""
    cols = cal.agent_columns()
    head = f"""\
# The Seek level's calibration (TR 1151 §4.3), generated -- do not edit; regenerate with
#   herbertc striper --calibrate -o circuits/devices/striper-calibration.hb
# (world/striper_calibration.py).  Raw striper numbers, as the seed keeps them.
circuit vision_calibration

# ALIGN's slice (figure 4-14): the scan lines a can at the grab zone's left and right
# edges (+-1.5" of the arm's plane, {ArmGeometry().ws_center_u / INCH:.0f}" beyond the body, on a desk) is reported at.
const WS_LEFT : u8 = {cal.ws_left}
const WS_RIGHT : u8 = {cal.ws_right}

# APPROACH's region: {APPROACH_BINS} agents a row, {cal.bin_width} scan lines each, from scan line
# {cal.x0}; thresholds read at scan lines {", ".join(map(str, cols))}.
const APPROACH_X0 : u8 = {cal.x0}
const APPROACH_BIN : u8 = {cal.bin_width}
"""
    near = _table("NEAR", cal.thresholds(cal.near, 255), APPROACH_BINS,
                  f"raw disparity of a plane at the near boundary, {cal.near_m / INCH:.2f}\" from the robot's centre")
    far = _table("FAR", cal.thresholds(cal.far, 0), APPROACH_BINS,
                 f"raw disparity of a plane at the far boundary, {cal.far_m / INCH:.2f}\" from the robot's centre")
    return head + "\n" + near + "\n\n" + far + "\n"


