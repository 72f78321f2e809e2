"""Pictures a newcomer can read without the source (issue 17 point 7): `diff -o` and the
striper image carry a legend; the animation's text never lies over the map."""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOOR = ROOT / "world" / "scenarios" / "door.toml"


def test_diff_drawing_has_a_legend(tmp_path: Path):
    from herbertc.cli import main
    out = tmp_path / "diff.dot"
    assert main(["diff", str(ROOT / "circuits" / "snail.hb"), str(ROOT / "circuits" / "hand.hb"), "-o", str(out)]) == 1
    dot = out.read_text()
    legend = next(line for line in dot.splitlines() if line.strip().startswith('"legend"'))
    for word, colour in (("added", "#d5f5e3"), ("removed", "#fdedec"), ("changed", "#fdebd0"), ("unchanged", "white")):
        assert word in legend and colour in legend, (word, legend)


def test_a_single_circuit_diagram_has_no_diff_legend():
    from herbertc.diagram import circuit_dot
    from herbertc.driver import compile_file
    assert '"legend"' not in circuit_dot(compile_file(str(ROOT / "circuits" / "snail.hb")).circuit)


def test_striper_image_has_a_legend():
    import matplotlib.pyplot as plt

    from herbertc.world.lovp import find_cans
    from herbertc.world.scenario import load_scenario
    from herbertc.world.striper import sweep
    from herbertc.world.striper_image import draw_report
    disparity = sweep(load_scenario(ROOT / "world" / "scenarios" / "bench.toml").solids(0.0), (0.0, 0.0, 0.0), seed=3)
    fig, ax = plt.subplots()
    draw_report(ax, disparity, find_cans(disparity))
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    plt.close(fig)
    assert texts == ["no return", "return (darker = nearer)", "rejected candidate (arch)", "chosen can (bar)"]


def test_animation_text_stays_off_the_map(tmp_path: Path, monkeypatch):
    """Draw frames as the GIF writer would and compare the text's box with the map's."""
    import herbertc.world.plot as P
    from herbertc.cli import main
    run = tmp_path / "run.csv"
    assert main(["simulate", str(ROOT / "circuits" / "navigation.hb"), "--world", str(DOOR), "--seconds", "1",
                 "--trajectory", str(run)]) == 0
    boxes = []

    class Recorder:
        def __init__(self, fig, update, frames, blit):
            self.fig, self.update, self.frames = fig, update, frames

        def save(self, out, writer):
            renderer = self.fig.canvas.get_renderer()
            for k in (0, self.frames - 1):
                self.update(k)
                self.fig.canvas.draw()
                ax = self.fig.axes[0]
                text = self.fig.texts[0]
                boxes.append((text.get_window_extent(renderer), ax.get_window_extent(renderer), text.get_text()))

    monkeypatch.setattr(P, "FuncAnimation", Recorder)
    P.animate(P.load_scenario(DOOR, seed=1), run, tmp_path / "a.gif", max_frames=5)
    assert len(boxes) == 2
    for text, axes, s in boxes:
        assert "translate" in s and "t=" in s  # who drives each actuator is shown
        assert text.y0 >= axes.y1, (text, axes)  # entirely above the map's frame
