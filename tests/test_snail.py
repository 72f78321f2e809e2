"""The snail of figure 1-3 replays TR 1151's narrative (§1.2), on every backend."""
from __future__ import annotations

import pytest

from helpers import CIRCUITS, compile_path, run_stimulus

# phase -> (winning module, crawl command).  DARKER beats BRIGHT in air (crack-back),
# BRIGHT beats DARK when inverted under water (ceiling), STOP beats everything (dry).
EXPECTED = {
    "sand": ("dark", "away"),
    "rock-face": ("up", "up"),
    "notch": ("dark", "away"),
    "ceiling": ("bright", "toward"),
    "climb": ("up", "up"),
    "glare": ("darker", "halt"),
    "surface": ("up", "up"),
    "crack": ("darker", "away"),
    "crack-back": ("darker", "away"),
    "dry": ("stop", "halt"),
}
PRIORITY = ["stop", "darker", "bright", "dark", "up"]


@pytest.mark.parametrize("stim", ["snail-shore.toml", "snail-shore.csv"])
def test_snail_narrative(backend, stim):
    c = compile_path(CIRCUITS / "snail.hb")
    r, s = run_stimulus(c, CIRCUITS / "stimuli" / stim, backend, ticks=200)
    for i, (phase, (winner, command)) in enumerate(EXPECTED.items()):
        t = 20 * i + 10  # the middle of each 2 s phase (10 Hz)
        assert r.at("crawl", t) == command, (phase, t)
        # the winner sends a packet and nothing that dominates it does
        assert r.raw(winner, t) is not None, (phase, winner)
        for dom in PRIORITY[:PRIORITY.index(winner)]:
            assert r.raw(dom, t) is None, (phase, dom, "should be quiescent")


def test_snail_without_stop_wanders_off_when_dry(backend):
    """Killing STOP (one board switched off) degrades gracefully: the snail climbs on."""
    c = compile_path(CIRCUITS / "snail.hb")
    r, _ = run_stimulus(c, CIRCUITS / "stimuli" / "snail-shore.toml", backend, disabled={"stop"})
    assert r.at("crawl", 190) == "up"
