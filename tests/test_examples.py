"""examples/: every script runs and shows what its docstring promises."""
from __future__ import annotations

import subprocess
import sys

from helpers import ROOT


def test_hand_notebook_script(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples/hand.py"), str(tmp_path)], capture_output=True, text=True,
                       cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stderr
    out = r.stdout
    for png in ("hand-force.png", "hand-sweep.png"):
        assert (tmp_path / png).read_bytes()[:4] == b"\x89PNG"
    assert "crush+grab" in out and "excess" in out  # the winner per tick, as runs
    sweep = [int(line.split()[1]) for line in out.splitlines() if line.strip().endswith(tuple("0123456789"))
             and line.strip().split()[0].endswith("s")]
    assert len(sweep) == 5 and sweep == sorted(sweep) and sweep[0] < sweep[-1]  # a longer hold wins longer
