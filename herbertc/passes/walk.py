"""Helpers shared by passes: iterate an entity's expressions and sub-expressions."""
from __future__ import annotations

from typing import Iterator

from .. import ast as A
from .. import ir


def subexprs(e: A.Expr) -> Iterator[A.Expr]:
    """Pre-order, iteratively (deep expressions must not exhaust the Python stack)."""
    stack = [e]
    while stack:
        x = stack.pop()
        if x is None:
            continue
        yield x
        if isinstance(x, A.Unary):
            stack.append(x.operand)
        elif isinstance(x, A.Binary):
            stack.extend((x.right, x.left))
        elif isinstance(x, A.IfExpr):
            stack.extend((x.else_, x.then, x.cond))
        elif isinstance(x, A.Call):
            stack.extend(reversed(x.args))
        elif isinstance(x, A.Index):
            stack.extend((x.index, x.base))
        elif isinstance(x, A.FieldAccess):
            stack.append(x.base)


def entity_exprs(c: ir.Circuit) -> Iterator[tuple[ir.Const | ir.Signal | ir.Monostable | ir.Module, str | None, A.Expr, bool]]:
    """(entity, owning module or None, expression, feeds-a-register) for every expression."""
    for k in c.consts.values():
        if k.decl is not None:  # a constant may be defined from others (`const H = W - 1`)
            yield k, None, k.decl.value, False
    for s in c.signals.values():
        yield s, s.module, s.expr, False
    for m in c.monostables.values():
        yield m, m.module, m.set_when, True
        if m.clear_when is not None:
            yield m, m.module, m.clear_when, True
    for mod in c.modules.values():
        if mod.applicability is not None:
            yield mod, mod.name, mod.applicability, False
        for o in mod.outputs:
            yield mod, mod.name, o.expr, False
