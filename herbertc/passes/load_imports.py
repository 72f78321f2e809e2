"""Pass 1: read the root file and everything it imports (relative paths), once each.

Imports are flat: an imported file's declarations join the importer's namespace.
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
    _load(ctx, ctx.root, None, [], done)


def _load(ctx: PassContext, path: str, via: Span | None, stack: list[str], done: dict) -> None:
    key = str(Path(path).resolve())
    if key in stack:
        chain = " -> ".join(Path(p).name for p in stack[stack.index(key):] + [key])
        ctx.diags.error("E0004", f"circular import: {chain}", via,
                        help="move the shared declarations into a file both can import")
        return
    if key in done:
        return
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
        return
    prog = parse(src, ctx.diags)
    done[key] = prog
    if prog is None:
        return
    for item in prog.items:
        if isinstance(item, A.ImportDecl):
            target = str(Path(path).parent / item.path)
            _load(ctx, target, item.span, stack + [key], done)
    ctx.programs.append(prog)
