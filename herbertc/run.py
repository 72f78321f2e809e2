"""A finished run: every traced wire as a numpy array, with the writers the command line
uses (CSV trace, VCD, timing diagram, HTML replay) and a matplotlib plot for notebooks.

Wire names are the trace's column names (docs/cli.md, "Reading a trace"): sensors
(``tips``, ``can.seen``), signals, monostables (``deposit.mode``), module outputs
(``grab.hand``), nodes (``hand.S_crush``), actuators (``hand``) and their winners
(``hand.winner``).
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Protocol, Sequence

import numpy as np

from .types import BitT, EnumT, TwoWireT
from .wires import Column, format_cell, winner_column

if TYPE_CHECKING:
    from . import ir
    from .runtime.stimulus import Stimulus


class Circuit(Protocol):
    """What a run needs of its herbertc.Circuit (named here, not imported: api.py imports this module)."""

    ir: "ir.Circuit"

    @property
    def name(self) -> str: ...

    @property
    def clock_hz(self) -> float: ...

    @property
    def actuators(self) -> list[str]: ...

__all__ = ["Run", "WorldRun"]


class Run:
    """What :meth:`herbertc.Circuit.simulate` returns.

    ``run["hand"]`` is a wire's integer codes, one per tick (a numpy array; a masked array
    for a module output or node, masked on the ticks it sends no packet);
    ``run.labels("hand")`` the same as strings (enumeration labels, two-wire wire sets,
    winner names; "" when silent); ``run.winner("hand")`` which module drove the actuator
    on each tick.
    """

    def __init__(self, circuit: "Circuit", backend: str, columns: Sequence[Column], rows: Sequence[tuple] | None,
                 ticks: int, final: Mapping[str, int] | None, stimulus: "Stimulus | None" = None):
        self.circuit = circuit
        self.backend = backend
        self.columns: list[Column] = list(columns)
        self.rows = rows  # the probe rows, one tuple per tick (None: simulated with trace=False)
        self.ticks = ticks
        self.stimulus = stimulus
        self._index = {c.name: i for i, c in enumerate(self.columns)}
        self._final = dict(final or {})
        self._cache: dict[str, np.ndarray] = {}

    # ------------------------------------------------------------ access
    @property
    def names(self) -> list[str]:
        """Every wire, in trace order."""
        return [c.name for c in self.columns]

    @property
    def clock_hz(self) -> float:
        return self.circuit.clock_hz

    @property
    def time(self) -> np.ndarray:
        """Each tick's time in seconds."""
        return np.arange(self.ticks) / self.clock_hz

    @property
    def phases(self) -> list[tuple[str, int]]:
        """(name, first tick) of each stimulus phase."""
        return [(p.name, p.start) for p in self.stimulus.phases] if self.stimulus is not None else []

    def column(self, name: str) -> Column:
        """The trace column of a wire (its group and type)."""
        i = self._index.get(name)
        if i is None:
            from .suggest import did_you_mean
            raise KeyError(f"{self.circuit.name} has no wire '{name}'; {did_you_mean(name, self._index, 'wire')}")
        return self.columns[i]

    def _rows(self) -> Sequence[tuple]:
        if self.rows is None:
            raise ValueError("this run kept no trace: simulate(..., trace=True)")
        return self.rows

    def __contains__(self, name: object) -> bool:
        return name in self._index

    def __len__(self) -> int:
        return self.ticks

    def __getitem__(self, name: str) -> np.ndarray:
        got = self._cache.get(name)
        if got is None:
            i = self._index[self.column(name).name]
            vals = [r[i] for r in self._rows()]
            silent = [v is None for v in vals]
            codes = [0 if v is None else v for v in vals]
            try:
                arr = np.array(codes, dtype=np.int64)
            except OverflowError:  # a bits[64] wire beyond int64
                arr = np.array(codes, dtype=object)
            got = np.ma.masked_array(arr, mask=silent) if any(silent) else arr
            self._cache[name] = got
        return got

    def present(self, name: str) -> np.ndarray:
        """True on the ticks the wire carries a packet (always, for wires that are not
        module outputs or nodes)."""
        return ~np.ma.getmaskarray(self[name])

    def labels(self, name: str) -> np.ndarray:
        """The wire's values as the trace writes them: labels for enumerations, two-wire
        bundles and winners, ``0101`` for bits, numbers otherwise; "" when silent."""
        t = self.column(name).type
        i = self._index[name]
        return np.array([format_cell(r[i], t) for r in self._rows()], dtype=object)

    def winner(self, actuator: str) -> np.ndarray:
        """Which module's command the actuator obeys on each tick ("" none; ``a+b``
        when partial suppression combines two, dominant first)."""
        if actuator not in self.circuit.ir.actuators:
            from .suggest import did_you_mean
            raise KeyError(f"{self.circuit.name} has no actuator '{actuator}'; "
                           f"{did_you_mean(actuator, self.circuit.ir.actuators, 'actuator')}")
        return self.labels(winner_column(actuator))

    @property
    def final(self) -> dict[str, str]:
        """Every actuator's command on the last tick, as a label."""
        acts = self.circuit.ir.actuators
        if self.rows:
            codes = {a: self.rows[-1][self._index[a]] for a in acts}
        else:
            codes = dict(self._final)
        from .types import fmt_value
        return {a: fmt_value(v, acts[a].type) for a, v in sorted(codes.items())}

    def to_pandas(self, labels: bool = True):
        """A pandas DataFrame, one column per wire, indexed by tick (needs pandas:
        ``pip install herbertc[pandas]``).  ``labels``: labelled wires as strings (else
        codes); silent packets are missing values."""
        try:
            import pandas as pd  # type: ignore[import-untyped]  # an optional extra
        except ImportError:
            raise ImportError("Run.to_pandas needs pandas: pip install 'herbertc[pandas]'") from None
        data: dict[str, Any] = {}
        for c in self.columns:
            if labels and isinstance(c.type, (EnumT, TwoWireT)):
                vals = self.labels(c.name)
                data[c.name] = pd.array([v if v != "" else pd.NA for v in vals], dtype="string")
            else:
                arr = self[c.name]
                if np.ma.isMaskedArray(arr):
                    mask = np.ma.getmaskarray(arr).tolist()
                    data[c.name] = pd.array([pd.NA if m else int(v) for v, m in zip(arr.data.tolist(), mask)],
                                            dtype="Int64")
                else:
                    data[c.name] = arr
        return pd.DataFrame(data, index=pd.RangeIndex(self.ticks, name="tick"))

    # ------------------------------------------------------------ writers (the command line's)
    def to_csv(self, path: str | os.PathLike) -> None:
        """The trace ``herbertc simulate --trace`` writes (written atomically)."""
        from .outputs import atomic_output
        from .runtime.trace import write_csv
        with atomic_output(os.fspath(path)) as tmp:
            write_csv(str(tmp), self.columns, self._rows())

    def to_vcd(self, path: str | os.PathLike) -> None:
        """Every wire as a VCD waveform (GTKWave), as ``--vcd`` writes it."""
        from .outputs import atomic_output
        from .runtime.trace import write_vcd
        with atomic_output(os.fspath(path)) as tmp:
            write_vcd(str(tmp), self.columns, self._rows(), self.clock_hz, self.circuit.name)

    def title(self) -> str:
        where = Path(self.stimulus.path).name if self.stimulus is not None else "a stimulus"
        return f"{self.circuit.name} on {where}"

    def timing_diagram(self, path: str | os.PathLike, wires: Sequence[str] | None = None) -> None:
        """The timing diagram ``--plot`` draws (.png, .svg or .pdf): one row per wire."""
        from .outputs import atomic_output
        from .runtime.trace import write_plot
        for w in wires or ():
            self.column(w)
        with atomic_output(os.fspath(path)) as tmp:
            write_plot(str(tmp), self.columns, self._rows(), self.clock_hz, self.title(), select=wires,
                       phases=self.phases)

    def to_html(self, path: str | os.PathLike) -> None:
        """The run as one self-contained HTML replay (``--html``, docs/viewer.md)."""
        from .viewer import write_run_page
        columns, rows = self._page()
        write_run_page(os.fspath(path), self.circuit.ir, columns, rows, self.title())

    def _page(self) -> tuple[Sequence[Column], Sequence[tuple]]:
        """The columns and rows the HTML replay reads: the circuit's (a hardware run's
        link columns dropped: the page checks its columns against the circuit's)."""
        if any(c.group == "link" for c in self.columns):
            from .hardware.sim import without_links
            return without_links(list(self.columns), self._rows())
        return self.columns, self._rows()

    def plot(self, *wires: str, ax=None):
        """Plot wires against time on matplotlib axes (a new figure if ``ax`` is None) and
        return the axes: numbers as steps; labelled wires as steps over their labels;
        silent ticks as gaps.  With no wires: every actuator."""
        import matplotlib.pyplot as plt
        names = list(wires) or self.circuit.actuators
        if ax is None:
            _, ax = plt.subplots(figsize=(9, 1.2 + 0.9 * len(names)))
        t = self.time
        ticks: dict[float, str] = {}
        for k, name in enumerate(names):
            col = self.column(name)
            vals = self[name]
            if isinstance(col.type, (EnumT, TwoWireT)):  # one lane per wire, labels as levels
                from .backend_py.emit import labels_of
                table = labels_of(col.type) or ()
                scale = max(len(table) - 1, 1)
                y = np.ma.asarray(vals, dtype=float) / scale * 0.8 + 1.2 * k
                for code, label in enumerate(table):
                    ticks[1.2 * k + code / scale * 0.8] = f"{name}={label}"
            else:
                arr: np.ma.MaskedArray = np.ma.asarray(vals, dtype=float)
                lo, hi = (float(arr.min()), float(arr.max())) if arr.count() else (0.0, 1.0)
                y = (arr - lo) / ((hi - lo) or 1.0) * 0.8 + 1.2 * k
                ticks[1.2 * k] = f"{name}={lo:g}" if not isinstance(col.type, BitT) else f"{name}=0"
                ticks[1.2 * k + 0.8] = f"{name}={hi:g}" if not isinstance(col.type, BitT) else f"{name}=1"
            ax.step(t, y, where="post", label=name)
        ax.set_yticks(list(ticks), list(ticks.values()), fontsize=7)
        ax.set_xlabel("time (s)")
        ax.set_title(self.title(), fontsize=9)
        for name, start in self.phases:
            ax.axvline(start / self.clock_hz, color="#999", linewidth=0.6, linestyle="--")
        return ax

    def __repr__(self) -> str:
        return f"<Run {self.circuit.name}: {self.ticks} ticks on {self.backend}>"


