"""Pictures: the striper image with the LOVP verdict (figures 4-11, 4-16) and the hand's
crossed-IR detection regions (figure 3-5)."""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .hand_sensors import HandGeometry, ir_region  # noqa: E402
from .lovp import ROW_STRETCH, CanReport, find_cans  # noqa: E402
from .solids import INCH, Solid  # noqa: E402
from .striper import N_COLS, N_ROWS, Pose, sweep  # noqa: E402


def shade(disparity: np.ndarray) -> np.ndarray:
    """Figure 4-6 shading: white = no return, darker = larger disparity (nearer)."""
    img = np.ones(disparity.shape, dtype=float)
    nz = disparity > 0
    img[nz] = 0.85 - 0.7 * disparity[nz].astype(float) / 255.0
    return img


def draw_report(ax: plt.Axes, disparity: np.ndarray, report: CanReport) -> None:
    ax.imshow(shade(disparity), cmap="gray", vmin=0, vmax=1, interpolation="nearest",
              extent=(0, N_COLS, N_ROWS * ROW_STRETCH, 0), aspect="equal")
    for c in report.rejected:  # arch-like mark over the candidate's bottom (figure 4-16)
        y = (c.bottom_row + 1) * ROW_STRETCH + 2
        xs = [c.left_end, c.left_end, c.right_end, c.right_end]
        ys = [y + 4, y, y, y + 4]
        ax.plot(xs, ys, color="black", lw=1.5)
    if report.best is not None:  # solid bar under the chosen can
        c = report.best
        y = (c.bottom_row + 1) * ROW_STRETCH + 3
        ax.plot([c.left_end, c.right_end], [y, y], color="black", lw=4, solid_capstyle="butt")
        ax.plot([c.left_end, c.right_end], [y, y], color="red", lw=1.5, solid_capstyle="butt")
    ax.set_xlim(0, N_COLS)
    ax.set_ylim(N_ROWS * ROW_STRETCH + 12, 0)
    _legend(ax)
    ax.set_xlabel("scan line (column)")
    ax.set_ylabel(f"laser deflection (row x{ROW_STRETCH})")
    seen = report.sensors()
    ax.set_title(f"can.seen={seen['can.seen']} x={seen['can.x']} y={seen['can.y']} "
                 f"disparity={seen['can.disparity']}   ({len(report.rejected)} rejected)", fontsize=9)


def _legend(ax: plt.Axes) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    ax.legend(handles=[
        Patch(fc="white", ec="0.5", label="no return"),
        Patch(fc=str(0.85 - 0.7 * 40 / 255), ec="0.5", label="return (darker = nearer)"),
        Line2D([], [], color="black", lw=1.5, label="rejected candidate (arch)"),
        Line2D([], [], color="red", lw=1.5, label="chosen can (bar)"),
    ], loc="lower right", fontsize=7, framealpha=0.9)


def render_striper_image(solids: Sequence[Solid], pose: Pose, out_png: str | Path, seed: int = 0) -> CanReport:
    """One sweep from `pose`, the LOVP chain, and a PNG like figures 4-11/4-16."""
    disparity = sweep(solids, pose, seed=seed)
    report = find_cans(disparity)
    fig, ax = plt.subplots(figsize=(7.5, 8.4), dpi=100)
    draw_report(ax, disparity, report)
    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
    return report


def plot_hand_regions(out_png: str | Path, heights: tuple[float, float] = (0.5 * INCH, 2.0 * INCH),
                      hand: HandGeometry | None = None) -> None:
    """Figure 3-5: can-centre positions that light each crossed IR, at two hand heights
    above the table, with the 1.5" grab zone.  Lateral is +left; the left sensor is
    mounted on the left and looks right."""
    hand = hand or HandGeometry()
    fwd = np.arange(-1.0, 7.01, 0.125) * INCH
    lat = np.arange(-4.5, 4.51, 0.125) * INCH
    fig, axes = plt.subplots(1, len(heights), figsize=(4.2 * len(heights), 4.4), dpi=110, sharey=True)
    for ax, h in zip(np.atleast_1d(axes), heights):
        left, right = ir_region(hand, h, fwd, lat)
        ext = (lat[0] / INCH, lat[-1] / INCH, fwd[0] / INCH, fwd[-1] / INCH)
        # rows of the masks are lateral; show lateral across, forward up
        ax.imshow(np.where(left.T, 1.0, np.nan), origin="lower", extent=ext, cmap="Blues", vmin=0, vmax=1.6,
                  alpha=0.7, aspect="equal")
        ax.imshow(np.where(right.T, 1.0, np.nan), origin="lower", extent=ext, cmap="Oranges", vmin=0,
                  vmax=1.6, alpha=0.6, aspect="equal")
        ax.add_patch(plt.Rectangle((-0.75, -hand.finger_depth / 2 / INCH), 1.5, hand.finger_depth / INCH,
                                   fill=False, lw=2, ec="black"))
        ax.axvline(0, color="gray", lw=0.8, ls="--")
        ax.set_xlim(ext[1], ext[0])  # left on the left when looking forward
        ax.set_title(f'hand {h / INCH:.1f}" above table\nblue: left IR, orange: right IR', fontsize=9)
        ax.set_xlabel('lateral offset of can centre (in, + = left)')
    np.atleast_1d(axes)[0].set_ylabel('forward of hand centre (in)')
    fig.tight_layout()
    fig.savefig(out_png)
    plt.close(fig)
