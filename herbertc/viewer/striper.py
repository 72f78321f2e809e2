"""The striper's sweeps for the page: each sweep's disparity image (shaded as figure
4-6 draws it, as a PNG data URL) with the LOVP chain's verdict -- the chosen can and the
rejected candidates (figure 4-16) -- at the tick it was taken.

The images are not in the trajectory CSV (8 KB a sweep): they come from the run itself
(`simulate --html`, the experiment report's replay pages), which keeps them when asked
(`cosim.run(keep_scans=True)`).
"""
from __future__ import annotations

import base64
import io
from bisect import bisect_left

from herbertc.world.lovp import ROW_STRETCH
from herbertc.world.striper import N_COLS, N_ROWS


def _png(disparity) -> str:
    import matplotlib.image as mpimg

    from herbertc.world.striper_image import shade
    buf = io.BytesIO()
    software: dict = {"Software": None}  # no matplotlib version in the bytes: same run, same page
    mpimg.imsave(buf, shade(disparity), cmap="gray", vmin=0.0, vmax=1.0, format="png",
                 pil_kwargs={"optimize": True}, metadata=software)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _cand(c) -> list[int]:
    return [int(c.left_end), int(c.right_end), int(c.bottom_row), int(c.top_row)]


def scans_data(scans, times: list[float]) -> dict | None:
    """scans: world.body.Scan list; times: the trajectory's time_s per tick."""
    if not scans:
        return None
    out = []
    for s in scans:
        r = s.report
        out.append({"t": min(bisect_left(times, s.time_s - 1e-9), len(times) - 1), "img": _png(s.disparity),
                    "best": _cand(r.best) if r.best is not None else None,
                    "rejected": [_cand(c) for c in r.rejected],
                    "report": [int(r.seen), int(r.x), int(r.y), int(r.disparity)]})
    return {"cols": N_COLS, "rows": N_ROWS, "stretch": ROW_STRETCH, "scans": out}
