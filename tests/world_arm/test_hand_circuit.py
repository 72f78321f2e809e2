"""circuits/hand.hb, compiled, driving the real gripper model (issue 6): the same checks
as the hand-written controller of test_hand_control.py, on every backend."""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # tests/helpers.py

from arm_helpers import TABLE_H, can_at, table  # noqa: E402
from helpers import CIRCUITS, compile_path  # noqa: E402

from herbertc.runtime.backends import make_controller  # noqa: E402
from herbertc.world.solids import INCH  # noqa: E402
from herbertc.world.workspace import HandWorld, run_hand_loop  # noqa: E402

WIRING = {"beam": "hand.beam", "tips": "hand.tips", "wrist": "hand.wrist", "force": "hand.force"}


class CompiledHand:
    """hand.hb at its 100 Hz clock; its own sensor declarations sample the devices."""

    def __init__(self, backend: str, disabled=()):
        c = compile_path(CIRCUITS / "hand.hb")
        self.dt = 1.0 / float(c.clock_hz)
        self.ctl = make_controller(c, backend, c.param_values, disabled)

    def __call__(self, s) -> int:
        return self.ctl.step({k: s[v] for k, v in WIRING.items()})["hand"]


def grasp_world(seed: int) -> HandWorld:
    hw = HandWorld([table(), can_at(20 * INCH, 0.3 * INCH)], (0.0, 0.0, 0.0), seed=seed)
    hw.place_hand((20 * INCH, TABLE_H + 2.5 * INCH))
    return hw


def test_compiled_hand_grasps_and_holds_without_persistent_abs_force(backend):
    for seed in (1, 2):
        hw, ctl = grasp_world(seed), CompiledHand(backend)
        tr: list[dict[str, int]] = []
        run_hand_loop(hw, ctl, 10.0, tick=ctl.dt, trace=tr)
        assert hw.cans[0].grasped
        late = tr[len(tr) // 2:]
        assert any(r["hand.abs_force_hi"] for r in tr) or any(r["hand.force_hi"] for r in tr)
        assert sum(r["hand.abs_force_hi"] for r in late) < 0.05 * len(late)  # Cradle keeps it down
        assert sum(r["hand.force_hi"] for r in late) > 0.5 * len(late)       # still holding firmly


def test_without_cradle_the_force_stays_dangerously_high(backend):
    hw, ctl = grasp_world(1), CompiledHand(backend, disabled={"Cradle"})
    tr: list[dict[str, int]] = []
    run_hand_loop(hw, ctl, 10.0, tick=ctl.dt, trace=tr)
    late = tr[len(tr) // 2:]
    assert sum(r["hand.abs_force_hi"] for r in late) > 0.9 * len(late)


def test_compiled_hand_opens_when_pressed_down_on_the_table(backend):
    hw = HandWorld([table()], (0.0, 0.0, 0.0), seed=4)
    hw.place_hand((20 * INCH, TABLE_H + 1.5 * INCH))
    for _ in range(30):  # start closed, as after an empty grab
        hw.step(0.1, "stop", 0b01)
    sep_closed = hw.sensors()["hand.sep"]
    ctl = CompiledHand(backend)
    tr: list[dict[str, int]] = []
    run_hand_loop(hw, ctl, 4.0, arm_command="down", tick=ctl.dt, trace=tr)
    touched = [i for i, r in enumerate(tr) if r["hand.tip"]]
    assert touched, "the hand never reached the table"
    t = touched[0]
    # DEPOSIT opens the hand ...
    assert all(r["cmd"] == 0b10 for r in tr[t:t + 30])
    # ... fully, and it stays open through DEPOSIT's second (at the outer stops EXCESS
    # may briefly reverse to relieve the servo force, figure 3-7, without closing it)
    assert sep_closed < 10
    assert all(r["hand.sep"] >= 64 for r in tr[t + 40:t + 100])