class WorldRun(Run):
    """What :meth:`herbertc.Circuit.run_world` returns: every wire as in :class:`Run`, and
    the robot's trajectory (one row per controller tick) and contacts."""

    def __init__(self, circuit: "Circuit", backend: str, columns: Sequence[Column], rows: Sequence[tuple] | None,
                 ticks: int, final: Mapping[str, int] | None, scenario: Any, result: Any, where: str):
        super().__init__(circuit, backend, columns, rows, ticks, final)
        self.scenario = scenario  # herbertc.world.scenario.Scenario
        self.result = result  # herbertc.runtime.cosim.Result
        self.where = where

    @property
    def contacts(self) -> int:
        """How many times the robot touched something."""
        return int(self.result.contacts)

    @property
    def touched(self) -> list[tuple[float, str]]:
        """(time, what) of each contact."""
        return list(self.result.touched)

    @property
    def sim_time(self) -> float:
        return float(self.result.sim_time)

    @property
    def trajectory_columns(self) -> list[str]:
        return list(self.result.columns)

    def trajectory(self, name: str) -> np.ndarray:
        """One trajectory column as an array: ``time_s``, ``x_m``, ``y_m``,
        ``heading_deg``, ``stalled``, ``contacts``, ``v_mps``, ``turn_dps``, ``cmd_*``,
        ``driver_*`` (docs/world.md)."""
        self._need_trajectory()
        if name not in self.result.columns:
            from .suggest import did_you_mean
            raise KeyError(f"the trajectory has no column '{name}'; {did_you_mean(name, self.result.columns, 'column')}")
        return np.array(self.result.column(name))

    @property
    def x(self) -> np.ndarray:
        return self.trajectory("x_m")

    @property
    def y(self) -> np.ndarray:
        return self.trajectory("y_m")

    @property
    def heading(self) -> np.ndarray:
        """Degrees counter-clockwise from east."""
        return self.trajectory("heading_deg")

    def title(self) -> str:
        return f"{self.circuit.name} in {Path(self.where).name}"

    def _need_trajectory(self) -> None:
        if self.result.ticks and not self.result.rows:
            raise ValueError("this run kept no trajectory: run_world(..., trajectory=True) keeps it")

    def to_trajectory_csv(self, path: str | os.PathLike) -> None:
        """The pose per tick (``--trajectory``)."""
        self._need_trajectory()
        from .outputs import atomic_output
        with atomic_output(os.fspath(path)) as tmp:
            self.result.write_trajectory(tmp)

    def plot_map(self, path: str | os.PathLike) -> None:
        """The path on the scenario's map (``--plot`` with ``--world``)."""
        from .outputs import atomic_output
        from .world.plot import plot_runs
        with atomic_output(os.fspath(path)) as tmp:
            plot_runs(self.scenario, [self.result], tmp, title=self.title(), labels=[self.circuit.name])

    def animate(self, path: str | os.PathLike) -> None:
        """A top-down GIF of the run (``--animate``)."""
        from .outputs import atomic_output
        from .world.plot import animate
        with atomic_output(os.fspath(path)) as tmp:
            animate(self.scenario, self.result, tmp)

    def to_html(self, path: str | os.PathLike) -> None:
        from .viewer import write_run_page
        write_run_page(os.fspath(path), self.circuit.ir, *self._page(), self.title(), self.scenario,
                       self.result, self.result.robot)

    def __repr__(self) -> str:
        return f"<WorldRun {self.circuit.name} in {Path(self.where).name}: {self.sim_time:g} s, {self.contacts} contacts>"
