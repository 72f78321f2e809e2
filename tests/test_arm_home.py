"""HOME's and HOIST's trigger (circuits/arm.hb): "the decision to retract is based on the
special motion predicate which is updated every 5 seconds or so ... After a valid stop is
detected, we allow the arm about a minute to reach home" (TR 1151 §3.5).  A stop is
detected when an update finds the hand stopped -- the predicate's rise -- not whenever a
predicate left true by a long park is still true as ENGARDE lifts the hand out of its home
zone.  `-P home.update=0` keeps the level reading.  Every backend."""
from __future__ import annotations

from functools import lru_cache

from helpers import CIRCUITS, compile_path, piecewise, run

HZ = 100


@lru_cache(maxsize=None)
def arm(**params):
    return compile_path(CIRCUITS / "arm.hb", params or None)


def _active(r, module: str, n: int) -> list[bool]:
    return [r.raw(module, k) is not None for k in range(n)]


def _leaving_a_long_park(c, backend) -> dict[str, list[bool]]:
    """Parked for 10 s (the predicate true: the hand has not moved), then the hand leaves
    its home zone at 10 s; the next update (12 s) finds it moving."""
    n = 20 * HZ
    r = run(c, piecewise(n, {0: {"at_home": 1, "arm_stopped": 1, "sep": 68},
                             10 * HZ: {"at_home": 0}, 12 * HZ: {"arm_stopped": 0}}), backend)
    return {m: _active(r, m, n) for m in ("home", "hoist")}


def test_a_stale_stop_from_the_park_does_not_send_the_hand_home(backend):
    got = _leaving_a_long_park(arm(), backend)
    assert not any(got["home"]) and not any(got["hoist"])


def test_the_level_reading_is_kept_as_a_parameter(backend):
    got = _leaving_a_long_park(arm(**{"home.update": "0", "hoist.update": "0"}), backend)
    assert any(got["home"][10 * HZ:12 * HZ]) or any(got["hoist"][10 * HZ:12 * HZ])


def test_a_stop_away_from_home_sends_it_home(backend):
    """The hand out and moving (predicate false), then an update finds it stopped."""
    n = 12 * HZ
    r = run(arm(), piecewise(n, {0: {"at_home": 0, "arm_stopped": 0, "sep": 68},
                                 5 * HZ: {"arm_stopped": 1}}), backend)
    hoist, home = _active(r, "hoist", n), _active(r, "home", n)
    assert not any(hoist[:5 * HZ]) and not any(home[:5 * HZ])
    assert any(hoist[5 * HZ:5 * HZ + 2]) or any(home[5 * HZ:5 * HZ + 2])
    assert all(a or b for a, b in zip(hoist[6 * HZ:], home[6 * HZ:]))  # the minute runs
