"""TR 1151 conformance items of issue 10 that are not figure 6-2 (tests/test_figure_6_2.py):
abs saturates, -P durations warn like the source, an imported file's clock is re-derived."""
from __future__ import annotations

import pytest

from herbertc.driver import compile_file
from herbertc.passes.context import Options

from helpers import CIRCUITS, c_backend_available, compile_path, compile_text, run

BACKENDS = ["ref", "py", pytest.param("c", marks=pytest.mark.skipif(c_backend_available() is not None,
                                                                    reason=str(c_backend_available())))]


@pytest.mark.parametrize("backend", BACKENDS)
def test_abs_saturates_at_the_most_negative_value(backend):
    c = compile_text("""
circuit absn
sensor x : s8
sensor y : s16
actuator a : u8 idle 0
actuator b : u16 idle 0
signal ax = abs(x)
signal ay = abs(y)
module m -> a { output u8(ax) }
module n -> b { output u16(ay) }
""")
    xs = [-128, -127, -1, 0, 1, 127]
    ys = [-32768, -32767, -5, 0, 5, 32767]
    r = run(c, [{"x": x, "y": y} for x, y in zip(xs, ys)], backend)
    assert r.series("ax") == ["127", "127", "1", "0", "1", "127"]
    assert r.series("ay") == ["32767", "32767", "5", "0", "5", "32767"]


def test_p_duration_off_the_tick_grid_warns_like_the_source():
    res = compile_file(str(CIRCUITS / "hand.hb"), Options(params={"deposit.hold": "15ms"}))
    assert res.ok
    w = [d for d in res.diags.items if d.code == "W0005"]
    assert len(w) == 1 and "1.5 ticks; rounded to 2" in w[0].message
    assert res.circuit.param_values["deposit.hold"] == 2
    res = compile_file(str(CIRCUITS / "hand.hb"), Options(params={"deposit.hold": "20ms"}))
    assert not [d for d in res.diags.items if d.code == "W0005"]


def test_an_imported_files_durations_are_rederived_at_the_importers_clock():
    nav = compile_path(CIRCUITS / "navigation.hb")  # 20 Hz
    robot = compile_path(CIRCUITS / "herbert.hb")  # 100 Hz, imports navigation.hb
    assert float(nav.clock_hz) == 20 and float(robot.clock_hz) == 100
    assert nav.params["stuck.backup"].default == 30  # 1500 ms at 20 Hz
    assert robot.params["stuck.backup"].default == 150  # the same 1500 ms at 100 Hz


def test_stimulus_phase_boundaries_sit_on_cumulative_time(tmp_path):
    from herbertc.interface_of import interface
    from herbertc.runtime.stimulus import load_stimulus
    hand = compile_path(CIRCUITS / "hand.hb")
    p = tmp_path / "s.toml"
    p.write_text("".join(f'[[phase]]\nname = "p{i}"\nduration = "{ms} ms"\nbeam = {i % 2}\n'
                         for i, ms in enumerate([15, 25, 14, 50])))
    stim = load_stimulus(str(p), interface(hand))
    assert [ph.ticks for ph in stim.phases] == [2, 2, 1, 5]  # boundaries at 1.5, 4, 5.4, 10.4 ticks
    assert stim.length == 10  # 104 ms; phase by phase rounding made it 11
