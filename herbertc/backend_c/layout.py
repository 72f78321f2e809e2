"""The C data layout of one circuit: struct members in order, shared by the printer
(emit.py, main.c) and the ctypes loader so the two cannot drift apart."""
from __future__ import annotations

from dataclasses import dataclass

from ..lir import Program
from .names import c_ident, c_prefix, field_name


@dataclass(frozen=True)
class Layout:
    prefix: str
    inputs: list[tuple[str, str]]  # (sensor field, member)  int64_t
    outputs: list[tuple[str, str]]  # (actuator, member)  int64_t
    params: list[tuple[str, str, int]]  # (hb name, member, default)  int64_t
    enables: list[tuple[str, str, str | None]]  # (module, member, level)  bool
    wire_values: list[str]  # one int64_t member per trace column, in column order
    wire_present: list[tuple[int, str]]  # (column index, bool member) for silent-capable columns
    state: list[tuple[str, str, bool]]  # (LIR state var, member, wide: uint64_t)

    @property
    def n_wires(self) -> int:
        return len(self.wire_values)


def layout_of(prog: Program) -> Layout:
    prefix = c_prefix(prog.name)
    values = [field_name("v", i, col.name) for i, col in enumerate(prog.columns)]
    present = [(i, field_name("has", i, prog.columns[i].name)) for i, (pr, _) in enumerate(prog.probes) if pr is not None]
    return Layout(
        prefix=prefix,
        inputs=[(f, c_ident(var)) for f, var, _ in prog.inputs],
        outputs=[(a, c_ident(var)) for a, var, _ in prog.outputs],
        params=[(n, c_ident(var), default) for n, var, default, _ in prog.params],
        enables=[(m, c_ident(var), level) for m, var, level in prog.enables],
        wire_values=values,
        wire_present=present,
        state=[(s.name, c_ident(s.name), s.wide) for s in prog.state],
    )
