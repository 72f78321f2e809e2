"""The hand controller of figure 3-6, explored from Python (a notebook as a script).

Cells are marked `# %%`: VS Code and Jupyter (jupytext) run them one by one; `python
examples/hand.py [OUTDIR]` runs them all and writes the figures into OUTDIR (default:
the current directory).  The test suite runs it (tests/test_examples.py), and runs it
from an installed wheel (tests/test_wheel.py).
"""
# %% Load the circuit: checked and compiled, or a CircuitError with every diagnostic
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import herbertc  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent  # the repository: circuits/ and their stimuli
OUT = Path(sys.argv[1]) if len(sys.argv) > 1 else Path.cwd()
OUT.mkdir(parents=True, exist_ok=True)

hand = herbertc.load(ROOT / "circuits/hand.hb")
print(hand, "levels:", [lv.name for lv in hand.info.levels])

# %% Simulate the grasp stimulus: a can breaks the beam, the fingers close, the force rises
run = hand.simulate(ROOT / "circuits/stimuli/hand-grasp.toml")
print(run, "final:", run.final)

# %% Plot two wires against time: the force the fingers feel and the hand's command
fig, ax = plt.subplots(figsize=(9, 3))
run.plot("force", "hand", ax=ax)
fig.tight_layout()
fig.savefig(OUT / "hand-force.png")
print("wrote", OUT / "hand-force.png")

# %% The winner per tick: which module's command the hand obeys, as runs of ticks
winner = run.winner("hand")
phase_at = {start: name for name, start in run.phases}
start = 0
print(f"{'ticks':>11}  {'phase':<10} winner")
for t in range(1, len(winner) + 1):
    if t == len(winner) or winner[t] != winner[start]:
        phase = next((phase_at[s] for s in sorted(phase_at, reverse=True) if s <= start), "")
        print(f"{start:>4} – {t - 1:<4}  {phase:<10} {winner[start] or '(none)'}")
        start = t

# %% Sweep one parameter: how long DEPOSIT holds the hand open after the can is set down
print(f"\n{'deposit.hold':>12}  ticks DEPOSIT wins")
holds = ["0.25s", "0.5s", "1s", "1.5s", "2s"]
won = []
for hold in holds:
    r = herbertc.load(ROOT / "circuits/hand.hb", params={"deposit.hold": hold}) \
        .simulate(ROOT / "circuits/stimuli/hand-deposit.toml")
    won.append(int(np.sum(r.winner("hand") == "deposit")))
    print(f"{hold:>12}  {won[-1]}")
fig, ax = plt.subplots(figsize=(5, 3))
ax.plot([float(h.rstrip("s")) for h in holds], won, marker="o")
ax.set_xlabel("deposit.hold (s)")
ax.set_ylabel("ticks DEPOSIT wins")
fig.tight_layout()
fig.savefig(OUT / "hand-sweep.png")
print("wrote", OUT / "hand-sweep.png")
