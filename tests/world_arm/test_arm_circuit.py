"""circuits/arm.hb and circuits/swivel.hb driving the simulated arm, hand and base: the
narrative of TR 1151 §3.4-3.7, followed tick by tick on every backend.

  * OVER then EXTEND bring the can between the fingers (§3.4);
  * STOP freezes the arm on the beam's edge, and HOIST and HOME haul the can in (§3.5);
  * behind a barrier SURFACE times out and DESCEND takes over; the IRs then pick up the
    can (figure 3-16);
  * after a deposit UNCRASH clears the finger beam (§3.4);
  * a hand that missed the table's edge is backed off its side by UNCRASH (over EXTEND)
    and hops back onto the top (§3.7, figure 3-15);
  * OVER raises the hand until no IR sees the can, so the palm clears its top;
  * BACK drives briefly, and the next approach goes on through the one-IR band until
    both IRs see the can (§3.4);
  * TWIST turns the base once and QUENCH prevents the back-swing (§3.6); without QUENCH
    the base swings back.
"""
from __future__ import annotations

import dataclasses
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/helpers.py

from arm_helpers import TABLE_H, can_at, table  # noqa: E402
from helpers import CIRCUITS, compile_path  # noqa: E402

from herbertc.runtime.binding import load_binding  # noqa: E402
from herbertc.runtime.cosim import run  # noqa: E402
from herbertc.runtime.world_run import WorldController  # noqa: E402
from herbertc.world.scenario import load_scenario  # noqa: E402
from herbertc.world.solids import INCH  # noqa: E402
from herbertc.world.workspace import HandWorld  # noqa: E402

SCENARIOS = Path(__file__).resolve().parents[2] / "world" / "scenarios"
SWIVEL = CIRCUITS / "swivel.hb"


@dataclasses.dataclass
class Ticks:
    """Per controller tick: time, the inputs the circuit saw, who drove each actuator,
    the base's heading (deg), and the body columns of the trajectory."""

    t: np.ndarray
    inputs: list[dict]
    arm: list[str]
    rotate: list[str]
    heading: np.ndarray
    rows: list[dict]
    cans: list

    def first(self, pred, after: float = 0.0) -> int:
        return next(i for i in range(len(self.t)) if self.t[i] >= after and pred(i))

    def hand_u(self, i: int) -> float:
        r = self.rows[i]
        return r["tip_x_m"] - r["x_m"] - 9 * INCH  # the robot faces +x from the origin


def _run(sc, backend: str, seconds: float, kill: tuple[str, ...] = (), params: dict[str, str] | None = None) -> Ticks:
    ctl = WorldController(compile_path(SWIVEL, params), backend, set(kill))
    seen: list = []
    r = run(sc, ctl, duration=seconds, progress=False,
            on_tick=lambda k: seen.append((k.time, dict(k.inputs), dict(k.drivers or {}), k.pose[2])))
    rows = [dict(zip(r.columns, row)) for row in r.rows]
    return Ticks(np.array([s[0] for s in seen]), [s[1] for s in seen], [s[2]["arm"] for s in seen],
                 [s[2]["rotate"] for s in seen], np.degrees([s[3] for s in seen]), rows, r.cans)


@lru_cache(maxsize=None)
def nominal(backend: str) -> Ticks:
    return _run(load_scenario(SCENARIOS / "arm-nominal.toml"), backend, 62.0)


@lru_cache(maxsize=None)
def barrier(backend: str) -> Ticks:
    """arm-barrier as its scenario file stands the can (25" out), SURFACE's watchdog at the
    previous 3 s: with this pass's 4 s the hand descends 1.1" further on, onto the can's
    near side, and knocks it over (docs/arm.md, *Not done*)."""
    return _run(load_scenario(SCENARIOS / "arm-barrier.toml"), backend, 36.0, params={"surface.watchdog": "3s"})


