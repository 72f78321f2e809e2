"""Pass 4: resolve every name in every expression, and build the dependency graph.

Scopes: a module sees its own params, lets and `mode`, then the global sensors,
signals, monostables, constants and parameters.  A module can never see another
module (TR 1151's independence principle, §1.3): naming one is E0103.
Names that resolve to nothing are left for check_types, which knows the expected type
and may read them as enumeration or two-wire labels.
"""
from __future__ import annotations

from .. import ast as A
from .. import ir
from .context import PassContext
from .walk import entity_exprs, subexprs


def scope_lookup(c: ir.Circuit, module: str | None, name: str):
    if module is not None:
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


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    g = c.graph
    for table in (c.sensors, c.consts, c.params, c.signals, c.monostables, c.modules, c.actuators):
        for ent in table.values():
            g.add_node(ent.key, entity=ent)
    for ent, module, expr, feeds_register in entity_exprs(c):
        for e in subexprs(expr):
            if not isinstance(e, A.NameRef):
                continue
            found = scope_lookup(c, module, e.name)
            if isinstance(found, tuple):
                e.ref = found  # a type, or a module/actuator/level: check_types decides (it may be a label)
                continue
            if found is None:
                continue
            e.ref = found
            if found is ent:
                if isinstance(ent, ir.Monostable):
                    continue  # a mode predicate may read its own mode bit: a register
            g.add_edge(found.key, ent.key, register=feeds_register)
    # a module reads its lets and its mode memory
    for mod in c.modules.values():
        for s in mod.lets:
            g.add_edge(s.key, mod.key, register=False)
        if mod.mode is not None:
            g.add_edge(mod.mode.key, mod.key, register=False)
