"""Pass: no expression nests deeper than the backends can print (E0005).

Each level of an expression becomes a few levels of parentheses in the generated code
(a wrap to the type's width, the operator): CPython's parser stops at 200 nested
parentheses and C99 promises only 63, and the reference evaluator recurses once per
level.  MAX_DEPTH keeps every backend well inside those limits for every operator
(tests/test_nesting.py compiles and runs the worst ones at MAX_DEPTH on ref, py and c).
Deeper logic is written as named lets or signals, which cost nothing: each is one local.
The walk is iterative, so any depth the parser accepts is measured without recursion.
"""
from __future__ import annotations

from .. import ast as A
from .context import PassContext
from .walk import entity_exprs

MAX_DEPTH = 32


def children(x: A.Expr) -> tuple:
    if isinstance(x, A.Unary):
        return (x.operand,)
    if isinstance(x, A.Binary):
        return (x.left, x.right)
    if isinstance(x, A.IfExpr):
        return (x.cond, x.then, x.else_)
    if isinstance(x, A.Call):
        return tuple(x.args)
    if isinstance(x, A.Index):
        return (x.base, x.index)
    if isinstance(x, A.FieldAccess):
        return (x.base,)
    return ()


def too_deep(e: A.Expr) -> tuple[int, A.Expr] | None:
    """(depth, the first operator below MAX_DEPTH levels) when e nests deeper than MAX_DEPTH."""
    deepest, first = 0, None
    stack = [(e, 1)]
    while stack:
        x, d = stack.pop()
        kids = [k for k in children(x) if k is not None]
        if not kids:
            continue  # a leaf adds no level
        if d > MAX_DEPTH and first is None:
            first = x
        deepest = max(deepest, d)
        stack.extend((k, d + 1) for k in reversed(kids))
    return (deepest, first) if first is not None else None


def run(ctx: PassContext) -> None:
    seen: set[int] = set()
    for _, _, e, _ in entity_exprs(ctx.circuit):
        if id(e) in seen:
            continue
        seen.add(id(e))
        got = too_deep(e)
        if got is not None:
            depth, at = got
            ctx.diags.error("E0005", f"expression nested {depth} levels deep; at most {MAX_DEPTH} can be compiled",
                            at.span, help="give an inner part a name (`let NAME = ...` in a module, or a signal) "
                                          "and use the name")