@lru_cache(maxsize=None)
def offset(backend: str, kill: tuple[str, ...] = (), w_in: float = -1.5) -> Ticks:
    """The can `w_in` to the left of the arm's plane (default 1.5" to the right: swivel's
    hardest offset)."""
    sc = load_scenario(SCENARIOS / "arm-nominal.toml")
    (c,) = sc.cans
    sc.cans = [dataclasses.replace(c, at=(c.at[0], w_in * INCH))]
    sc._static = None
    return _run(sc, backend, 40.0 if kill or w_in != -1.5 else 31.0, kill)


def test_over_then_extend_bring_the_can_between_the_fingers(backend):
    k = nominal(backend)
    i_over = k.first(lambda i: k.arm[i] == "over")
    assert k.inputs[i_over]["ir_left"] and k.inputs[i_over]["ir_right"]  # both IRs: an obstacle
    assert k.arm[i_over - 1] == "descend"                                   # met on the way down
    i_ext = k.first(lambda i: k.arm[i] == "extend", after=k.t[i_over])
    z_over, z_ext = k.rows[i_over]["tip_z_m"], k.rows[i_ext]["tip_z_m"]
    assert z_ext > z_over                                                 # OVER raised the hand first
    assert not (k.inputs[i_ext]["ir_left"] and k.inputs[i_ext]["ir_right"])  # until the signal went
    i_beam = k.first(lambda i: k.inputs[i]["beam"], after=k.t[i_ext])
    assert set(k.arm[i_ext:i_beam]) <= {"extend", "over"}                  # EXTEND drove it out ...
    assert k.hand_u(i_beam) - k.hand_u(i_ext) > 2.0 * INCH                 # ... beyond the IRs' last sighting
    can_u = k.rows[i_beam]["near_u_m"]
    assert abs(can_u - k.hand_u(i_beam)) < 1.375 * INCH                    # the can is between the fingers


def test_stop_freezes_on_the_beam_edge_and_home_hauls_the_can_in(backend):
    k = nominal(backend)
    i_beam = k.first(lambda i: k.inputs[i]["beam"])
    assert k.arm[i_beam + 1] == "stop"                                     # the rising edge locks the arm
    i_hoist = k.first(lambda i: k.arm[i] == "hoist", after=k.t[i_beam])
    frozen = range(i_beam + 1, i_hoist)
    assert all(k.arm[i] == "stop" for i in frozen) and k.t[i_hoist] - k.t[i_beam] > 5.0
    us = [k.hand_u(i) for i in frozen[20:]]
    assert max(us) - min(us) < 0.1 * INCH                                  # the hand stands still ...
    assert k.rows[i_hoist]["holding"] == "can"                             # ... while GRAB closes on the can
    assert k.inputs[i_hoist]["arm_stopped"]                                # the motion predicate saw the stop
    i_home = k.first(lambda i: k.arm[i] == "home", after=k.t[i_hoist])
    assert k.rows[i_home]["tip_z_m"] > 37 * INCH                           # HOIST lifted the can up ...
    assert k.hand_u(i_home) < 14 * INCH                                    # ... and back out of the workspace
    assert k.inputs[-1]["in_yard"] and k.rows[-1]["holding"] == "can"      # HOME parked it, can in hand


def test_surface_times_out_behind_the_barrier_and_descend_takes_over(backend):
    k = barrier(backend)
    book_top = TABLE_H + 3 * INCH
    bounces = [i for i in range(1, len(k.t)) if k.arm[i] == "bounce" and k.arm[i - 1] != "bounce"]
    assert len(bounces) >= 2                                               # it hops across the book
    assert all(abs(k.rows[i]["tip_z_m"] - book_top) < 0.3 * INCH for i in bounces)
    i_desc = k.first(lambda i: k.arm[i] == "descend", after=k.t[bounces[-1]])
    last_tip = max(i for i in range(i_desc) if k.inputs[i]["tips"])
    assert 2.9 < k.t[i_desc] - k.t[last_tip] < 3.3                        # SURFACE's 3 s watchdog ran out
    assert k.hand_u(i_desc) > 18 * INCH                                    # beyond the book's far edge
    i_ir = k.first(lambda i: k.inputs[i]["ir_left"] or k.inputs[i]["ir_right"], after=k.t[i_desc])
    assert k.rows[i_ir]["tip_z_m"] < book_top                             # picked up while descending
    i_beam = k.first(lambda i: k.inputs[i]["beam"], after=k.t[i_ir])
    assert k.rows[-1]["holding"] == "can" and k.t[i_beam] < 36.0


