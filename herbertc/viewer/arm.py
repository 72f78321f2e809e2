"""The arm's side view of a world run for the page (figure 3-2's plane): the workspace,
the body's front, the cross-sections of the solids the hand's slab cuts at the robot's
pose (tables, books, walls), the hand (its fingertip path and finger opening), the can
nearest the arm's plane and the can held.

Everything comes from the trajectory's body columns (world.body.COLUMNS) and the
scenario, so `herbertc view` of the CSV files draws it as `simulate --html` does.  The
arm's links are drawn from the hand point by the arm's own inverse kinematics
(elbow-up, as the arm runs); per tick only the hand point and the pose-dependent
cross-sections are stored, run-length encoded like every wire.
"""
from __future__ import annotations

import json
import math

from herbertc.world.arm import ArmGeometry
from herbertc.world.gripper import Gripper
from herbertc.world.hand_sensors import HandGeometry
from herbertc.world.solids import INCH
from herbertc.world.workspace import CAN_HEIGHT, slab_extent, world_to_arm

from .trace import Table, rle

SIDE_COLUMNS = ("tip_x_m", "tip_y_m", "tip_z_m", "hand_sep_in", "holding", "near_can", "near_u_m", "near_w_m")
CAN_DIAMETER = 2.6 * INCH
NEAR = 0.3  # m: a can farther than this from the arm's plane is not drawn


def _mm(v: float) -> float:
    return round(v, 3)


def side_view(scenario, traj: Table) -> dict | None:
    """The side view's data, or None when the run has no arm (no body columns)."""
    col = traj.columns
    if any(c not in col for c in SIDE_COLUMNS):
        return None
    g, hg = ArmGeometry(), HandGeometry()
    half = Gripper().max_separation / 2 + hg.finger_thickness
    solids = [s for s in scenario.static_solids() if s.kind != "can" and s.z_top > 0]
    hand, sections, cans = [], [], []
    cache: dict[tuple, str] = {}
    for k in range(traj.ticks):
        pose = (float(col["x_m"][k]), float(col["y_m"][k]), math.radians(float(col["heading_deg"][k])))
        u, _ = world_to_arm(pose, (float(col["tip_x_m"][k]), float(col["tip_y_m"][k])))
        hand.append(f"{_mm(u)},{_mm(float(col['tip_z_m'][k]))}")
        key = (round(pose[0], 3), round(pose[1], 3), round(pose[2], 4))
        if key not in cache:
            boxes = []
            for s in solids:
                ext = slab_extent(pose, s, half)
                if ext is not None:
                    boxes.append([_mm(ext[0]), _mm(ext[1]), _mm(s.z_bottom), _mm(s.z_top)])
            cache[key] = json.dumps(boxes, separators=(",", ":"))
        sections.append(cache[key])
        name, w = col["near_can"][k], float(col["near_w_m"][k])
        cans.append("" if name == "-" or abs(w) > NEAR else f"{name},{_mm(float(col['near_u_m'][k]))},{_mm(w)}")
    wu, wz = g.ws_u, g.ws_z
    return {"workspace": [_mm(wu[0]), _mm(wu[1]), _mm(wz[0]), _mm(wz[1])], "shoulder": [_mm(v) for v in g.shoulder],
            "l1": g.l1, "l2": g.l2, "wrist_to_hand": list(g.wrist_to_hand), "home": [_mm(v) for v in g.home],
            "finger": [hg.finger_depth, hg.finger_length, hg.palm_height], "can": [CAN_DIAMETER, CAN_HEIGHT],
            "hand": rle(hand), "sections": rle(sections), "near": rle(cans),
            "sep": rle(col["hand_sep_in"]), "holding": rle(col["holding"])}
