"""The chain of line-oriented vision processors that finds cans (§4.2, figures 4-8..4-11).

Each LOVP only ever sees the two most recent lines (rows) of the image, so every stage
here uses a row and the row above it, scrolled top to bottom -- the order the sweep
delivers them.  We vectorise within a row (and whole-image where a stage is purely
local) but keep the row-to-row chaining explicit.

  LOVP 1  binarise (any true depth reading -> 1); delete runs narrower than 6 px
          (streaks, spikes); mark left / right / top / bottom edges by comparing each
          pixel with the one to its left and the one above (figure 4-9).
  LOVP 2  can tops: an upper-left corner (left + top), a series of top edge fragments,
          ended by a right edge, shorter than 40 px (a can 15" away); objects are
          separate unless 4-connected (figure 4-10).  The fragments may step by one
          row: the tilted laser plane cuts a round rim unevenly.
  LOVP 3  sides: from each end of a top, chains of left (right) edges that are more or
          less straight -- from one row to the next the edge may dent in by at most 4 px
          or bump out by at most 4 px.
  LOVP 4  side ends: two sides that terminate at the same height (to within one row:
          the plane cuts the round base unevenly too) are a can; record the
          centre of its bottom, its aspect ratio (length, stretched x8 to true angular
          proportion, over width) and the mean disparity at the two terminations.
  LOVP 5  keep the candidate whose aspect ratio is closest to the target and report it
          (TR 1151's 2.7; the model's cans measure less, see below).

The report is the striper's sensor record (integers): can.seen 0/1, can.x 0..255 (scan
line of the bottom centre), can.y 0..31 (row of the bottom), can.disparity 1..255
(0 when not seen).  Updated once per sweep (32/30 s).

Not in TR 1151, each for a measured reason (docs/arm-and-striper.md has the figures):
  * the target aspect is CAN_ASPECT = 1.7, the median the model's own cans measure
    across §4.4's distances and heights (`python bench/can_criteria.py`: 0.5 .. 2.7,
    5th-95th percentile 0.74 .. 2.40).  TR 1151's 2.7 (SEED_CAN_ASPECT, still a
    `find_cans` argument) belongs to its camera; with it, any shape between ~2 and 3.2
    outranked a real can of this model.
  * a candidate must have an aspect ratio within [ASPECT_MIN, ASPECT_MAX].  TR 1151
    never reports a lone table leg as a can; without a window any lone co-terminating
    shape would be reported.
  * a side "terminates" only where the object ends (no pixel below its last one); a side
    chain that breaks off because the outline steps outwards by more than a bump is
    not an end.  Without this a slanted box's staircase outline yields can-sized steps
    (the bench scene's squat box, 12" nearer: chosen at 11 of 21 headings).
  * candidates cut by the image's left or right border are dropped: their width, so
    their aspect, is unknown (the bench scene at -10 deg chose such a fragment).
Rejected candidates (inside or outside the window) are kept for display.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

MIN_FEATURE = 6       # px: "eliminate any features narrower than 6 pixels"
MAX_TOP = 40          # px: "length of a proposed top be less than 40 pixels"
MAX_DENT = 4          # px
MAX_BUMP = 4          # px
TOP_WANDER = 1        # rows a top's fragments may step from the corner's row
END_TOLERANCE = 1     # rows by which "the same height" of the two side ends may differ
ROW_STRETCH = 8       # figure 4-6: rows are 8x coarser than columns
SEED_CAN_ASPECT = 2.7  # §4.2, TR 1151's camera
CAN_ASPECT = 1.7       # the model's cans, measured (bench/can_criteria.py)
ASPECT_MIN = 0.4      # a can one deflection tall at arm's length on the floor
ASPECT_MAX = 3.2      # cans measure 0.5..2.4 in this geometry; near legs and bottles 3.4..6

CAN_DEVICES = ("can.seen", "can.x", "can.y", "can.disparity")


@dataclass(frozen=True)
class Edges:
    binary: np.ndarray
    left: np.ndarray
    right: np.ndarray
    top: np.ndarray
    bottom: np.ndarray


@dataclass(frozen=True)
class Candidate:
    top_row: int
    top_left: int        # column of the upper-left corner
    top_right: int       # column of the right-edge pixel that ends the top (exclusive)
    bottom_row: int
    left_end: int        # column of the left side at its termination
    right_end: int       # column of the right side's edge pixel at its termination (exclusive)
    disparity: int
    aspect: float

    @property
    def width(self) -> int:
        return self.top_right - self.top_left

    @property
    def x(self) -> int:
        return int((self.left_end + self.right_end - 1) // 2)


@dataclass(frozen=True)
class CanReport:
    seen: int
    x: int
    y: int
    disparity: int
    best: Candidate | None = None
    rejected: tuple[Candidate, ...] = field(default_factory=tuple)
    edges: Edges | None = None

    def sensors(self) -> dict[str, int]:
        return {"can.seen": self.seen, "can.x": self.x, "can.y": self.y, "can.disparity": self.disparity}


def binarise(disparity: np.ndarray) -> np.ndarray:
    return disparity > 0


def remove_narrow(binary: np.ndarray, min_width: int = MIN_FEATURE) -> np.ndarray:
    """Zero every horizontal run of ones shorter than `min_width` (vectorised)."""
    rows, cols = binary.shape
    pad = np.zeros((rows, cols + 2), dtype=np.int8)
    pad[:, 1:-1] = binary
    d = np.diff(pad, axis=1)
    r0, c0 = np.nonzero(d == 1)      # run starts (sorted row-major, matching ends)
    r1, c1 = np.nonzero(d == -1)
    keep = (c1 - c0) >= min_width
    out = np.zeros_like(binary, dtype=bool)
    cover = np.zeros((rows, cols + 1), dtype=np.int32)
    np.add.at(cover, (r0[keep], c0[keep]), 1)
    np.add.at(cover, (r1[keep], c1[keep]), -1)
    out[:] = np.cumsum(cover, axis=1)[:, :cols] > 0
    return out


def classify_edges(binary: np.ndarray) -> Edges:
    """Figure 4-9: compare each pixel with its left and upper neighbours."""
    b = binary.astype(bool)
    left_n = np.zeros_like(b)
    left_n[:, 1:] = b[:, :-1]
    up_n = np.zeros_like(b)
    up_n[1:, :] = b[:-1, :]
    return Edges(b, b & ~left_n, ~b & left_n, b & ~up_n, ~b & up_n)


@dataclass(frozen=True)
class Top:
    row: int        # row of the upper-left corner
    j0: int         # its column
    end_row: int    # row of the right-edge pixel that ends the top
    j1: int         # its column (exclusive end of the top)
    min_row: int    # highest row the top touches

    @property
    def width(self) -> int:
        return self.j1 - self.j0


def find_tops(e: Edges, max_len: int = MAX_TOP, wander: int = TOP_WANDER) -> list[Top]:
    """Figure 4-10: from each upper-left corner (left + top edge), follow the chain of top
    edge fragments to the right until a right edge ends it.  The fragments may step up or
    down a row (a round can's rim is cut unevenly by the tilted laser plane: the plane
    clears the rim's near centre but not its sides), but may not wander more than
    `wander` rows from the corner.  Tops must be shorter than `max_len`."""
    rows, cols = e.binary.shape
    out: list[Top] = []
    corners = np.argwhere(e.left & e.top)
    for i, j0 in corners:
        r, j, lo = int(i), int(j0), int(i)
        found = False
        while j + 1 < cols and j + 1 - j0 < max_len:
            nj = j + 1
            if e.top[r, nj]:
                j = nj
            elif e.right[r, nj] and not (r + 1 < rows and e.top[r + 1, nj] and r + 1 - i <= wander):
                found = True
                break
            elif r - 1 >= 0 and i - (r - 1) <= wander and e.top[r - 1, nj] and e.binary[r, nj]:
                r, j = r - 1, nj
            elif r + 1 < rows and (r + 1) - i <= wander and e.top[r + 1, nj] and not e.binary[r, nj]:
                r, j = r + 1, nj
            else:
                break
            lo = min(lo, r)
        if found:
            out.append(Top(int(i), int(j0), r, j + 1, lo))
    return out


def follow_side(edge: np.ndarray, row: int, col: int, inward: int,
                dent: int = MAX_DENT, bump: int = MAX_BUMP) -> tuple[int, int]:
    """Follow a chain of edge pixels down from (row, col).  `inward` is +1 for a left side
    (the object lies to the right), -1 for a right side.  Returns (last row, its column)."""
    rows, cols = edge.shape
    r, c = row, col
    while r + 1 < rows:
        lo = c - bump if inward > 0 else c - dent
        hi = c + dent if inward > 0 else c + bump
        lo, hi = max(0, lo), min(cols - 1, hi)
        js = np.nonzero(edge[r + 1, lo:hi + 1])[0]
        if len(js) == 0:
            break
        c = int(lo + js[np.argmin(np.abs(js + lo - c))])
        r += 1
    return r, c


def _ends(b: np.ndarray, row: int, col: int) -> bool:
    """A side terminates at (row, col) when the object ends there: nothing below it."""
    return row + 1 >= b.shape[0] or not b[row + 1, col]


def find_cans(disparity: np.ndarray, aspect_target: float = CAN_ASPECT,
              aspect_window: tuple[float, float] = (ASPECT_MIN, ASPECT_MAX)) -> CanReport:
    """Run the whole chain on one sweep's disparity image (32 x 256)."""
    b = remove_narrow(binarise(disparity))
    e = classify_edges(b)
    cands: list[Candidate] = []
    for t in find_tops(e):
        lr, lc = follow_side(e.left, t.row, t.j0, inward=+1)
        rr, rc = follow_side(e.right, t.end_row, t.j1, inward=-1)
        if abs(lr - rr) > END_TOLERANCE or rc <= lc:
            continue  # the sides do not terminate at the same height: not a can
        if not (_ends(b, lr, lc) and _ends(b, rr, rc - 1)):
            continue  # a side broke off where the object goes on below: a step, not an end
        if t.j0 == 0 or t.j1 >= b.shape[1] or lc == 0 or rc >= b.shape[1]:
            continue  # cut by the image's left or right border: its true width is unknown
        bottom = max(lr, rr)
        aspect = (bottom - t.min_row + 1) * ROW_STRETCH / t.width
        disp = int(round((int(disparity[lr, lc]) + int(disparity[rr, rc - 1])) / 2))
        cands.append(Candidate(t.min_row, t.j0, t.j1, bottom, lc, rc, disp, aspect))
    admissible = [c for c in cands if aspect_window[0] <= c.aspect <= aspect_window[1]]
    if not admissible:
        return CanReport(0, 0, 0, 0, None, tuple(cands), e)
    best = min(admissible, key=lambda c: (abs(c.aspect - aspect_target), c.top_row, c.top_left))
    rejected = tuple(c for c in cands if c is not best)
    return CanReport(1, best.x, best.bottom_row, best.disparity, best, rejected, e)