@lru_cache(maxsize=None)
def edge(backend: str) -> Ticks:
    """arm-edge with the can of held-out grope trial 25 (21.7" out, 0.3" right of the plane),
    BACK and SURFACE as in the previous pass (`back.follow=1`, 3 s): with this pass's
    brief BACK the hand goes on over the table's top at once and never comes down beside
    its side (the can grasped at 35.6 s), so the table's side needs the earlier readings."""
    from herbertc.experiment import arm
    from herbertc.experiment.seeding import trial_seed
    return _run(arm.placed_scenario("arm-edge.toml", trial_seed(0, "grope", 25)), backend, 44.0,
                params={"back.follow": "1", "surface.watchdog": "3s"})


def test_uncrash_backs_the_hand_off_the_tables_side_and_it_hops_onto_the_top(backend):
    """"The crossed IRs notice the table and then, with the aid of the wrist switch, the
    hand navigates back onto the top surface" (§3.7).  UNCRASH is above EXTEND: while
    EXTEND still pursues the table's side it saw, the wrist backs the hand off and up."""
    k = edge(backend)
    table_edge = 17 * INCH  # arm-edge's near edge, beyond the body
    i_over = k.first(lambda i: k.arm[i] == "over" and k.rows[i]["tip_z_m"] < TABLE_H)
    assert k.inputs[i_over]["ir_left"] and k.inputs[i_over]["ir_right"]   # both IRs see the table's side
    assert k.hand_u(i_over) + 1.375 * INCH < table_edge + 0.2 * INCH       # the fingers short of its edge
    i_unc = k.first(lambda i: k.arm[i] == "uncrash", after=k.t[i_over])
    assert "extend" in k.arm[i_over:i_unc]                                  # EXTEND drove into the side ...
    assert k.inputs[i_unc]["wrist"] and not k.inputs[i_unc]["tips"]        # ... the wrist felt it
    assert k.t[i_unc] - k.t[i_over] < 5.0                                   # within EXTEND's 5 s: UNCRASH wins
    i_back = k.first(lambda i: k.arm[i] != "uncrash", after=k.t[i_unc])
    assert k.hand_u(i_back) < k.hand_u(i_unc) and k.rows[i_back]["tip_z_m"] > k.rows[i_unc]["tip_z_m"]
    i_beam = k.first(lambda i: k.inputs[i]["beam"], after=k.t[i_back])
    assert k.rows[i_beam]["tip_z_m"] > TABLE_H and k.hand_u(i_beam) > table_edge  # over the top, at the can
    assert k.rows[-1]["holding"] == "can"


@lru_cache(maxsize=None)
def edge_near(backend: str) -> Ticks:
    """arm-edge with the can of tuned grope trial 19 (19.0" out, 0.24" right of the
    plane): first seen by both IRs 0.5" in front of the fingers."""
    from herbertc.experiment import arm
    from herbertc.experiment.seeding import trial_seed
    return _run(arm.placed_scenario("arm-edge.toml", trial_seed(100, "grope", 19)), backend, 30.0)


