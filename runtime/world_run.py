"""A compiled circuit as the co-simulation's controller (`herbertc.Circuit.run_world`,
`herbertc simulate CIRCUIT --world SCENARIO`)."""
from __future__ import annotations

from herbertc import ir
from herbertc.interface_of import interface
from herbertc.runtime.backends import make_controller
from herbertc.wires import trace_columns


class WorldController:
    """A backend controller plus the interface and `drivers()` the co-simulation loop wants."""

    def __init__(self, circuit: ir.Circuit, backend: str, disabled: set[str]):
        self.c = circuit
        self.impl = make_controller(circuit, backend, circuit.param_values, disabled)
        self.interface = interface(circuit)
        self.columns = trace_columns(circuit)
        self.index = {col.key if col.group in ("node", "module") else col.name: i for i, col in enumerate(self.columns)}
        self.rows: list[tuple] = []

    def reset(self) -> None:
        self.impl.reset()
        self.rows.clear()

    def step(self, inputs):
        out = self.impl.step(inputs)
        self.rows.append(tuple(self.impl.probe()))
        return out

    def _driver(self, src, row) -> str:
        if isinstance(src, ir.Output):
            return src.module.name if row[self.index[src.key]] is not None else ""
        if row[self.index[src.key]] is None:
            return ""
        for p in src.ports:  # the dominant first: whoever's packet is passing
            name = self._driver(p.source, row)
            if name:
                return name
        return ""

    def drivers(self) -> dict[str, str]:
        row = self.rows[-1] if self.rows else None
        out = {}
        for a in self.c.actuators.values():
            if row is None:
                out[a.name] = ""
            elif a.driver is not None:
                out[a.name] = self._driver(a.driver, row)
            else:
                out[a.name] = "+".join(filter(None, (self._driver(s, row) for s in a.wire_drivers.values())))
        return out
