"""TR 1151's timing diagrams as asserted traces: figure 2-2 (inhibition vs suppression of
packet streams), figure 2-4 (the retriggerable monostable, with and without its
satisfaction reset) and figure 2-6 (Brooks' packet-model lock-out vs the signal model)."""
from __future__ import annotations

from helpers import compile_text, piecewise, run

FIG_2_2 = """
circuit fig22
clock 100 Hz
sensor dominant_on : bit
type Cmd = enum { idle, mine, theirs }
actuator inhibited : Cmd idle idle
actuator suppressed : Cmd idle idle
# ~10 packets a second, as on Herbert's serial lines; the inferior's are out of phase
module dom_i -> inhibited { when dominant_on  output mine  packets every 100 ms }
module inf_i -> inhibited { output theirs  packets every 100 ms phase 50 ms }
module dom_s -> suppressed { when dominant_on  output mine  packets every 100 ms }
module inf_s -> suppressed { output theirs  packets every 100 ms phase 50 ms }
inhibited <- inhibit(dom_i, inf_i, hold 120 ms)
suppressed <- dom_s > inf_s hold 120 ms
"""


def test_figure_2_2_inhibition_and_suppression(backend):
    c = compile_text(FIG_2_2, "fig22")
    r = run(c, piecewise(600, {0: {"dominant_on": 0}, 200: {"dominant_on": 1}, 400: {"dominant_on": 0}}), backend)
    inh, sup = "inhibited.I_dom_i", "suppressed.S_dom_s"
    dom = r.present("dom_s")
    assert dom == list(range(200, 400, 10))  # the dominant's stream (top line)
    # before the dominant speaks, both nodes pass the inferior's packets (second line)
    assert r.present(inh)[:2] == [5, 15] and r.present(sup)[:2] == [5, 15]
    window = range(200, 390 + 12)  # the dominant's packets, then its hold time
    # inhibition: nothing gets through (third line)
    assert not [t for t in r.present(inh) if t in window]
    # suppression: the dominant's packets substitute for the inferior's (fourth line)
    assert [t for t in r.present(sup) if t in window] == dom
    assert all(r.at(sup, t) == "mine" for t in dom)
    # after the hold expires the inferior's packets pass again, unaltered
    after = [t for t in r.present(sup) if t >= 402]
    assert after[0] == 405 and r.at(sup, 405) == "theirs"
    assert [t for t in r.present(inh) if t >= 402][0] == 405


FIG_2_4 = """
circuit fig24
clock 100 Hz
sensor trigger : bit
sensor goal : bit
monostable plain for 200 ms set when trigger
monostable satisfied for 200 ms set when trigger clear when goal
type Cmd = enum { rest, act }
actuator a : Cmd idle rest
actuator b : Cmd idle rest
module m1 -> a { when plain  output act }
module m2 -> b { when satisfied  output act }
"""


def test_figure_2_4_retriggerable_monostable(backend):
    c = compile_text(FIG_2_4, "fig24")
    changes = {0: {"trigger": 0, "goal": 0},
               10: {"trigger": 1}, 13: {"trigger": 0},   # a short trigger
               25: {"trigger": 1}, 26: {"trigger": 0},   # retriggered before it timed out
               100: {"trigger": 1}, 140: {"trigger": 0},  # a long trigger
               150: {"goal": 1}, 151: {"goal": 0}}       # the goal is achieved
    r = run(c, piecewise(300, changes), backend)
    plain = [int(v) for v in r.series("plain")]
    sat = [int(v) for v in r.series("satisfied")]
    # a register: it rises the tick after its input, and stays on while the input is on
    assert plain[10] == 0 and plain[11] == 1
    # retriggered at 25: it resets itself 20 ticks (200 ms) after the input was last high
    assert all(plain[11:46]) and plain[46] == 0
    # the long trigger holds it on throughout, then 200 ms more
    assert plain[100] == 0 and all(plain[101:160]) and plain[160] == 0
    # with a satisfaction predicate the mode bit is cleared as soon as the goal is seen
    assert sat[:150] == plain[:150]
    assert sat[150] == 1 and sat[151] == 0 and plain[151] == 1
    # the monostable gates the module's applicability
    assert r.present("m1") == [t for t in range(300) if plain[t]]


FIG_2_6 = """
circuit fig26
clock 100 Hz
sensor m1_go : bit
sensor m2_go : bit
type Cmd = enum { none, first, second }
actuator packet_r : Cmd idle last    # a packet is a plan: the effector keeps doing it
actuator signal_r : Cmd idle none
# Brooks' packet model: one packet per event, and M1's packet seizes the node for 1 s
module p1 -> packet_r { when m1_go  output first  packets once }
module p2 -> packet_r { when m2_go  output second  packets once }
packet_r <- suppress(p1, p2, lock 1 s)
# the signal model: modules keep sending while applicable
module s1 -> signal_r { when m1_go  output first }
module s2 -> signal_r { when m2_go  output second }
signal_r <- s1 > s2
"""


def test_figure_2_6_packet_model_locks_out_the_inferior(backend):
    c = compile_text(FIG_2_6, "fig26")
    # M1 acts from 10 to 60; M2 wants control from 30 on
    r = run(c, piecewise(300, {0: {"m1_go": 0, "m2_go": 0}, 10: {"m1_go": 1}, 30: {"m2_go": 1}, 60: {"m1_go": 0}}), backend)
    # (a) packet model: M2's single packet arrives during M1's lock-out and is lost
    assert r.present("p2") == [30]
    assert r.present("packet_r.L_p1") == [10]
    assert all(r.at("packet_r", t) == "first" for t in range(10, 300))
    # (b) signal model: M2 is still sending when M1 lets go, so its request is served
    assert r.at("signal_r", 50) == "first"
    assert r.at("signal_r", 61) == "second"
    assert r.present("signal_r.S_s1")[-1] == 299


def test_lock_releases_after_its_time_constant(backend):
    c = compile_text(FIG_2_6, "fig26")
    r = run(c, piecewise(300, {0: {"m1_go": 0, "m2_go": 0}, 10: {"m1_go": 1}, 150: {"m2_go": 1}}), backend)
    assert r.present("packet_r.L_p1") == [10, 150]  # after 1 s (100 ticks) M2's packet gets through
    assert r.at("packet_r", 151) == "second"
