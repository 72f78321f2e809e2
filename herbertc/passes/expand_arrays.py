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
from .context import PassContext

MAX_ARRAY = 256


def run(ctx: PassContext) -> None:
    for prog in ctx.programs:
        for item in prog.items:
            if isinstance(item, A.LevelDecl):
                for m in item.modules:
                    ctx.decls.extend(_expand(ctx, m))
            elif isinstance(item, A.ModuleDecl):
                ctx.decls.extend(_expand(ctx, item))
            elif isinstance(item, A.Arbitration):
                ctx.arbitrations.append(item)
            elif isinstance(item, (A.SignalDecl, A.MonostableDecl)) and item.array is not None:
                ctx.decls.extend(_expand(ctx, item))  # arrays of signals and monostables
            elif isinstance(item, A.TypeDecl):
                ctx.decls.append(item)
            elif not isinstance(item, A.ImportDecl):
                ctx.decls.append(item)
        for item in prog.items:
            if isinstance(item, A.LevelDecl):
                ctx.decls.append(item)  # levels after their modules


def _expand(ctx: PassContext, m):
    """A module, signal or monostable array -> its elements, `NAME[k]` (2-D: `NAME[i][j]`,
    row-major; `index` counts the elements in that order)."""
    if m.array is None:
        return [m]
    dims = m.array if isinstance(m.array, list) else [m.array]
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
