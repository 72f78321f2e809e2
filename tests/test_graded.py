"""Graded arbitration (TR 1151 §6.4): the fixed-point operations bit for bit, the valve
suppressor / inhibitor / augmentation cluster against the seed's unary-bundle model with
random wire assignment (figure 6-3), and the figure-6-2 two-wire case as the graded
node's limit, on every backend."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from helpers import compile_text, run
from strategies import HAVE_CC
from herbertc import graded as G
from herbertc.types import GradedT

ONE = 1 << 15
DUAL = GradedT(15, "Steer", ("left", "right"))
RNG_COMPONENT = 611  # this test's component id in default_rng([seed, COMPONENT, i])


# ------------------------------------------------------------------ the fixed-point operations
def test_operations_bit_for_bit():
    assert G.mul(ONE, ONE, 15) == ONE
    assert G.mul(ONE // 2, ONE // 2, 15) == ONE // 4
    assert G.mul(3, 5, 15) == 0  # floor: 15 / 32768
    assert G.mul(ONE - 1, ONE - 1, 15) == ONE - 2  # (2**15 - 1)**2 >> 15 = 32766
    assert G.add(ONE - 1, 2, 15) == ONE  # saturates at one
    assert G.sub(5, 9, 15) == 0  # saturates at zero
    assert G.frac(1, 3, 15) == 10922  # floor(32768 / 3)
    assert G.frac(7, 5, 15) == ONE and G.frac(-1, 5, 15) == 0 and G.frac(3, 0, 15) == 0
    assert G.counts(__import__("fractions").Fraction(1, 3), 4) == 5  # 16 / 3 = 5.33 -> 5
    assert G.cluster([ONE // 2, ONE // 2], GradedT(15)) == 3 * ONE // 4  # v1 + v2 - v1 v2
    assert G.inhibit(ONE // 4, GradedT(15), ONE, GradedT(15)) == 3 * ONE // 4  # v1 (1 - v2)
    # a dual valve: D = D2 + D1 (1 - S2), S = S2 + S1 (1 - S2)
    d, i = G.pack(ONE // 4, 0, 15), G.pack(0, ONE, 15)
    l, r = G.unpack(G.valve(d, i, DUAL), 15)
    assert (l, r) == (ONE // 4, 3 * ONE // 4)
    # an over-strong dominant (L2 + R2 > 1, from a cluster) blocks the inferior entirely
    assert G.unpack(G.valve(G.pack(ONE, ONE, 15), G.pack(ONE, 0, 15), DUAL), 15) == (ONE, ONE)


@pytest.mark.parametrize("n", [1, 4, 15])
def test_results_stay_in_range(n):
    t, one = GradedT(n, "S", ("a", "b")), 1 << n
    vals = sorted({0, 1, one // 3, one // 2, one - 1, one})
    for l2, r2, l1, r1 in itertools.product(vals, repeat=4):
        for v in (G.valve(G.pack(l2, r2, n), G.pack(l1, r1, n), t),
                  G.cluster([G.pack(l2, r2, n), G.pack(l1, r1, n)], t)):
            assert all(0 <= x <= one for x in G.unpack(v, n))
        assert 0 <= G.valve(l2, l1, GradedT(n)) <= one


# ------------------------------------------------------------------ figure 6-3: the unary model
M = 10_000  # wires per bundle


def _slots(rng, left: float, right: float) -> np.ndarray:
    """One dual unary bundle: M wire slots, a fraction `left` carrying L, `right` carrying R
    (disjoint: L + R <= 1), 0 off, 1 left, 2 right, in random slots."""
    s = np.zeros(M, dtype=np.int8)
    nl, nr = round(left * M), round(right * M)
    s[:nl], s[nl:nl + nr] = 1, 2
    return rng.permutation(s)


def _surface(rng, dom: np.ndarray, inf: np.ndarray) -> tuple[float, float]:
    """Figure 6-3/6-4: both bundles mapped randomly and independently onto M nodes; on each
    node the figure-6-2 gates: L = L2 or (L1 and not R2 and not L2), likewise R."""
    d = dom[rng.permutation(M)]
    i = inf[rng.permutation(M)]
    left = (d == 1) | ((i == 1) & (d == 0))
    right = (d == 2) | ((i == 2) & (d == 0))
    return left.mean(), right.mean()


def _tolerance(p: float) -> float:
    return 4 * math.sqrt(max(p * (1 - p), 1 / M) / M) + 2 / ONE  # 4 sigma plus the fixed-point floor


CASES = [(0.2, 0.1, 0.5, 0.0), (0.0, 0.7, 0.3, 0.3), (0.45, 0.45, 0.9, 0.05), (0.1, 0.0, 0.0, 1.0),
         (0.0, 0.0, 0.6, 0.4), (1.0, 0.0, 0.0, 1.0), (0.33, 0.17, 0.25, 0.5)]


@pytest.mark.parametrize("k, case", list(enumerate(CASES)))
def test_valve_suppressor_matches_the_random_wire_model(k, case):
    l2, r2, l1, r1 = case
    rng = np.random.default_rng([2026, RNG_COMPONENT, k])
    left, right = _surface(rng, _slots(rng, l2, r2), _slots(rng, l1, r1))
    q = [G.counts(__import__("fractions").Fraction(x).limit_denominator(M), 15) for x in case]
    gl, gr = (x / ONE for x in G.unpack(G.valve(G.pack(q[0], q[1], 15), G.pack(q[2], q[3], 15), DUAL), 15))
    # the closed form, D = D2 + D1 (1 - S2) and S = S2 + S1 (1 - S2), and the graded node
    D = (l2 - r2) + (l1 - r1) * (1 - (l2 + r2))
    S = (l2 + r2) + (l1 + r1) * (1 - (l2 + r2))
    assert abs((left - right) - D) <= _tolerance(abs(D)) * 2, (left, right, D)
    assert abs((left + right) - S) <= _tolerance(S) * 2, (left, right, S)
    assert abs(gl - left) <= _tolerance(left) and abs(gr - right) <= _tolerance(right), (gl, gr, left, right)


@pytest.mark.parametrize("v1, v2", [(0.3, 0.6), (0.05, 0.05), (0.8, 0.5), (0.5, 1.0)])
def test_inhibition_and_augmentation_clusters_match_the_random_wire_model(v1, v2):
    rng = np.random.default_rng([2026, RNG_COMPONENT, 100 + int(v1 * 100) + int(v2 * 10)])
    a = rng.permutation(np.arange(M) < round(v1 * M))
    b = rng.permutation(np.arange(M) < round(v2 * M))
    perm = rng.permutation(M)
    inhibited = (a & ~b[perm]).mean()  # AND-NOT nodes: inferior a, dominant b
    augmented = (a | b[perm]).mean()  # OR nodes
    t = GradedT(15)
    q1, q2 = round(v1 * ONE), round(v2 * ONE)
    assert abs(G.inhibit(q2, t, q1, t) / ONE - inhibited) <= _tolerance(inhibited)
    assert abs(G.cluster([q1, q2], t) / ONE - augmented) <= _tolerance(augmented)


@pytest.mark.parametrize("k", [3, 10])
@pytest.mark.parametrize("v1, v2", [(0.02, 0.05), (0.1, 0.03), (0.3, 0.2)])
def test_oversampled_cluster_matches_the_random_wire_model(k, v1, v2):
    """§6.4: "create k (say 10) times more intersection points than needed and then have
    each output wire OR k of these points together".  Each bundle's M wires go to k * M
    OR nodes (every wire to k of them, randomly and independently for the two bundles);
    output wire j ORs k nodes drawn at random.  The active fraction is 1 - (1 - v)^k with
    v = v1 + v2 - v1 v2 (k independent nodes each active with v), as the graded node has it."""
    rng = np.random.default_rng([2026, RNG_COMPONENT, 200 + k + int(v1 * 100) + int(v2 * 1000)])
    a = rng.permutation(np.arange(M) < round(v1 * M))
    b = rng.permutation(np.arange(M) < round(v2 * M))
    nodes = np.tile(a, k)[rng.permutation(k * M)] | np.tile(b, k)[rng.permutation(k * M)]
    out = nodes[rng.permutation(k * M)].reshape(M, k).any(axis=1).mean()
    t = GradedT(15)
    q1, q2 = round(v1 * ONE), round(v2 * ONE)
    got = G.cluster([q1, q2], t, k) / ONE
    closed = 1 - ((1 - v1) * (1 - v2)) ** k
    assert abs(got - closed) <= k * 2 / ONE  # k floored products
    assert abs(out - closed) <= _tolerance(closed), (out, closed)
    if k == 10 and v1 + v2 < 0.1:  # small inputs: the sum, amplified k times (the full range used)
        assert got == pytest.approx(k * (v1 + v2), rel=0.35)


SRC_OVERSAMPLE = """
circuit oversample
sensor a : u8
sensor b : u8
type Steer = graded[12] { left, right }
actuator urge : graded idle 0
actuator steer : Steer idle 0
module p -> urge {
  output frac(a, 255)
}
module q -> urge {
  output frac(b, 255)
}
module l -> steer {
  output Steer(frac(a, 255), frac(b, 255))
}
module r -> steer {
  when b > 100
  output right(frac(b, 510))
}
urge <- augment(p, q, oversample 10)
steer <- augment(l, r, oversample 3)
"""


def test_oversampled_cluster_in_a_circuit(backend):
    """The option on every backend, against herbertc/graded.py: a strength and a dual bundle
    (each bundle oversampled on its own)."""
    c = compile_text(SRC_OVERSAMPLE, "oversample")
    seq = [{"a": a, "b": b} for a, b in ((0, 0), (10, 20), (100, 50), (255, 0), (30, 200), (3, 101))]
    r = run(c, seq, backend)
    dual = GradedT(12, "Steer", ("left", "right"))
    for t, inp in enumerate(seq):
        p, q = G.frac(inp["a"], 255, 15), G.frac(inp["b"], 255, 15)
        assert r.raw("urge", t) == G.cluster([p, q], GradedT(15), 10), t
        l = G.pack(G.frac(inp["a"], 255, 12), G.frac(inp["b"], 255, 12), 12)
        rr = G.pack(0, G.frac(inp["b"], 510, 12), 12) if inp["b"] > 100 else 0
        assert r.raw("steer", t) == G.cluster([l, rr], dual, 3), t
    assert r.raw("urge", 1) > G.cluster([G.frac(10, 255, 15), G.frac(20, 255, 15)], GradedT(15))


# ------------------------------------------------------------------ figure 6-2 as the limit
SRC62 = """
circuit graded62
type Steer = graded[1] { left, right }
sensor c1 : u8
sensor c2 : u8
actuator steer : Steer idle 0
module l1 -> steer {
  output Steer(if c1 >= 2 then 1 else 0, if c1 % 2 == 1 then 1 else 0)
}
module l2 -> steer {
  output Steer(if c2 >= 2 then 1 else 0, if c2 % 2 == 1 then 1 else 0)
}
steer <- l2 > l1
"""


def test_two_wire_case_is_the_limit_of_the_valve(backend):
    """With one wire per bundle (strengths 0 or 1) the valve is figure 6-2's gate network:
    L = L2 or (L1 and not R2), R = R2 or (R1 and not L2), over all 16 pairs."""
    c = compile_text(SRC62, "graded62")
    pairs = list(itertools.product(range(4), range(4)))
    r = run(c, [{"c1": a, "c2": b} for a, b in pairs], backend)
    for t, (a, b) in enumerate(pairs):
        l1, r1, l2, r2 = a >> 1, a & 1, b >> 1, b & 1
        want = (int(l2 or (l1 and not r2)), int(r2 or (r1 and not l2)))
        assert r.at("steer", t) == f"{want[0] * 2}:{want[1] * 2}", (t, a, b)


SRC = """
circuit valves
clock 10 Hz
sensor near : u8
sensor far : u8
type Steer = graded { left, right }
actuator steer : Steer idle 0
actuator urge : graded idle 0
module hug -> steer {
  output right(frac(far, 255))
}
module veer -> steer, urge {
  when near > 10
  output steer = left(0.5 * frac(near, 100))
  output urge = 1 - frac(near, 255)
}
module calm -> urge {
  output 0.25
}
module brake -> urge {
  when far > 200
  output strength(Steer(0.5, 0.25))
}
steer <- veer > hug
urge <- inhibit(brake, augment(veer, calm))
"""


def test_valve_chain_in_a_circuit(backend):
    c = compile_text(SRC, "valves")
    seq = [{"near": 0, "far": 0}, {"near": 50, "far": 255}, {"near": 5, "far": 255}, {"near": 200, "far": 100}]
    r = run(c, seq, backend)
    # tick 1: veer left 0.25 over hug right 1: L = 0.25, R = 1 (1 - 0.25)
    assert r.at("steer", 1) == f"{ONE // 4}:{3 * ONE // 4}"
    assert r.at("steer", 2) == f"0:{ONE}"  # veer silent: hug alone
    assert r.raw("urge", 0) == ONE // 4  # calm alone
    veer = ONE - G.frac(50, 255, 15)
    assert r.raw("urge", 1) == G.inhibit(3 * ONE // 4, GradedT(), G.cluster([veer, ONE // 4], GradedT()), GradedT())
    assert r.at("steer.winner", 1) == "veer+hug"


# ------------------------------------------------------------------ the peak-follower mode memory
SRC_PEAK = """
circuit peak
clock 10 Hz
sensor light : u8
sensor dark : bit
actuator urge : graded idle 0
module seek -> urge {
  mode peak for 1 s set when frac(light, 200) clear when dark
  when mode > 0
  output mode
}
"""


def test_peak_follower_rises_at_once_and_ramps_down(backend):
    """§6.4: the mode memory follows a rise of the utility on the next tick (a register) and,
    after a local maximum, ramps down by ONE / D per tick (D = 10 ticks: 3276 counts of 32768)."""
    c = compile_text(SRC_PEAK, "peak")
    lights = [0, 100, 200, 50, 50, 50, 50, 50, 150, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
    seq = [{"light": v, "dark": 0} for v in lights] + [{"light": 200, "dark": 1}, {"light": 0, "dark": 0}]
    r = run(c, seq, backend)
    mode = [r.raw("seek.mode", t) for t in range(len(seq))]
    want, m = [], 0
    for inp in seq:  # the specification, written out: max(u, m - ONE // 10), 0 when cleared
        want.append(m)
        u = G.frac(inp["light"], 200, 15)
        m = 0 if inp["dark"] else max(u, m - ONE // 10, 0)
    assert mode == want
    assert mode[:5] == [0, 0, ONE // 2, ONE, ONE - 3276]  # rises at once to the peak, then ramps from it
    assert r.raw("seek.mode", len(seq) - 1) == 0  # the satisfaction clause clears it
    assert r.present("seek")[0] == 2  # applicable while its conviction is above 0


def test_fmt_keeps_graded_syntax():
    """`herbertc fmt` lays out graded types, fractions, peak memories and valve calls, and
    its output is a fixed point (the formatter itself refuses to change any token)."""
    from herbertc.fmt import format_text
    src = SRC + "\n" + SRC_PEAK.replace("circuit peak\nclock 10 Hz\n", "").replace("urge", "urge2").replace(
        "sensor light : u8\nsensor dark : bit\n", "sensor light : u8\nsensor dark : bit\n")
    once = format_text(src)
    assert format_text(once) == once
    for piece in ("type Steer = graded { left, right }", "output 0.25", "mode peak for 1 s set when frac(light, 200)",
                  "urge <- inhibit(brake, augment(veer, calm))"):
        assert piece in once, piece


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler on this machine (install gcc)")
def test_standalone_trace_prints_dual_bundles_as_python_does(tmp_path):
    """The standalone C program's `--trace` writes a dual bundle as L:R, byte for byte the
    Python backend's CSV (a random circuit found it printing the raw word)."""
    import subprocess
    from herbertc.backend_c.build import find_compiler
    from herbertc.backend_c.emit import write_c
    from herbertc.backend_c.loader import CController
    from herbertc.interface_of import interface
    from herbertc.lower import lower
    from herbertc.runtime.stimulus import fields_of
    from strategies import csv_text, run_backend, stimulus_csv
    c = compile_text(SRC, "valves")
    write_c(lower(c), str(tmp_path), standalone=True, sources=["valves.hb"])
    r = subprocess.run([find_compiler(), "-std=c99", "-o", "prog", *sorted(p.name for p in tmp_path.glob("*.c"))],
                       cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    seq = [{"near": 0, "far": 0}, {"near": 50, "far": 255}, {"near": 5, "far": 255}, {"near": 200, "far": 100}]
    stdin = stimulus_csv(list(enumerate(seq)), fields_of(interface(c)))
    out = subprocess.run([str(tmp_path / "prog"), "--trace"], input=stdin, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    _, rows = run_backend(c, "py", seq)
    want = csv_text(CController(c).columns, rows)
    assert ":" in want.splitlines()[2]  # the case under test: a dual bundle column in the trace
    assert out.stdout == want