def test_over_raises_until_the_ir_signal_disappears_and_the_palm_clears_the_cans_top(backend):
    """"OVER first raises the hand until the IR signal disappears, then EXTEND gains
    control" (§3.4): OVER goes on raising while one IR still sees the can, so the palm
    (3" above the tips) is above the can's top when EXTEND drives the hand in."""
    k = edge_near(backend)
    i_over = k.first(lambda i: k.arm[i] == "over")
    assert k.inputs[i_over]["ir_left"] and k.inputs[i_over]["ir_right"]
    i_ext = k.first(lambda i: k.arm[i] == "extend", after=k.t[i_over])
    one = [i for i in range(i_over, i_ext) if k.inputs[i]["ir_left"] != k.inputs[i]["ir_right"]]
    assert one and all(k.arm[i] == "over" for i in one)                    # one IR alone: OVER still raises
    assert not (k.inputs[i_ext]["ir_left"] or k.inputs[i_ext]["ir_right"])  # EXTEND once neither sees
    can_top = TABLE_H + 4.83 * INCH
    assert k.rows[i_ext]["tip_z_m"] + 3.0 * INCH > can_top                  # the palm is above the can's top
    i_beam = k.first(lambda i: k.inputs[i]["beam"], after=k.t[i_ext])
    assert set(k.arm[i_ext:i_beam]) == {"extend"}                           # straight in, between the fingers
    assert k.rows[-1]["holding"] == "can" and k.cans[0].upright             # grasped, not knocked over


@lru_cache(maxsize=None)
def far_one_ir(backend: str, follow: str) -> Ticks:
    """arm-nominal with the can of tuned grope trial 21 (`--seed 300`: 23.3" out, 0.3"
    right of the plane): skimming towards it, the left IR alone sees it first, 5.7" ahead."""
    from herbertc.experiment import arm
    from herbertc.experiment.seeding import trial_seed
    return _run(arm.placed_scenario("arm-nominal.toml", trial_seed(300, "grope", 21)), backend, 42.0,
                params={"back.follow": follow})


def test_back_drives_briefly_and_the_hand_goes_on_into_both_irs(backend):
    """BACK "briefly drives the hand backward and down" (§3.4): a pulse from the one-IR
    sighting's rising edge.  The next approach carries the hand through the one-IR band at
    the range's far edge (the same IR still on: no new edge) until both IRs see the can;
    OVER and EXTEND take it between the fingers.  With BACK acting while one IR sees
    (`back.follow=1`, the previous circuit) each approach is reversed in the band and the
    motion predicate ends the search: HOIST, no grasp."""
    k = far_one_ir(backend, "0")
    i_back = k.first(lambda i: k.arm[i] == "back")
    assert k.inputs[i_back]["ir_left"] and not k.inputs[i_back]["ir_right"]   # one IR: BACK
    assert k.arm[i_back - 1] == "surface"                                     # met while skimming
    i_over = k.first(lambda i: k.arm[i] == "over", after=k.t[i_back])
    assert k.inputs[i_over]["ir_left"] and k.inputs[i_over]["ir_right"]       # then both: OVER
    assert "hoist" not in k.arm[:i_over]                                       # before the search ended
    starts = [i for i in range(i_back, i_over) if k.arm[i] == "back" and k.arm[i - 1] != "back"]
    ends = [next(j for j in range(b, len(k.t)) if k.arm[j] != "back") for b in starts]
    assert all(k.t[e] - k.t[b] <= 0.51 for b, e in zip(starts, ends))           # each BACK brief: 500 ms
    k.first(lambda i: k.inputs[i]["beam"], after=k.t[i_over])                 # between the fingers
    assert k.rows[-1]["holding"] == "can"
    old = far_one_ir(backend, "1")
    i_hoist = old.first(lambda i: old.arm[i] == "hoist")
    assert "over" not in old.arm[:i_hoist] and not any(r["holding"] == "can" for r in old.rows)


def _deposit(backend: str) -> tuple[list, HandWorld]:
    """A can held 1" above the table; the arm's Local and Skim levels with the hand (Park
    and Path switched off, so nothing hauls it home): DIAGONAL sets it down."""
    hw = HandWorld([table(), can_at(20 * INCH)], seed=3)
    hw.place_hand((20.4 * INCH, TABLE_H + 1.0 * INCH))
    hw.step(1.5, "stop", 0b01)  # close on it
    hw.step(1.0, "up", 0b01)    # lift it clear
    assert hw.cans[0].grasped
    c = compile_path(CIRCUITS / "arm.hb")
    ctl = WorldController(c, backend, {"Park", "Path"})
    wiring = {k: v for k, v in load_binding().sensors.items() if k in {p.name for p in ctl.interface.sensors}}
    dt = 1.0 / float(c.clock_hz)
    from herbertc.world.arm import ARM_DIRECTIONS
    log = []
    for _ in range(int(25.0 / dt)):
        s = hw.sensors()
        out = ctl.step({k: s[v] for k, v in wiring.items()})
        d = ctl.drivers()
        hw.step(dt, ARM_DIRECTIONS[out["arm"]], out["hand"])
        log.append((hw.time, s, d["arm"], d["hand"], hw.cans[0].grasped))
    return log, hw


