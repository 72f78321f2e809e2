"""Pass 1: read the root file and everything it imports (relative paths), once each.

Each file is a namespace (herbertc/namespaces.py); this pass records which files each
file imports, directly or not, so a short name can be looked up where it is written.
A circular import is an error naming the chain.
"""
from __future__ import annotations

from pathlib import Path

from .. import ast as A
from ..parser import parse
from ..source import SourceLoadError, Span, read_source
from .context import PassContext


def run(ctx: PassContext) -> None:
    done: dict[str, A.Program | None] = {}
    edges: dict[str, list[str]] = {}
    _load(ctx, ctx.root, None, [], done, edges)
    ns = ctx.circuit.names
    ns.root = ctx.programs[-1].path if ctx.programs else ctx.root
    for prog in ctx.programs:
        ns.reach[prog.path] = _reachable(prog.path, edges)


def _reachable(path: str, edges: dict[str, list[str]]) -> set[str]:
    seen: set[str] = set()
    stack = list(edges.get(path, []))
    while stack:
        p = stack.pop()
        if p not in seen:
            seen.add(p)
            stack.extend(edges.get(p, []))
    seen.discard(path)
    return seen


def _load(ctx: PassContext, path: str, via: Span | None, stack: list[str], done: dict, edges: dict) -> str | None:
    """Load `path` and its imports; the path string its spans carry (None if unreadable)."""
    key = str(Path(path).resolve())
    if key in stack:
        chain = " -> ".join(Path(p).name for p in stack[stack.index(key):] + [key])
        ctx.diags.error("E0004", f"circular import: {chain}", via,
                        help="move the shared declarations into a file both can import")
        return None
    if key in done:
        return done[key].path if done[key] is not None else None
    try:
        src = read_source(path)
    except SourceLoadError as e:
        if via is not None and "no such file" in e.message:
            ctx.diags.error("E0003", f"cannot import {path}: no such file", via,
                            help="import paths are relative to the importing file")
        else:
            ctx.diags.error("E0002", e.message, Span(e.path, e.line, e.col, e.line, e.col + 1), help=e.hint)
            if e.line >= 1:
                try:
                    from ..source import SourceFile
                    text = Path(path).read_bytes().decode("utf-8", "replace")
                    ctx.diags.add_source(SourceFile(e.path, text))
                except OSError:
                    pass
        done[key] = None
        return None
    prog = parse(src, ctx.diags)
    done[key] = prog
    if prog is None:
        return None
    edges[prog.path] = []
    for item in prog.items:
        if isinstance(item, A.ImportDecl):
            target = str(Path(path).parent / item.path)
            got = _load(ctx, target, item.span, stack + [key], done, edges)
            if got is not None:
                edges[prog.path].append(got)
    ctx.programs.append(prog)
    return prog.path
