"""The Python backend against py_trees on the hand controller (issue 16 item 6).

    pip install -e '.[bench]'      # py_trees: a benchmark dependency only
    python bench/pytrees.py [--ticks 20000] [--repeat 5]

The hand controller of figure 3-6 (circuits/hand.hb) written as a py_trees behaviour
tree, as one would write it there: a Sequence that reads the sensors, steps the two
monostables and the two held() timers, then arbitrates with a Selector in the circuit's
priority order (excess > crush > spread > deposit > grab > claw; crush and spread add
their wire to whatever the lower levels chose, as their one-wire suppressors do).  The
behaviours share a plain Python object (the cheapest way to pass data in py_trees; its
Blackboard costs more per access).  Both controllers are ticked with their inputs built
in the loop from the same arrays (hand's first stimulus, cycled), best of R.

Not modelled by the tree (the compiled circuit has them, TR 1151 §2): sensors sampled at
their own rates (9.8 / 14.3 Hz latches), the suppressor nodes' packet holds and the
actuator's expiry; the benchmark prints on how many ticks the two agree, so the tree
is shown to be the same controller but for those.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO / "bench"))

OPEN, CLOSE = 2, 1  # two-wire codes (first wire high): none 0, close 1, open 2, stay 3
LABELS = ("none", "close", "open", "stay")
LO, HI, HELD, DEPOSIT_HOLD, EXCESS_HOLD = 20, 60, 20, 100, 10  # hand.hb at 100 Hz


class Hand:
    """What the behaviours share: this tick's sensors, the timers and the command."""

    def __init__(self):
        self.beam = self.tips = self.wrist = self.force = 0
        self.deposit_mode = self.excess_mode = 0  # ticks left
        self.force_hi_for = self.force_lo_for = 0  # ticks held
        self.command = 0


def build_tree(hand: Hand):
    import py_trees
    from py_trees.common import Status
    S, F = Status.SUCCESS, Status.FAILURE

    class B(py_trees.behaviour.Behaviour):
        def __init__(self, name, fn):
            super().__init__(name)
            self.fn = fn

        def update(self):
            return S if self.fn(hand) else F

    def timers(h):
        if h.wrist or h.tips:
            h.deposit_mode = DEPOSIT_HOLD
        elif h.deposit_mode:
            h.deposit_mode -= 1
        if h.force > HI or h.force < -HI:
            h.excess_mode = EXCESS_HOLD
        elif h.excess_mode:
            h.excess_mode -= 1
        h.force_hi_for = h.force_hi_for + 1 if h.force > LO else 0
        h.force_lo_for = h.force_lo_for + 1 if h.force < -LO else 0
        return True

    def excess(h):
        if h.force > HI or h.force < -HI or h.excess_mode:
            h.command = OPEN if h.force > 0 else CLOSE
            return True
        return False

    def deposit(h):
        if h.wrist or h.tips or h.deposit_mode:
            h.command = OPEN
            return True
        return False

    def grab(h):
        h.command = CLOSE if h.beam else OPEN
        return True

    def claw(h):
        h.command = 3
        return True

    def crush(h):
        if h.force_hi_for > HELD:
            h.command |= OPEN
        return True

    def spread(h):
        if h.force_lo_for > HELD:
            h.command |= CLOSE
        return True

    Seq, Sel = py_trees.composites.Sequence, py_trees.composites.Selector
    grip = Sel("Grip", memory=False, children=[B("deposit", deposit), B("grab", grab), B("claw", claw)])
    lower = Seq("below excess", memory=False, children=[grip, B("crush", crush), B("spread", spread)])
    arbitrate = Sel("hand", memory=False, children=[B("excess", excess), lower])
    return Seq("tick", memory=False, children=[B("timers", timers), arbitrate])


def _version() -> str:
    from importlib.metadata import version
    return version("py_trees")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ticks", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args(argv)
    try:
        import py_trees
    except ImportError:
        raise SystemExit("py_trees is not installed: pip install -e '.[bench]'") from None
    from step import _best, bench_inputs

    from herbertc.driver import compile_file
    from herbertc.runtime.backends import make_controller
    c = compile_file(str(REPO / "circuits" / "hand.hb")).circuit
    rows = bench_inputs(c, a.ticks)
    beam, tips, wrist, force = ([r.get(k, 0) for r in rows] for k in ("beam", "tips", "wrist", "force"))
    ticks = range(a.ticks)

    hand = Hand()
    tree = build_tree(hand)
    tree.setup_with_descendants()

    def run_tree(out=None):
        h, tick = hand, tree.tick_once
        h.__init__()
        for t in ticks:
            h.beam, h.tips, h.wrist, h.force = beam[t], tips[t], wrist[t], force[t]
            tick()
            if out is not None:
                out.append(h.command)

    ctl = make_controller(c, "py")

    def run_py(out=None):
        ctl.reset()
        step = ctl.step
        for t in ticks:
            cmd = step({"beam": beam[t], "tips": tips[t], "wrist": wrist[t], "force": force[t]})
            if out is not None:
                out.append(cmd["hand"])

    got_tree: list = []
    got_py: list = []
    run_tree(got_tree)
    run_py(got_py)
    agree = sum(x == y for x, y in zip(got_tree, got_py))  # both two-wire codes
    t_tree = t_py = float("inf")
    for _ in range(a.repeat):  # interleaved
        t_tree = min(t_tree, _best(run_tree, 1))
        t_py = min(t_py, _best(run_py, 1))
    print(f"hand, {a.ticks} ticks, inputs built in the loop, best of {a.repeat} (interleaved); "
          f"py_trees {_version()}\n")
    print("| controller | ticks/s | µs/tick |\n|---|---:|---:|")
    print(f"| py_trees | {a.ticks / t_tree:,.0f} | {t_tree / a.ticks * 1e6:.2f} |")
    print(f"| herbertc --backend py (PyController.step: codes) | {a.ticks / t_py:,.0f} | {t_py / a.ticks * 1e6:.2f} |")
    print(f"| ratio py/py_trees | **{t_tree / t_py:.2f}x** | |\n")
    print(f"commands agree on {agree} of {a.ticks} ticks ({100 * agree / a.ticks:.1f}%)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
