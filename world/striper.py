"""The laser light-striper of §4.1 (figures 4-1, 4-2, 4-7, 4-12), computed from geometry.

A cylindrical lens spreads a He-Ne beam into a 90 degree sheet; a mirror above the laser
tilts the sheet down in 32 steps (one per NTSC frame: a sweep is 32/30 ~ 1.1 s) across
almost 60 degrees.  A camera lower on the tube (a vertical baseline) and slightly to the
side, tilted 20 degrees down and rolled so its 256 scan lines run bottom-to-top across a
60 (wide) x 75 (high) degree field, times how far up each scan line the first narrow
bright spot appears: that count is the disparity.

Image geometry (figure 4-6, §4.2): rows = the 32 laser deflections, row 0 = the highest
(the sweep runs downwards, which is the order the LOVPs scroll the lines in); columns =
the 256 scan lines, column 0 = the left edge of the view.  A disparity is 1..255 (the
8-bit timer), 0 = no return.  One column spans 60/256 = 0.234 degrees and one row
58/32 = 1.8 degrees: hence the paper's 8x vertical stretch to restore the aspect ratio.
Within a row a larger disparity means a nearer surface; across rows the raw numbers are
not comparable (figure 4-12: depth needs the declination too, see depth_from_disparity).

Flaws, each from the geometry rather than painted on:
  * no return when the stripe is too dim: intensity ~ albedo * cos(incidence) / r^2 is
    thresholded so a light matte surface facing the laser vanishes just beyond 6 ft;
    dark surfaces vanish sooner, glossy ones return only a small diffuse fraction;
  * none from surfaces steeply slanted to the camera's line of sight (cylinder limbs,
    floors and table tops seen at grazing angles);
  * spikes: pixels within +-15% of the threshold appear or drop out at random;
  * highlight streaks: a glossy vertical cylinder reflects the room lights along one
    vertical line, which is a narrow bright spot at a fixed place on the scan line, so
    it reads as the same disparity in every row (§4.2);
  * the shadow band beside vertical edges: the camera sits to the side of the laser, so
    some lit points are hidden from it and some visible points lie in the laser's shadow;
  * gaps from tipped scan lines (figure 4-7 right): a scan line's azimuth drifts slightly
    with elevation; where the drift carries it off an edge between the near and far
    sections of the stripe, nothing registers.
Footprints are assumed convex (the loader's boxes, walls, circles).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .solids import INCH, Solid

Pose = tuple[float, float, float]

N_ROWS = 32
N_COLS = 256
SWEEP_SECONDS = N_ROWS / 30.0


@dataclass(frozen=True)
class StriperGeometry:
    """Mounting and optics, in the robot frame (x forward of the robot centre, y left)."""

    mirror: tuple[float, float, float] = (4.0 * INCH, 0.0, 50.0 * INCH)
    camera: tuple[float, float, float] = (4.0 * INCH, -1.5 * INCH, 40.0 * INCH)
    camera_tilt: float = math.radians(20.0)
    fov_h: float = math.radians(60.0)
    fov_v: float = math.radians(75.0)
    decl_top: float = math.radians(2.0)      # row 0: nearly level
    decl_bottom: float = math.radians(60.0)  # row 31: steeply down ("almost 60 degrees")
    # Returned stripe brightness, relative to the detection threshold:
    #   (albedo / ref_albedo)^albedo_exp * cos(incidence)^slant_exp * (max_range / r)^range_exp
    # The steep range law makes returns from a light surface stop just beyond 6 ft while a
    # can at 6 ft still returns across most of its width (>= 8 px, §4.2).
    max_range: float = 80.0 * INCH
    ref_albedo: float = 0.6                  # a painted can
    albedo_exp: float = 3.0
    slant_exp: float = 0.25
    range_exp: float = 4.0
    slant_cos_min: float = 0.35              # camera-side incidence limit (~70 degrees)
    spike_band: float = 0.15
    glossy_diffuse: float = 0.08
    floor_albedo: float = 0.25            # grey carpet or tile: invisible to the stripe
    scan_tip: float = 0.03                   # azimuth drift per radian of elevation
    highlight_halfwidth: float = 0.12        # |sin| band of a cylinder's normal that glints

    @property
    def declinations(self) -> np.ndarray:
        return np.linspace(self.decl_top, self.decl_bottom, N_ROWS)

    @property
    def azimuths(self) -> np.ndarray:
        """Column azimuths relative to the heading (left positive), column 0 leftmost."""
        return self.fov_h / 2 - (np.arange(N_COLS) + 0.5) * self.fov_h / N_COLS

    @property
    def elev_min(self) -> float:
        return -self.camera_tilt - self.fov_v / 2

    def disparity_of_elevation(self, e: np.ndarray) -> np.ndarray:
        s = 1.0 + (e - self.elev_min) / self.fov_v * 254.0
        return np.where((s >= 0.5) & (s <= 255.49), np.clip(np.rint(s), 1, 255), 0).astype(np.int64)

    def elevation_of_disparity(self, s: np.ndarray | float) -> np.ndarray:
        return self.elev_min + (np.asarray(s, dtype=float) - 1.0) / 254.0 * self.fov_v


def depth_from_disparity(geom: StriperGeometry, row: int, s: float) -> float:
    """Figure 4-12's z(A, s): forward distance from the camera of a point straight ahead
    seen at disparity s in row `row` (laser declination A)."""
    a = float(geom.declinations[row])
    e = float(geom.elevation_of_disparity(s))
    mx, _, mh = geom.mirror
    cx, _, ch = geom.camera
    return (mh - ch - (cx - mx) * math.tan(a)) / (math.tan(e) + math.tan(a))


@dataclass
class _Scene:
    """Solids in the robot frame, split for vectorised ray tests."""

    polys: list[np.ndarray]
    poly_z: np.ndarray          # (P, 2)
    poly_mat: np.ndarray        # (P, 3) albedo, glossy sides, glossy top
    circles: np.ndarray         # (C, 3) x, y, r
    circ_z: np.ndarray          # (C, 2)
    circ_mat: np.ndarray        # (C, 3)
    _edges: list | None = None  # per polygon: (vertex, outward unit normal) per edge

    @property
    def edges(self) -> list[list[tuple[np.ndarray, np.ndarray]]]:
        """Each polygon's edges as (start vertex, outward normal), made once per sweep
        (every ray cast of the sweep walks them)."""
        if self._edges is None:
            self._edges = []
            for p in self.polys:
                out = []
                for a, b in zip(p, np.roll(p, -1, axis=0)):
                    e = b - a
                    out.append((a, np.array([e[1], -e[0]]) / (np.hypot(*e) + 1e-15)))  # outward for CCW
                self._edges.append(out)
        return self._edges


def _to_robot(pose: Pose, pts: np.ndarray) -> np.ndarray:
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    d = pts - np.array([x, y])
    return np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)


@functools.lru_cache(maxsize=256)
def _fractions(k: int) -> np.ndarray:
    """np.linspace(0, 1, k, endpoint=False) as a column (read-only; the cull asks for the
    same few lengths at every sweep)."""
    f = np.linspace(0, 1, k, endpoint=False)[:, None]
    f.setflags(write=False)
    return f


def _near_view(fp: np.ndarray | None, c: np.ndarray | None, r: float, reach: float, half_fov: float) -> bool:
    """Conservative cull: could any of this footprint be within `reach` of the sensor
    (robot frame origin ~ the laser tube) and inside the view wedge (+- half_fov)?"""
    if fp is None:
        d = float(np.hypot(*c))
        if d - r > reach:
            return False
        if d <= r:
            return True
        return abs(math.atan2(c[1], c[0])) <= half_fov + math.asin(min(1.0, r / d))
    # polygon: sample its edges densely enough for the cull
    n = len(fp)
    pts = []
    for i in range(n):
        a, b = fp[i], fp[(i + 1) % n]
        k = max(2, int(np.hypot(*(b - a)) / 0.05))
        pts.append(a + _fractions(k) * (b - a))
    p = np.concatenate(pts)
    d = np.hypot(p[:, 0], p[:, 1])
    ang = np.abs(np.arctan2(p[:, 1], p[:, 0]))
    if np.any((d <= reach) & (ang <= half_fov)):
        return True
    # a footprint containing the sensor, or straddling the wedge only between samples
    inside = False
    pts = fp.tolist()  # Python floats: the same doubles, without numpy's per-scalar cost
    for i in range(n):
        (x0, y0), (x1, y1) = pts[i], pts[(i + 1) % n]
        if (y0 > 0) != (y1 > 0) and 0 < x0 + (0 - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside and bool(np.min(d) <= reach)


def _scene(solids: Sequence[Solid], pose: Pose, reach: float = 3.5, half_fov: float = math.radians(36)) -> _Scene:
    polys, pz, pm, circ, cz, cm = [], [], [], [], [], []
    for s in solids:
        if s.footprint is None:
            c = _to_robot(pose, np.array([s.center], dtype=float))[0]
            if not _near_view(None, c, float(s.radius), reach, half_fov):
                continue
        else:
            p = _to_robot(pose, np.array(s.footprint, dtype=float))
            if not _near_view(p, None, 0.0, reach, half_fov):
                continue
        mat = (s.material.albedo, 1.0 if s.material.glossy else 0.0,
               1.0 if (s.material.glossy or s.material.top_glossy) else 0.0)
        if s.footprint is None:
            circ.append((c[0], c[1], float(s.radius)))
            cz.append((s.z_bottom, s.z_top))
            cm.append(mat)
        else:
            # make counter-clockwise (outward normals on the right of each edge)
            area = 0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
            polys.append(p if area > 0 else p[::-1].copy())
            pz.append((s.z_bottom, s.z_top))
            pm.append(mat)
    arr = lambda v, n: np.array(v, dtype=float).reshape(-1, n)  # noqa: E731
    return _Scene(polys, arr(pz, 2), arr(pm, 3), arr(circ, 3), arr(cz, 2), arr(cm, 3))


def _ray_enter_exit(ox: float, oy: float, dx: np.ndarray, dy: np.ndarray, sc: _Scene,
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Top-view rays o + t d (|d| = 1) from one origin against every footprint (Cyrus-Beck /
    quadratic).  Returns t_in, t_out (K x N; inf/-inf if missed) and the entry normal (K x N x 2).
    What depends only on the origin and an edge (its distance along the normal) is one number."""
    K = len(sc.polys) + len(sc.circles)
    n = dx.shape[0]
    t_in = np.full((K, n), np.inf)
    t_out = np.full((K, n), -np.inf)
    nrm = np.zeros((K, n, 2))
    for k, edges in enumerate(sc.edges):
        lo = np.full(n, -np.inf)
        hi = np.full(n, np.inf)
        nx = np.zeros(n)
        ny = np.zeros(n)
        ok = np.ones(n, dtype=bool)
        for a, on in edges:
            den = dx * on[0] + dy * on[1]
            num = (a[0] - ox) * on[0] + (a[1] - oy) * on[1]
            with np.errstate(divide="ignore", invalid="ignore"):
                t = num / den
            entering = den < -1e-12
            leaving = den > 1e-12
            if num < 0:  # outside this edge's line: a ray parallel to it misses
                ok &= entering | leaving
            upd = entering & (t > lo)
            lo = np.where(upd, t, lo)
            nx = np.where(upd, on[0], nx)
            ny = np.where(upd, on[1], ny)
            hi = np.where(leaving & (t < hi), t, hi)
        hit = ok & (lo <= hi) & (hi > 0)
        t_in[k] = np.where(hit, lo, np.inf)
        t_out[k] = np.where(hit, hi, -np.inf)
        nrm[k, :, 0] = nx
        nrm[k, :, 1] = ny
    base = len(sc.polys)
    for m, (cx, cy, r) in enumerate(sc.circles):
        fx, fy = ox - cx, oy - cy
        b = fx * dx + fy * dy
        c = fx * fx + fy * fy - r * r
        disc = b * b - c
        hit = disc >= 0
        sq = np.sqrt(np.where(hit, disc, 0))
        t0, t1 = -b - sq, -b + sq
        hit &= t1 > 0
        k = base + m
        t_in[k] = np.where(hit, t0, np.inf)
        t_out[k] = np.where(hit, t1, -np.inf)
        px, py = fx + t0 * dx, fy + t0 * dy
        nrm[k, :, 0] = px / r
        nrm[k, :, 1] = py / r
    return t_in, t_out, nrm


