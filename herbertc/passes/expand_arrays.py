"""Pass 2: expand module arrays (space tables) into one module per element.

`module veer[i in 0..15] -> rotate { ... }` becomes veer[0] ... veer[15], each with
`i` replaced by its index, so a space table is an ordinary circuit of modules.
Arrays of signals and monostables (`monostable recent[i in 0..15] for 2 s set when
ir[i]`) expand the same way; `recent[3]` (or `recent[i]` inside an array) names one.
"""
from __future__ import annotations

import copy
import itertools

from .. import ast as A
from ..evaluator import eval_pure
from .context import PassContext

MAX_ARRAY = 256


def run(ctx: PassContext) -> None:
    consts: dict[str, list[A.ConstDecl]] = {}
    for prog in ctx.programs:
        for item in prog.items:
            if isinstance(item, A.ConstDecl):
                consts.setdefault(item.name, []).append(item)
    for prog in ctx.programs:
        for item in prog.items:
            if isinstance(item, A.LevelDecl):
                for m in item.modules:
                    ctx.decls.extend(_expand(ctx, m, consts))
            elif isinstance(item, A.ModuleDecl):
                ctx.decls.extend(_expand(ctx, item, consts))
            elif isinstance(item, A.Arbitration):
                ctx.arbitrations.append(item)
            elif isinstance(item, (A.SignalDecl, A.MonostableDecl)) and item.array is not None:
                ctx.decls.extend(_expand(ctx, item, consts))  # arrays of signals and monostables
            elif isinstance(item, A.TypeDecl):
                ctx.decls.append(item)
            elif not isinstance(item, A.ImportDecl):
                ctx.decls.append(item)
        for item in prog.items:
            if isinstance(item, A.LevelDecl):
                ctx.decls.append(item)  # levels after their modules


def _expand(ctx: PassContext, m, consts: dict[str, list[A.ConstDecl]]):
    """A module, signal or monostable array -> its elements, `NAME[k]` (2-D: `NAME[i][j]`,
    row-major; `index` counts the elements in that order)."""
    if m.array is None:
        return [m]
    dims = []
    for var, lo, hi, span in (m.array if isinstance(m.array, list) else [m.array]):
        lo_v, hi_v = _bound(ctx, lo, consts), _bound(ctx, hi, consts)
        if lo_v is None or hi_v is None:
            return []
        dims.append((var, lo_v, hi_v, span))
    m.array = dims if isinstance(m.array, list) else dims[0]  # folded: later passes see numbers
    total = 1
    for var, lo, hi, span in dims:
        if hi < lo or hi - lo + 1 > MAX_ARRAY:
            ctx.diags.error("E0108", f"array range {lo}..{hi} is empty or larger than {MAX_ARRAY}", span,
                            help="write the range low..high with low <= high")
            return []
        total *= hi - lo + 1
    if len({d[0] for d in dims}) != len(dims):
        ctx.diags.error("E0108", "an array's index variables need distinct names", dims[-1][3])
        return []
    if total > MAX_ARRAY:
        ctx.diags.error("E0108", f"array of {total} elements is larger than {MAX_ARRAY}", dims[-1][3],
                        help="a space table of this size is better a smaller grid")
        return []
    out = []
    for k, combo in enumerate(itertools.product(*(range(lo, hi + 1) for _, lo, hi, _ in dims))):
        e = copy.deepcopy(m)
        e.name = m.name + "".join(f"[{v}]" for v in combo)
        e.index = combo[0] if len(combo) == 1 else k
        e.array = m.array
        for (var, *_), v in zip(dims, combo):
            _substitute(e, var, v)
        out.append(e)
    return out


def _substitute(node, var: str, value: int) -> None:
    """Replace the index variable by its value everywhere in the module body."""
    for name, child in list(vars(node).items()):
        if isinstance(child, A.NameRef) and child.name == var:
            lit = A.IntLit(child.span, value)
            setattr(node, name, lit)
        elif isinstance(child, list):
            for k, c in enumerate(child):
                if isinstance(c, A.NameRef) and c.name == var:
                    child[k] = A.IntLit(c.span, value)
                elif _is_node(c):
                    _substitute(c, var, value)
                elif isinstance(c, tuple):
                    for cc in c:
                        if _is_node(cc):
                            _substitute(cc, var, value)
        elif isinstance(child, tuple):
            items = list(child)
            changed = False
            for k, c in enumerate(items):
                if isinstance(c, A.NameRef) and c.name == var:
                    items[k] = A.IntLit(c.span, value)
                    changed = True
                elif _is_node(c):
                    _substitute(c, var, value)
            if changed:
                setattr(node, name, tuple(items))
        elif _is_node(child):
            _substitute(child, var, value)


def _is_node(x) -> bool:
    return isinstance(x, (A.Expr, A.ModeSpec, A.OutputSpec, A.ParamDecl, A.SignalDecl))


def _bound(ctx: PassContext, e: int | A.Expr, consts: dict[str, list[A.ConstDecl]], seen: frozenset = frozenset()) -> int | None:
    """An array bound's value: a number, or +, -, *, / over numbers and named constants
    (`0..W-1`), folded here because arrays expand before names are declared; None after an error."""
    if isinstance(e, int):
        return e
    if isinstance(e, A.IntLit):
        return e.value
    if isinstance(e, A.NameRef):
        short = e.name.split("::")[-1]
        found = consts.get(short, [])
        if len(found) > 1:  # the same name in several files: the array's own file's, if any
            found = [d for d in found if d.span.file == e.span.file] or found
        if len(found) != 1 or e.name in seen:
            what = ("is defined in terms of itself" if e.name in seen else
                    "is not a constant" if not found else f"is ambiguous ({len(found)} files declare it)")
            ctx.diags.error("E0204", f"array bound '{e.name}' {what}", e.span,
                            help="an array's bounds are numbers or constants (`const W = 4` ... `[i in 0..W-1]`)")
            return None
        ctx.bound_decls.add(id(found[0]))
        return _bound(ctx, found[0].value, consts, seen | {e.name})
    if isinstance(e, A.Unary) and e.op == "-":
        v = _bound(ctx, e.operand, consts, seen)
        return None if v is None else -v
    if isinstance(e, A.Binary) and e.op in ("+", "-", "*", "/", "%"):
        a, b = _bound(ctx, e.left, consts, seen), _bound(ctx, e.right, consts, seen)
        if a is None or b is None:
            return None
        if e.op in ("/", "%") and b == 0:
            ctx.diags.error("E0204", "array bound divides by zero", e.span)
            return None
        return eval_pure(e, {e.left: a, e.right: b})
    ctx.diags.error("E0204", "an array bound must be computable at compile time", e.span,
                    help="use numbers, constants and + - * / (`[i in 0..W-1]`)")
    return None
