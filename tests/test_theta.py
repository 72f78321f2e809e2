"""Figure 6-7: the theta-space sum of two cosine preference patterns peaks at the vector
sum of the two commands, with the resultant's magnitude as its height (TR 1151 §6.4)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from herbertc.theta import encode, headings, peak, vector_sum

N = 3600  # headings: a peak is located to within half a step (0.05 deg)
STEP = 2 * math.pi / N


def _angle_gap(a: float, b: float) -> float:
    d = (a - b) % (2 * math.pi)
    return min(d, 2 * math.pi - d)


def test_sum_of_two_cosines_peaks_at_the_vector_sum():
    rng = np.random.default_rng([2026, 612, 0])
    for _ in range(200):
        m1, m2 = rng.uniform(0.05, 1.0, 2)
        a1, a2 = rng.uniform(0, 2 * math.pi, 2)
        if abs(math.cos((a1 - a2) / 2)) < 0.05:  # nearly opposite and equal: no clear peak
            continue
        summed = encode(m1, a1, N) + encode(m2, a2, N)
        at, height = peak(summed)
        m3, a3 = vector_sum((m1, a1), (m2, a2))
        assert _angle_gap(at, a3) <= STEP / 2 + 1e-9, (m1, a1, m2, a2)
        assert height == pytest.approx(m3, abs=m3 * (1 - math.cos(STEP / 2)) + 1e-12)
        # the sum is itself the cosine of the resultant (the seed's coefficient matching)
        assert np.allclose(summed, encode(m3, a3, N), atol=1e-9)


def test_a_non_cosine_pattern_is_not_a_vector_sum():
    """Figure 6-6: a pattern with a secondary choice (two lobes) keeps its own peak,
    which no vector sum of its parts predicts."""
    th = headings(N)
    fence = np.exp(-((th - 1.0) / 0.2) ** 2) + 0.9 * np.exp(-((th - 3.0) / 0.2) ** 2)  # detour left or right
    goal = 0.5 * np.cos(th - 2.0)
    at, _ = peak(fence + goal)
    _, a3 = vector_sum((1.0, 1.0), (0.9, 3.0), (0.5, 2.0))
    assert _angle_gap(at, 1.0) < 0.2 or _angle_gap(at, 3.0) < 0.2  # one of the lobes
    assert _angle_gap(at, a3) > 0.3  # not the resultant's heading


# ---------------------------------------------------------------- the node kinds, compiled (every backend)
from helpers import compile_text, run  # noqa: E402

from herbertc import theta as TH  # noqa: E402

HEADS = 72  # vector[72]: a heading every 5 degrees
FUSE = f"""
circuit fuse
clock 10 Hz
sensor m1 : u16
sensor k1 : u8
sensor m2 : u16
sensor k2 : u8
actuator vs : vector[{HEADS}] idle 0
actuator th : vector[{HEADS}] idle 0
actuator pat : theta[12] idle 0
actuator peak : u8 idle 0
module one -> vs, th, pat {{
  output vs = vec(frac(m1, 65535), k1)
  output th = vec(frac(m1, 65535), k1)
  output pat = cosine(frac(m1, 131070), k1)
}}
module two -> vs, th, pat {{
  output vs = vec(frac(m2, 65535), k2)
  output th = vec(frac(m2, 65535), k2)
  output pat = cosine(frac(m2, 131070), k2)
}}
vs <- vsum(one, two)
th <- theta(one, two)
pat <- theta(one, two)
module read -> peak {{
  output u8(argmax(pat))
}}
"""


def _pairs(n: int, heads: int):
    """Seeded random pairs of (magnitude count of 65535, heading index), not nearly cancelling."""
    rng = np.random.default_rng([2026, 613, heads])
    out = []
    while len(out) < n:
        m1, m2 = (int(x) for x in rng.integers(3000, 65536, 2))
        k1, k2 = (int(x) for x in rng.integers(0, heads, 2))
        if abs(math.cos(math.pi * (k1 - k2) / heads)) < 0.1:  # nearly opposite: no clear resultant
            continue
        out.append((m1, k1, m2, k2))
    return out


def test_figure_6_7_through_the_compiled_nodes(backend):
    """Figure 6-7 on every backend: the theta-space sum of two cosine-encoded vectors peaks
    at the vector sum (within half a heading plus the table's rounding), its height the
    resultant's length; vsum's x/y resultant agrees; and every value is the reference's bit
    for bit (herbertc/theta.py)."""
    c = compile_text(FUSE)
    pairs = _pairs(150, HEADS)
    r = run(c, [dict(m1=a, k1=b, m2=d, k2=e) for a, b, d, e in pairs], backend)
    step = 2 * math.pi / HEADS
    for t, (m1, k1, m2, k2) in enumerate(pairs):
        s1, s2 = TH.vec((m1 << 15) // 65535, k1, HEADS), TH.vec((m2 << 15) // 65535, k2, HEADS)
        mag, ang = vector_sum((m1 / 65535, k1 * step), (m2 / 65535, k2 * step))
        vs, th = r.raw("vs", t), r.raw("th", t)
        assert vs == TH.vsum([s1, s2], HEADS) and th == TH.theta([s1, s2], HEADS)
        for v in (vs, th):
            m, k = TH.unpack(v)
            assert _angle_gap(k * step, ang) <= step / 2 + 2e-3, (t, pairs[t], v)
            assert abs(m / TH.ONE - min(mag, 1.0)) <= min(mag, 1.0) * (1 - math.cos(step / 2)) + 2e-3, (t, m, mag)
        # the pattern: theta[12], magnitudes halved so the sum stays below a cell's full count
        pat = r.raw("pat", t)
        p1 = TH.cosine((m1 << 15) // 131070, k1, 12)
        p2 = TH.cosine((m2 << 15) // 131070, k2, 12)
        assert pat == TH.tsum([p1, p2], 12)
        assert r.raw("peak", t) == TH.argmax(pat, 12)


@pytest.mark.parametrize("n, nearest", [(8, 0.9), (12, 0.75)])
def test_figure_6_7_pattern_peak_is_the_vector_sum_heading(n, nearest):
    """A theta[N] pattern's arg-max is within one heading of the vector sum, and on the
    nearest heading for most pairs: the cells' rounding (7 bits at N = 8, 5 at N = 12) moves
    it one heading when the resultant falls near midway.  Magnitudes 1/4..1/2, so two
    cosines never saturate a cell.  docs/graded.md quotes these counts."""
    rng = np.random.default_rng([2026, 614, 0])
    step = 2 * math.pi / n
    total = near = 0
    for _ in range(300):
        m1, m2 = (int(x) for x in rng.integers(TH.ONE // 4, TH.ONE // 2, 2))
        k1, k2 = (int(x) for x in rng.integers(0, n, 2))
        if abs(math.cos(math.pi * (k1 - k2) / n)) < 0.3:  # nearly opposite: no clear resultant
            continue
        j = TH.argmax(TH.tsum([TH.cosine(m1, k1, n), TH.cosine(m2, k2, n)], n), n)
        _, ang = vector_sum((m1, k1 * step), (m2, k2 * step))
        gap = _angle_gap(j * step, ang)
        assert gap <= 1.5 * step, (m1, k1, m2, k2, j)
        total += 1
        near += gap <= step / 2 + 1e-9
    assert near >= nearest * total, (near, total)


FENCE = """
circuit fence
clock 10 Hz
sensor goal_k : u8
actuator heading : theta[12] idle 0
actuator pull : vector[12] idle 0
module goal -> heading, pull {
  output heading = cosine(0.4, goal_k)
  output pull = vec(0.4, goal_k)
}
module fence -> heading, pull {             # figure 6-6: around the fence's left or its right end
  output heading = pattern(0, 2, 20, 4, 0, 0, 0, 0, 0, 4, 18, 2)
  output pull = vec(0.6, 0)                 # as one vector: the two lobes' sum points straight ahead
}
heading <- theta(goal, fence)
pull <- vsum(goal, fence)
"""


def test_figure_6_6_a_fence_keeps_its_secondary_choice(backend):
    """Figure 6-6 on every backend: a two-lobed fence pattern (detour left at heading 2 or
    right at heading 10) plus a goal cosine behind the fence's right end: theta-space picks
    a lobe (the right one, which the goal favours), where the vector version of the same
    preferences (the lobes' resultant, straight ahead) walks into the fence."""
    c = compile_text(FENCE)
    r = run(c, [dict(goal_k=11)] * 3, backend)
    pat = r.raw("heading", 2)
    assert TH.argmax(pat, 12) == 10
    assert TH.unpack(r.raw("pull", 2))[1] in (0, 11)  # the resultant: between straight ahead and the goal
    r = run(c, [dict(goal_k=1)] * 3, backend)
    assert TH.argmax(r.raw("heading", 2), 12) == 2  # the goal on the left: the left lobe


def test_table_is_exact_and_symmetric():
    """COS_N is round(2**15 cos(2 pi k / N)) from 50-digit arithmetic: against libm to a
    count, exactly symmetric, and sin (a quarter turn on) is the table's own."""
    for n in (4, 8, 12, 16, 36, 72, 360):
        t = TH.cos_table(n)
        assert t[0] == TH.ONE and t[n // 4] == 0 and t[n // 2] == -TH.ONE
        for k in range(n):
            assert abs(t[k] - TH.ONE * math.cos(2 * math.pi * k / n)) <= 0.5 + 1e-6
            assert t[k] == t[(n - k) % n] and t[(n // 2 - k) % n] == -t[k]
            assert TH.sin_(k, n) == t[(k - n // 4) % n]


def test_ties_pick_the_lowest_heading():
    """arg-max tie-breaking (docs/semantics.md): the first heading of the maximum."""
    flat = TH.pack_cells([5] * 8, 8)
    assert TH.argmax(flat, 8) == 0
    assert TH.argmax(TH.pack_cells([0, 3, 7, 7, 1, 7, 0, 0], 8), 8) == 2
    # two equal opposite vectors cancel: every projection is 0, heading 0, magnitude 0
    a, b = TH.vec(1000, 2, 8), TH.vec(1000, 6, 8)
    assert TH.vsum([a, b], 8) == TH.pack(0, 0)


# ---------------------------------------------------------------- driving the base (not in the seed)
def test_vector_and_pattern_drives_decode_the_heading():
    """A vector[N] or theta[N] actuator bound to base.rotate turns toward its heading: left
    up to half a turn, right beyond, full rate from a quarter turn; no vector, no turn."""
    from herbertc.runtime.binding import VectorDrive
    v = VectorDrive(16, 1)
    assert v.rate(TH.pack(TH.ONE, 0)) == 0.0
    assert v.rate(TH.pack(TH.ONE, 2)) == 0.5  # 45 degrees left: half rate
    assert v.rate(TH.pack(100, 4)) == 1.0 and v.rate(TH.pack(TH.ONE, 8)) == 1.0  # a quarter turn, behind
    assert v.rate(TH.pack(TH.ONE, 15)) == -0.25  # 22.5 degrees right
    assert v.rate(TH.pack(0, 4)) == 0.0  # magnitude 0
    p = VectorDrive(8, 1, pattern=True)
    assert p.rate(TH.pack_cells([0, 0, 0, 0, 0, 0, 0, 9], 8)) == -0.5  # heading 7 of 8: 45 degrees right
    assert p.rate(0) == 0.0


def test_binding_a_vector_to_a_device_without_a_rate_is_a_clear_error():
    from herbertc.runtime.binding import Binding, BindingError, bind
    from herbertc.runtime.interface import CircuitInterface, Port, PortType
    from herbertc.world.office import OfficeWorld
    from herbertc.world.robot import HERBERT, load_robot
    from herbertc.world.scenario import load_scenario
    from pathlib import Path
    door = Path(__file__).resolve().parent.parent / "world" / "scenarios" / "door.toml"
    devices = OfficeWorld(load_scenario(door, 1), load_robot(HERBERT), 200.0).devices()
    for kind in ("vector", "theta"):
        iface = CircuitInterface("c", 20.0, (), (Port("steer", PortType(kind, 32, (), heads=8)),))
        with pytest.raises(BindingError) as e:
            bind(Binding.from_mapping({}, {"steer": "base.translate"}), iface, devices)
        assert "does not take a turn rate" in str(e.value)
        b = bind(Binding.from_mapping({}, {"steer": "base.rotate"}), iface, devices)
        assert b.actuators[0].graded.heads == 8


def test_a_theta_pattern_steers_the_base(backend):
    """A theta[8] pattern bound to base.rotate: its arg-max heading 2 (90 degrees left)
    turns the robot counterclockwise at the full turn speed."""
    from pathlib import Path
    from herbertc.runtime.cosim import run as world
    from herbertc.runtime.world_run import WorldController
    from herbertc.world.base import BaseSpec
    from herbertc.world.scenario import load_scenario
    door = Path(__file__).resolve().parent.parent / "world" / "scenarios" / "door.toml"
    c = compile_text("circuit spin\nclock 20 Hz\nactuator steer : theta[8] idle 0\n"
                     "module spin -> steer {\n  output pattern(0, 3, 90, 3, 0, 0, 0, 0)\n}\n")
    r = world(load_scenario(door, 1), WorldController(c, backend, set()), duration=3.0, progress=False)
    w = np.array(r.column("turn_dps"))[-20:]
    assert np.allclose(w, math.degrees(BaseSpec().turn_speed), atol=0.05)
    assert set(r.column("cmd_steer")) == {"+1.0000"}


def test_diff_and_fmt_see_vector_and_pattern_changes():
    """`herbertc diff` names a vsum turned theta and a changed pattern; `herbertc fmt` puts a
    messy vector circuit in the canonical layout, which checks to the same circuit."""
    from pathlib import Path
    from herbertc.fmt import format_text
    from herbertc.semdiff import diff_circuits
    sample = (Path(__file__).resolve().parent / "golden" / "samples" / "theta.hb").read_text()
    edited = sample.replace("vsum(wall[0], wall[1])", "theta(wall[0], wall[1])").replace(
        "pattern(0, 2, 20, 4", "pattern(0, 2, 25, 4")
    changes = [str(ch) for ch in diff_circuits(compile_text(sample), compile_text(edited))]
    assert any("VS(" in ch and "TH(" in ch for ch in changes), changes
    assert any("fence" in ch and "25" in ch for ch in changes), changes
    messy = sample.replace("actuator pull : vector[36] idle 0", "actuator   pull:vector [ 36 ]idle 0").replace(
        "output pattern(0, 2, 20, 4,", "output pattern( 0,2,20 ,4,")
    assert messy != sample and format_text(messy) == sample


def test_pattern_ratings_clamp_at_run_time(backend):
    """pattern() clamps a rating into 0..CMAX (a sensor's 200 is 31 in theta[12]; a negative
    one 0); cell() outside 0..N-1 reads 0."""
    c = compile_text("circuit clampp\nclock 10 Hz\nsensor a : u8\nsensor b : s8\nsensor j : s8\n"
                     "actuator p : theta[12] idle 0\nactuator c : u8 idle 0\n"
                     "module m -> p { output pattern(a, b, 3, 0, 0, 0, 0, 0, 0, 0, 0, a) }\n"
                     "module r -> c { output u8(cell(p, j)) }\n")
    r = run(c, [dict(a=200, b=-5, j=0), dict(a=7, b=40, j=1), dict(a=9, b=2, j=12), dict(a=9, b=2, j=-1)], backend)
    assert TH.cells(r.raw("p", 0), 12)[:3] == [31, 0, 3] and TH.cells(r.raw("p", 0), 12)[11] == 31
    assert TH.cells(r.raw("p", 1), 12)[:2] == [7, 31]
    assert [r.raw("c", t) for t in range(4)] == [31, 31, 0, 0]
