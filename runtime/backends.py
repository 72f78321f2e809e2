"""Controllers for a compiled circuit, one per backend, all with the same face:
`reset()`, `step(inputs) -> {actuator: code}`, `probe()` -> every traced wire.

  ref  the reference evaluator (the oracle; slow)
  py   the generated Python module (what `herbertc compile --backend py` writes)
  c    the generated C, built and loaded with ctypes (backend_c)
"""
from __future__ import annotations

import linecache
import types
from typing import Mapping

BACKENDS = ("ref", "py", "c")


def load_python_module(source: str, name: str) -> types.ModuleType:
    """Execute generated Python under a real-looking filename so tracebacks show the code."""
    filename = f"<herbertc-generated {name}.py>"
    linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)
    mod = types.ModuleType(f"herbertc_generated_{name}")
    mod.__file__ = filename
    exec(compile(source, filename, "exec"), mod.__dict__)
    return mod


class RefController:
    def __init__(self, circuit, params: Mapping[str, int] | None = None, disabled=()):
        from herbertc.evaluator import Evaluator
        self.ev = Evaluator(circuit, params, set(disabled))
        self.columns = self.ev.columns

    def reset(self) -> None:
        self.ev.reset()

    def step(self, inputs):
        return self.ev.step(inputs)

    def probe(self):
        return tuple(self.ev.row())


class PyController:
    def __init__(self, circuit, params: Mapping[str, int] | None = None, disabled=()):
        from herbertc.backend_py.emit import emit_python
        from herbertc.lower import lower
        from herbertc.wires import trace_columns
        self.source = emit_python(lower(circuit), circuit.files[-1:])
        mod = load_python_module(self.source, circuit.name)
        self.impl = mod.Circuit(params=params, disabled=disabled)
        self.columns = trace_columns(circuit)
        self.step = self.impl.step_codes  # the runtime speaks codes; impl.step speaks labels
        self.probe = self.impl.probe

    def reset(self) -> None:
        self.impl.reset()


def make_controller(circuit, backend: str, params: Mapping[str, int] | None = None, disabled=()):
    if backend == "ref":
        return RefController(circuit, params, disabled)
    if backend == "py":
        return PyController(circuit, params, disabled)
    if backend == "c":
        from herbertc.backend_c.loader import CController
        return CController(circuit, params, disabled)
    raise ValueError(f"unknown backend {backend!r}")