def test_uncrash_after_a_deposit_clears_the_finger_beam(backend):
    log, hw = _deposit(backend)
    i_diag = next(i for i, r in enumerate(log) if r[2] == "diagonal")
    i_wrist = next(i for i in range(i_diag, len(log)) if log[i][1]["hand.wrist"])
    assert log[i_wrist - 1][2] == "diagonal"                               # set down on the diagonal
    i_open = next(i for i in range(i_wrist, len(log)) if not log[i][4])
    assert log[i_open][3] == "deposit"                                     # DEPOSIT let go ...
    i_unc = next(i for i in range(i_wrist, len(log)) if log[i][2] == "uncrash")
    i_clear = next(i for i in range(i_unc, len(log)) if not log[i][1]["hand.beam"])
    assert all(log[i][2] == "uncrash" for i in range(i_unc, i_clear))     # UNCRASH backs off ...
    i_stop = next(i for i in range(i_clear, len(log)) if log[i][2] == "stop")
    assert log[i_stop][0] - log[i_clear][0] < 0.15                         # ... the falling edge: STOP
    assert not any(log[i][1]["hand.beam"] or log[i][4] for i in range(i_stop, len(log)))  # no regrasp
    can = hw.cans[0]
    assert can.upright and not can.grasped
    assert abs(can.body.position.y - can.height / 2 - TABLE_H) < 0.1 * INCH  # standing on the table


def test_twist_turns_once_and_quench_prevents_the_back_swing(backend):
    k = offset(backend)
    i_tw = k.first(lambda i: k.rotate[i] == "twist")
    assert k.inputs[i_tw]["ir_left"] and not k.inputs[i_tw]["ir_right"]    # the left IR: the can is right
    i_q = k.first(lambda i: k.rotate[i] == "quench", after=k.t[i_tw])
    later = [i for i in range(i_q, len(k.t))]
    assert any(k.inputs[i]["ir_right"] and not k.inputs[i]["ir_left"] for i in later)  # asymmetry reversed ...
    assert "twist" not in [k.rotate[i] for i in later]                      # ... and no turn back
    dh = k.heading[-1] - k.heading[0]
    assert -6.0 < ((dh + 180) % 360) - 180 < -3.0                          # one ~4 deg turn to the right
    assert k.rows[-1]["holding"] == "can"


def _turns(k: Ticks) -> list[str]:
    """The direction of each of TWIST's turns (rising edges of TWIST driving the base)."""
    return [k.rows[i]["cmd_rotate"] for i in range(1, len(k.t)) if k.rotate[i] == "twist" and k.rotate[i - 1] != "twist"]


def test_without_quench_the_base_swings_back(backend):
    """"Sometimes the robot still oscillates around the centerline" (§3.6): the can 1.2"
    to the right, one turn (4.1 deg, 2.1" at the hand) leaves it 0.9" to the left, seen by
    the other IR alone.  (With OVER raising until neither IR sees, the 1.5" can of the test
    above no longer swings back without QUENCH: the reversed sighting ends within TWIST's
    0.6 s.)"""
    assert _turns(offset(backend, w_in=-1.2)) == ["right"]                     # QUENCH: one turn
    k = offset(backend, ("quench",), w_in=-1.2)
    turns = _turns(k)
    assert turns[:2] == ["right", "left"] and len(turns) >= 2                  # turned, then turned back
    assert all(a != b for a, b in zip(turns, turns[1:]))                        # ... every turn reverses the last
