"""Measure the LOVP can criteria (aspect ratio, top width) on the model's own cans.

TR 1151's LOVP 5 keeps the candidate whose true aspect ratio is closest to 2.7 (§4.2);
that is a property of TR 1151's camera and image.  This script measures what the
model's striper makes of a real can across the distances and heights of §4.4 (floor,
a 29" desk, a 34" bench; 1.5 .. 6 ft ahead; straight ahead and off to either side) so
that world/lovp.py's window and target are measured rather than guessed.

    python bench/can_criteria.py            # the table quoted in docs/arm-and-striper.md
"""
from __future__ import annotations

import math
import statistics
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from herbertc.world.lovp import find_cans  # noqa: E402
from herbertc.world.solids import CAN_ALUMINIUM, INCH, Material, Solid  # noqa: E402
from herbertc.world.striper import StriperGeometry, sweep  # noqa: E402

CAN_R, CAN_H = 1.3 * INCH, 4.83 * INCH
HEIGHTS = {"floor": 0.0, 'desk 29"': 29 * INCH, 'bench 34"': 34 * INCH}
DISTANCES_IN = (18, 24, 30, 36, 42, 48, 54, 60, 66, 72)   # can centre, ahead of the robot centre
LATERAL_IN = (-10.0, 0.0, 10.0)
SEEDS = (0, 1, 2)


def scene(d: float, y: float, z: float) -> list[Solid]:
    out = [Solid("can", "can", z, z + CAN_H, CAN_ALUMINIUM, center=(d, y), radius=CAN_R)]
    if z > 0:
        top = ((0.2, -1.2), (2.6, -1.2), (2.6, 1.2), (0.2, 1.2))
        out.append(Solid("top", "table-top", z - 0.02, z, Material(0.6, True), footprint=top))
    return out


def can_column(d: float, y: float) -> float:
    g = StriperGeometry()
    az = math.atan2(y - g.camera[1], d - g.camera[0])
    return (g.fov_h / 2 - az) / g.fov_h * 256


def measure() -> dict[tuple[str, int], list[tuple[float, int]]]:
    """(height, distance) -> [(aspect, width)] of the candidate covering the can."""
    out: dict[tuple[str, int], list[tuple[float, int]]] = {}
    for hname, z in HEIGHTS.items():
        for d_in in DISTANCES_IN:
            got = []
            for y_in in LATERAL_IN:
                for seed in SEEDS:
                    d, y = d_in * INCH, y_in * INCH
                    rep = find_cans(sweep(scene(d, y, z), (0.0, 0.0, 0.0), seed=seed))
                    col = can_column(d, y)
                    for c in ([rep.best] if rep.best else []) + list(rep.rejected):
                        if c.left_end - 2 <= col <= c.right_end + 2:
                            got.append((c.aspect, c.width))
                            break
            out[(hname, d_in)] = got
    return out


def main() -> None:
    m = measure()
    n = len(LATERAL_IN) * len(SEEDS)
    print(f"| height | distance | found | aspect min / median / max | top width px min / max |")
    print("|---|---|---|---|---|")
    every = []
    for (h, d), got in m.items():
        if not got:
            print(f"| {h} | {d}\" | 0/{n} | - | - |")
            continue
        a = [g[0] for g in got]
        w = [g[1] for g in got]
        every += a
        print(f"| {h} | {d}\" | {len(got)}/{n} | {min(a):.2f} / {statistics.median(a):.2f} / {max(a):.2f} "
              f"| {min(w)} / {max(w)} |")
    print(f"all found cans: aspect {min(every):.2f} .. {max(every):.2f}, median {statistics.median(every):.2f}, "
          f"5th-95th percentile {np.percentile(every, 5):.2f} .. {np.percentile(every, 95):.2f}")


if __name__ == "__main__":
    main()
