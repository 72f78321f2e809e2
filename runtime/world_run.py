"""A compiled circuit as the co-simulation's controller (`herbertc.Circuit.run_world`,
`herbertc simulate CIRCUIT --world SCENARIO`)."""
from __future__ import annotations

from herbertc import ir
from herbertc.interface_of import interface
from herbertc.runtime.backends import make_controller
from herbertc.winners import Tables
from herbertc.wires import trace_columns, winner_column


class WorldController:
    """A backend controller plus the interface and `drivers()` the co-simulation loop wants.

    keep_rows: record every tick's probe row in `rows` (for --trace, --vcd, --html); off,
    only the last row is kept, so a long run needs constant memory."""

    def __init__(self, circuit: ir.Circuit, backend: str, disabled: set[str], *, keep_rows: bool = True,
                 impl=None):
        self.c = circuit
        # impl: a controller built elsewhere (the boards of herbertc/hardware), else the backend's
        self.impl = impl if impl is not None else make_controller(circuit, backend, circuit.param_values, disabled)
        self.interface = interface(circuit)
        self.columns = trace_columns(circuit)
        self.index = {col.key if col.group in ("node", "module") else col.name: i for i, col in enumerate(self.columns)}
        self.keep_rows = keep_rows
        self.rows: list[tuple] = []
        self._last: tuple | None = None  # the last tick's probe row
        self._stepped = False  # a tick has run (its row is probed on demand when rows are not kept)
        # the driver of each actuator is its winner wire (herbertc/winners.py), a column of the probe
        tables = Tables(circuit).actuators  # the label table of each ACTUATOR.winner column
        self._winners = [(a, self.index[winner_column(a)], labels) for a, labels in sorted(tables.items())]

    def reset(self) -> None:
        self.impl.reset()
        self.rows.clear()
        self._last = None
        self._stepped = False

    def step(self, inputs):
        out = self.impl.step(inputs)
        if self.keep_rows:
            self._last = row = self.impl.probe()
            self.rows.append(row)
        else:  # probed only if drivers() asks (a run with no output asks for nothing)
            self._last = None
            self._stepped = True
        return out

    def drivers(self) -> dict[str, str]:
        """actuator -> the module(s) whose command reached it on the last tick ("" = none)."""
        if self._last is None and self._stepped:
            self._last = self.impl.probe()
        row = self._last
        if row is None:
            return {a: "" for a, _, _ in self._winners}
        return {a: labels[row[i]] for a, i, labels in self._winners}

