"""Pass 4: resolve every name in every expression, and build the dependency graph.

Scopes: a module sees its own params, lets and `mode`, then the global sensors,
signals, monostables, constants and parameters.  A module can never see another
module (TR 1151's independence principle, §1.3): naming one is E0103.
A short name written in a file means that file's own declaration, else the only one
among the files it imports (herbertc/namespaces.py); several is E0111.
Names that resolve to nothing are left for check_types, which knows the expected type
and may read them as enumeration or two-wire labels.
"""
from __future__ import annotations

from typing import Mapping

import networkx as nx

from .. import ast as A
from .. import ir
from ..namespaces import SEP, Ambiguous
from .context import PassContext
from .walk import entity_exprs, subexprs


def scope_lookup(c: ir.Circuit, module: str | None, name: str, file: str | None = None):
    """What `name`, written in `file` (inside `module`, if any), refers to; an
    `Ambiguous` when several files declare it and none is nearer."""
    if module is not None and SEP not in name:
        mod = c.modules.get(module)
        if mod is not None:
            if name == "mode" and mod.mode is not None:
                return mod.mode
            for s in mod.lets:
                if s.name == f"{module}.{name}":
                    return s
            for p in mod.params:
                if p.name.split(".")[-1] == name:
                    return p
    if file is not None or SEP in name:
        found = c.names.resolve(name, file)
        if isinstance(found, Ambiguous):
            return found
        if found is not None:
            name = found
    for table in (c.consts, c.params, c.sensors, c.monostables):
        if name in table:
            ent = table[name]
            if getattr(ent, "module", None) is None:
                return ent
    if name in c.signals and c.signals[name].module is None:
        return c.signals[name]
    if name in c.types:
        return ("type", c.types[name])
    if name in c.modules:
        return ("module", c.modules[name])
    if name in c.actuators:
        return ("actuator", c.actuators[name])
    if name in c.levels:
        return ("level", name)
    return None


def _is_label(c: ir.Circuit, name: str) -> bool:
    from ..types import EnumT, TwoWireT
    return any(isinstance(t, EnumT) and name in t.labels or isinstance(t, TwoWireT) and t.code(name) is not None
               for t in c.types.values())


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    g = c.graph
    tables: tuple[Mapping[str, ir.Entity], ...] = (c.sensors, c.consts, c.params, c.signals, c.monostables,
                                                   c.modules, c.actuators)
    for table in tables:
        for declared in table.values():
            g.add_node(declared.key, entity=declared)
    for ent, module, expr, feeds_register in entity_exprs(c):
        delayed = _under_prev(expr)
        for e in subexprs(expr):
            register = feeds_register or id(e) in delayed
            if isinstance(e, A.Index) and (element := _element_name(e)) is not None:
                elem = scope_lookup(c, module, element, e.span.file)
                if isinstance(elem, (ir.Signal, ir.Monostable)):  # one element of an array of them
                    e.ref = elem
                    if elem is not ent:
                        _read(g, elem.key, ent.key, register)
                continue
            if isinstance(e, A.NodeTap):  # bound to its node once the chains exist (bind_taps)
                _tap(ctx, e, ent.key, register)
                continue
            if not isinstance(e, A.NameRef):
                continue
            found = scope_lookup(c, module, e.name, e.span.file)
            if isinstance(found, Ambiguous):
                ctx.diags.error("E0111", found.message(), e.span, help="write the qualified name of the one you mean")
                e.ref = ("ambiguous", found)
                continue
            if isinstance(found, tuple):
                e.ref = found  # a type, or a module/actuator/level: check_types decides (it may be a label)
                if found[0] == "actuator" and not _is_label(c, e.name):
                    # a predicate reads the command on an actuator's wire (TR 1151's taps: TUCK, POINT)
                    _read(g, found[1].key, ent.key, register)
                continue
            if found is None:
                continue
            e.ref = found
            if found is ent:
                if isinstance(ent, ir.Monostable):
                    continue  # a mode predicate may read its own mode bit: a register
            _read(g, found.key, ent.key, register)
    # a module reads its lets and its mode memory
    for mod in c.modules.values():
        for s in mod.lets:
            g.add_edge(s.key, mod.key, register=False)
        if mod.mode is not None:
            g.add_edge(mod.mode.key, mod.key, register=False)


def _tap(ctx: PassContext, e: A.NodeTap, reader: str, register: bool) -> None:
    """`ACT@X`: the left of `@` must be an actuator resource (or one of its wires)."""
    c = ctx.circuit
    e.reader, e.register = reader, register
    if e.actuator in c.actuators:
        return
    what = "its left side" if not e.actuator else f"'{e.actuator}'"
    help_ = ("write ACTUATOR@MODULE (rotate@flip), ACTUATOR.WIRE@MODULE for a chain driving one wire, "
             "or ACTUATOR@LEVEL" + _near(c, e))
    e.actuator = ""
    ctx.diags.error("E0408", f"a node tap reads a node of an actuator's chain, and {what} is not an actuator",
                    e.target_span, help=help_)


def _near(c: ir.Circuit, e: A.NodeTap) -> str:
    from ..suggest import did_you_mean
    hint = did_you_mean(e.actuator, list(c.actuators), "actuator") if e.actuator else None
    return f"; {hint}" if hint else ""


def _under_prev(expr: A.Expr) -> set[int]:
    """ids of the sub-expressions inside a `prev(...)`: read through its register, at the end
    of the tick (docs/semantics.md), so they do not order this tick's evaluation."""
    return {id(x) for call in subexprs(expr) if isinstance(call, A.Call) and call.func == "prev"
            for arg in call.args for x in subexprs(arg)}


def _read(g: nx.DiGraph, src: str, dst: str, register: bool) -> None:
    """dst reads src; the edge stays combinational if any of the reads is."""
    if g.has_edge(src, dst):
        register = register and g.edges[src, dst]["register"]
    g.add_edge(src, dst, register=register)


def _element_name(e: A.Index) -> str | None:
    """`near[3]`, `grid[1][2]`: the name of one element of an array when every index is a
    number (an array's own index variables are numbers by now: expand_arrays)."""
    indices: list[int] = []
    x: A.Expr = e
    while isinstance(x, A.Index):
        if not isinstance(x.index, A.IntLit):
            return None
        indices.append(x.index.value)
        x = x.base
    if not isinstance(x, A.NameRef):
        return None
    return x.name + "".join(f"[{v}]" for v in reversed(indices))