@dataclass
class Striper:
    """Owns its geometry and its noise source.  `sweep(solids, pose)` -> (32, 256) uint8."""

    geometry: StriperGeometry = field(default_factory=StriperGeometry)
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))

    def sweep(self, solids: Sequence[Solid], pose: Pose) -> np.ndarray:
        g = self.geometry
        sc = _scene(solids, pose)
        az0 = np.broadcast_to(g.azimuths[None, :], (N_ROWS, N_COLS)).ravel()
        rows = np.repeat(np.arange(N_ROWS), N_COLS)
        s1, e1, kind1 = self._pixels(sc, az0, rows, uniform_rows=True)
        # Tipped scan lines: re-look along the azimuth the line really has at that height.
        # Only pixels with a return can change (elsewhere the drift is zero and s2 is not
        # read), so only those are re-cast; the noise draws are the same either way.
        e_c = -g.camera_tilt
        hit = np.nonzero(s1 > 0)[0]
        az1 = az0[hit] + g.scan_tip * (e1[hit] - e_c)
        s2, _, kind2 = self._pixels(sc, az1, rows[hit], cols=hit)
        # Where the tipped line would register a different surface, it passes between the
        # two sections of the stripe and registers nothing; elsewhere the drift is a
        # sub-pixel distortion we ignore.
        disp = s1.copy()
        disp[hit[(s2 > 0) & (kind1[hit] != kind2)]] = 0
        disp = self._highlights(sc, disp.reshape(N_ROWS, N_COLS))
        return disp.astype(np.uint8)

    # -- per-pixel optics ----------------------------------------------------------------
    def _pixels(self, sc: _Scene, az: np.ndarray, rows: np.ndarray, cols: np.ndarray | None = None,
                uniform_rows: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """First bright spot (lowest on the scan line) for each pixel.
        Returns disparity (0 = none), elevation and the index of the surface hit.

        cols: the pixels (indices into the N_ROWS x N_COLS image) that `az` and `rows`
        are of, when not all of them: the spike noise is drawn for the whole image all
        the same, so a pixel's result does not depend on which others are computed.
        uniform_rows: every row has the same azimuths (the untipped sweep): the top-view
        rays are cast for one row and repeated.
        Candidate surfaces are M = 2K + 1 per pixel (each footprint's front face and top,
        and the floor); every test below runs only on the (candidate, pixel) pairs still
        possible, which gives the numbers the full M x pixels arrays gave."""
        g = self.geometry
        cx, cy, ch = g.camera
        mx, my, mh = g.mirror
        n = az.shape[0]
        dx, dy = np.cos(az), np.sin(az)
        if uniform_rows:
            w = n // N_ROWS
            t_in, t_out, nrm = _ray_enter_exit(cx, cy, dx[:w], dy[:w], sc)
            t_in, t_out, nrm = np.tile(t_in, N_ROWS), np.tile(t_out, N_ROWS), np.tile(nrm, (1, N_ROWS, 1))
        else:
            t_in, t_out, nrm = _ray_enter_exit(cx, cy, dx, dy, sc)
        zr = np.concatenate([sc.poly_z, sc.circ_z]) if len(t_in) else np.zeros((0, 2))
        mat = np.concatenate([sc.poly_mat, sc.circ_mat]) if len(t_in) else np.zeros((0, 3))
        K = t_in.shape[0]
        M = 2 * K + 1
        tan_a = np.tan(g.declinations[rows])
        # candidate m = 2k: footprint k's front face, where the scan plane enters it;
        # m = 2k + 1: its top, where the laser plane comes down to z_top; m = 2K: the floor
        D = np.empty((M, n))
        Z = np.empty((M, n))
        with np.errstate(invalid="ignore"):
            d = np.maximum(t_in, 1e-4)
            z = mh - ((cx + d * dx) - mx) * tan_a
            ok = np.isfinite(t_in) & (t_in > 0) & (z >= zr[:, :1]) & (z <= zr[:, 1:])
        D[0:2 * K:2] = np.where(ok, d, np.nan)
        Z[0:2 * K:2] = z
        with np.errstate(divide="ignore", invalid="ignore"):
            d_top = ((mx + (mh - zr[:, 1:]) / tan_a) - cx) / dx
        ok = (zr[:, 1:] < mh) & (d_top >= np.maximum(t_in, 0)) & (d_top <= t_out)
        D[1:2 * K:2] = np.where(ok, d_top, np.nan)
        Z[1:2 * K:2] = zr[:, 1:]
        with np.errstate(divide="ignore", invalid="ignore"):
            d_floor = ((mx + mh / tan_a) - cx) / dx
        D[2 * K] = np.where(d_floor > 0, d_floor, np.nan)
        Z[2 * K] = 0.0
        cm, ci = np.nonzero(np.isfinite(D) & np.isfinite(Z))  # the candidates still possible
        Dz, Zc = D[cm, ci], Z[cm, ci]
        # A candidate is seen if it lands on the image, returns enough light at a slant the
        # camera sees, and neither the camera's view nor the laser's is blocked: the cheap
        # tests first, the footprint-by-footprint ones on what survives them.
        # elevation and disparity
        E = np.arctan2(Zc - ch, Dz)
        S = g.disparity_of_elevation(E)
        keep = np.nonzero(S > 0)[0]
        cm, ci, Dz, Zc, E, S = cm[keep], ci[keep], Dz[keep], Zc[keep], E[keep], S[keep]
        # points in 3D
        PX = cx + Dz * dx[ci]
        PY = cy + Dz * dy[ci]
        # intensity and slant; the normal is (0, 0, 1) on tops and the floor
        front = ((cm & 1) == 0) & (cm < 2 * K)
        kf = np.where(front, cm // 2, 0)
        n0 = np.where(front, nrm[kf, ci, 0], 0.0) if K else np.zeros(len(cm))
        n1 = np.where(front, nrm[kf, ci, 1], 0.0) if K else np.zeros(len(cm))
        n2 = np.where(front, 0.0, 1.0)
        lvx, lvy, lvz = PX - mx, PY - my, Zc - mh
        cvx, cvy, cvz = cx - PX, cy - PY, ch - Zc
        m_alb: np.ndarray = np.append(np.stack([mat[:, 0], mat[:, 0]], axis=1).ravel(), g.floor_albedo)
        m_gloss: np.ndarray = np.append(mat[:, 1:3].ravel(), 0.0)
        alb = m_alb[cm] * np.where(m_gloss[cm] > 0, g.glossy_diffuse, 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            rl = np.sqrt(lvx ** 2 + lvy ** 2 + lvz ** 2)
            cos_l = np.abs(n0 * lvx + n1 * lvy + n2 * lvz) / rl
            rc = np.sqrt(cvx ** 2 + cvy ** 2 + cvz ** 2)
            cos_c = (n0 * cvx + n1 * cvy + n2 * cvz) / rc
            inten = ((alb / g.ref_albedo) ** g.albedo_exp * np.sqrt(cos_l) ** (2 * g.slant_exp)
                     * (g.max_range / rl) ** g.range_exp)
        bright = inten >= 1.0 + g.spike_band
        near = (inten > 1.0 - g.spike_band) & ~bright
        p = (inten - (1.0 - g.spike_band)) / max(2 * g.spike_band, 1e-9)
        draws = self.rng.random((M, N_ROWS * N_COLS))  # one per candidate and pixel of the image
        lucky = draws[cm, ci if cols is None else cols[ci]] < p
        keep = np.nonzero((bright | (near & lucky)) & (cos_c >= g.slant_cos_min))[0]
        cm, ci, Dz, Zc, E, S, PX, PY = cm[keep], ci[keep], Dz[keep], Zc[keep], E[keep], S[keep], PX[keep], PY[keep]
        # camera visibility: line camera -> (d, z) in the scan plane vs every footprint's
        # rectangle [t_in, t_out] x [zb, zt] (only footprints the pixel's ray crosses)
        crossed = np.isfinite(t_in)
        valid: np.ndarray = np.ones(len(cm), dtype=bool)
        for k in range(K):
            e = np.nonzero(crossed[k, ci])[0]
            if not len(e):
                continue
            a = np.maximum(t_in[k, ci[e]], 0.0)
            b = np.minimum(t_out[k, ci[e]], Dz[e] - 1e-4)
            over = b > a
            Zk, Dk = Zc[e], Dz[e]
            za = ch + (Zk - ch) * a / Dk
            zb = ch + (Zk - ch) * b / Dk
            lo, hi = np.minimum(za, zb), np.maximum(za, zb)
            hidden = over & (hi > zr[k, 0] + 1e-5) & (lo < zr[k, 1] - 1e-5)
            valid[e[hidden]] = False
        # laser illumination: segment mirror -> P must not cross any solid
        keep = np.nonzero(valid)[0]
        valid[keep] = ~self._shadowed(sc, zr, PX[keep], PY[keep], Zc[keep])
        # first bright spot from the bottom of the scan line = smallest disparity
        Sm = np.full((M, n), 10_000, dtype=S.dtype)
        Sm[cm[valid], ci[valid]] = S[valid]
        Em = np.zeros((M, n))
        Em[cm[valid], ci[valid]] = E[valid]
        j = np.argmin(Sm, axis=0)
        at = np.arange(n)
        s_best = Sm[j, at]
        s_best = np.where(s_best < 10_000, s_best, 0)
        return s_best, Em[j, at], np.where(s_best > 0, j // 2, -1)

    def _shadowed(self, sc: _Scene, zr: np.ndarray, px: np.ndarray, py: np.ndarray, pz: np.ndarray,
                  ) -> np.ndarray:
        """Lit points (mirror -> point crosses a solid) in the laser's shadow."""
        g = self.geometry
        mx, my, mh = g.mirror
        res: np.ndarray = np.zeros(len(px), dtype=bool)
        if not len(px):
            return res
        vx, vy = px - mx, py - my
        L = np.hypot(vx, vy)
        L = np.where(L > 1e-9, L, 1e-9)
        dx, dy = vx / L, vy / L
        t_in, t_out, _ = _ray_enter_exit(mx, my, dx, dy, sc)
        for k in range(t_in.shape[0]):
            e = np.nonzero(np.isfinite(t_in[k]))[0]
            if not len(e):
                continue
            a = np.maximum(t_in[k, e], 0.0)
            b = np.minimum(t_out[k, e], L[e] - 2e-3)  # stop just short of the lit point itself
            over = b > a
            pe = pz[e]
            za = mh + (pe - mh) * a / L[e]
            zb = mh + (pe - mh) * b / L[e]
            lo, hi = np.minimum(za, zb), np.maximum(za, zb)
            res[e] |= over & (hi > zr[k, 0] + 1e-5) & (lo < zr[k, 1] - 1e-5)
        return res

    def _highlights(self, sc: _Scene, disp: np.ndarray) -> np.ndarray:
        """Glossy cylinders glint along one vertical line: the same disparity every row."""
        g = self.geometry
        glossy = np.nonzero(sc.circ_mat[:, 1] > 0)[0] if len(sc.circ_mat) else []
        if len(glossy) == 0:
            return disp
        cx, cy, ch = g.camera
        az = g.azimuths
        dx, dy = np.cos(az), np.sin(az)
        t_in, t_out, nrm = _ray_enter_exit(cx, cy, dx, dy, sc)
        base = len(sc.polys)
        zr = np.concatenate([sc.poly_z, sc.circ_z])
        out = disp.copy()
        for m in glossy:
            k = base + m
            d = t_in[k]
            # normal nearly anti-parallel to the view ray: the glint faces the camera
            cross = np.abs(nrm[k, :, 0] * dy - nrm[k, :, 1] * dx)
            ok = np.isfinite(d) & (d > 0) & (cross < g.highlight_halfwidth)
            zb, zt = sc.circ_z[m]
            for j in np.nonzero(ok)[0]:
                # lowest point of the glint line that the camera can see over the clutter
                z = np.linspace(zb, zt, 48)
                seen = np.ones_like(z, dtype=bool)
                for q in range(len(zr)):
                    a, b = max(t_in[q, j], 0.0), min(t_out[q, j], d[j] - 1e-4)
                    if q == k or not b > a:
                        continue
                    za = ch + (z - ch) * a / d[j]
                    zb_ = ch + (z - ch) * b / d[j]
                    lo, hi = np.minimum(za, zb_), np.maximum(za, zb_)
                    seen &= ~((hi > zr[q, 0]) & (lo < zr[q, 1]))
                if not seen.any():
                    continue
                e = np.arctan2(z[seen] - ch, d[j])
                sv = g.disparity_of_elevation(e)
                sv = sv[sv > 0]
                if len(sv) == 0:
                    continue
                sj = int(sv.min())
                col = out[:, j]
                out[:, j] = np.where((col == 0) | (col > sj), sj, col)
        return out


def sweep(solids: Sequence[Solid], pose: Pose, seed: int = 0,
          geometry: StriperGeometry | None = None) -> np.ndarray:
    """One full sweep: (32, 256) uint8 disparity image, 0 = no return."""
    return Striper(geometry or StriperGeometry(), np.random.default_rng(seed)).sweep(solids, pose)
