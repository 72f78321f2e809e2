"""--plot and --animate produce the pictures (checked by reading them back)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from herbertc.runtime.cosim import run
from herbertc.runtime.wander import Wander
from herbertc.world.plot import animate, main
from herbertc.world.scenario import load_scenario

DOOR = Path(__file__).resolve().parents[2] / "world" / "scenarios" / "door.toml"


def test_composite_plot_and_animation(tmp_path):
    csvs = []
    for seed in (1, 2):
        r = run(load_scenario(DOOR, seed=seed), Wander(), duration=8)
        csvs.append(tmp_path / f"run{seed}.csv")
        r.write_trajectory(csvs[-1])
    png = tmp_path / "map.png"
    assert main([str(DOOR), *map(str, csvs), "--plot", str(png)]) == 0
    with Image.open(png) as im:
        pixels = np.asarray(im.convert("RGB")).reshape(-1, 3)
        assert im.size[0] > 400 and len(np.unique(pixels, axis=0)) > 20  # a drawing, not a blank
    gif = tmp_path / "run.gif"
    frames = animate(load_scenario(DOOR, seed=1), csvs[0], gif, max_frames=6)
    with Image.open(gif) as im:
        assert frames == im.n_frames == 6
