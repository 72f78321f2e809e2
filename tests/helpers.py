"""Test helpers: compile .hb text, run it tick by tick on a backend, read wires by name."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Iterable, Mapping

from herbertc.driver import compile_file
from herbertc.passes.context import Options
from herbertc.runtime.backends import make_controller
from herbertc.types import fmt_value

ROOT = Path(__file__).resolve().parents[1]


def c_backend_available() -> str | None:
    """None when the C backend can run here, else the reason it cannot."""
    from herbertc.backend_c.build import unavailable
    return unavailable()


CIRCUITS = ROOT / "circuits"


def sigint_default() -> None:
    """preexec_fn for a child the test interrupts: Ctrl-C's default action even when the
    test run itself was started with SIGINT ignored (`nohup`, `cmd &` in a script), which
    a child would inherit and so never see the test's SIGINT."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def campaign(default: int, long: int, env: str | None = None) -> int:
    """A campaign's size: `default` in the regular run, `long` under `pytest --long`
    (HERBERTC_LONG=1), or the value of the environment variable `env` when it is set."""
    if env and os.environ.get(env):
        return int(os.environ[env])
    return long if os.environ.get("HERBERTC_LONG", "") not in ("", "0") else default


def compile_text(src: str, name: str = "t", params: dict[str, str] | None = None):
    d = Path(tempfile.mkdtemp(prefix="hbtest"))
    p = d / f"{name}.hb"
    p.write_text(src)
    res = compile_file(str(p), Options(params=params or {}))
    assert res.ok, res.diags.render()
    return res.circuit


def compile_path(path: str | Path, params: dict[str, str] | None = None):
    res = compile_file(str(path), Options(params=params or {}))
    assert res.ok, res.diags.render()
    return res.circuit


class Run:
    """The wires of every tick, by column name; values as trace cells (labels for commands)."""

    def __init__(self, circuit, rows):
        self.c = circuit
        self.cols = [c.name for c in make_cols(circuit)]
        self.types = {c.name: c.type for c in make_cols(circuit)}
        self.rows = rows

    def __len__(self) -> int:
        return len(self.rows)

    def raw(self, name: str, t: int):
        return self.rows[t][self.cols.index(name)]

    def at(self, name: str, t: int):
        v = self.raw(name, t)
        return None if v is None else fmt_value(v, self.types[name])

    def series(self, name: str) -> list:
        i = self.cols.index(name)
        return [None if r[i] is None else fmt_value(r[i], self.types[name]) for r in self.rows]

    def present(self, name: str) -> list[int]:
        """Ticks on which a module or node sent a packet."""
        i = self.cols.index(name)
        return [t for t, r in enumerate(self.rows) if r[i] is not None]


def make_cols(circuit):
    from herbertc.wires import trace_columns
    return trace_columns(circuit)


def run(circuit, inputs: Iterable[Mapping[str, int]], backend: str, params=None, disabled=()) -> Run:
    ctl = make_controller(circuit, backend, params, disabled)
    rows = []
    for inp in inputs:
        ctl.step(dict(inp))
        rows.append(tuple(ctl.probe()))
    return Run(circuit, rows)


def run_stimulus(circuit, stim_path: str | Path, backend: str, ticks: int | None = None, params=None, disabled=()):
    from herbertc.interface_of import interface
    from herbertc.runtime.stimulus import load_stimulus
    stim = load_stimulus(str(stim_path), interface(circuit))
    n = ticks or stim.length
    return run(circuit, stim.ticks(n), backend, params, disabled), stim


def piecewise(n: int, changes: dict[int, dict[str, int]]) -> list[dict[str, int]]:
    """Inputs for ticks 0..n-1 from {tick: {sensor: value}} change points."""
    cur: dict[str, int] = {}
    out = []
    for t in range(n):
        cur.update(changes.get(t, {}))
        out.append(dict(cur))
    return out


def scenario_error(text: str, tmp_path: Path):
    """The ScenarioError loading `text` as a scenario file raises (the test fails if none)."""
    import pytest

    from herbertc.world.errors import ScenarioError
    from herbertc.world.scenario import load_scenario
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    return e.value
