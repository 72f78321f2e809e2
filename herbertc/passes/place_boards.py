"""Pass: resolve the `board type` and `board` declarations (TR 1151 §2.3) into
`circuit.boards` (ir.BoardSpec), which herbertc/hardware/partition.py places the
circuit by.  A level or module no board names keeps the default: one board per level.

Errors: E0901 an unknown level, module, board type or limit (with a suggestion), E0902
a level or module on two boards, or a board or board type declared twice; W0902 a
board that names no level and no module (it is left out of the partition)."""
from __future__ import annotations

from dataclasses import fields

from .. import ast as A
from .. import ir
from ..hardware.partition import LIMITS, BoardType
from ..namespaces import Ambiguous, resolve_in
from ..source import Span
from ..suggest import did_you_mean
from .context import PassContext


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    types: dict[str, A.BoardTypeDecl] = {}
    boards: dict[str, A.BoardDecl] = {}
    for d in ctx.decls:
        if isinstance(d, A.BoardTypeDecl):
            _once(ctx, types, d, "board type")
        elif isinstance(d, A.BoardDecl):
            _once(ctx, boards, d, "board")
    limits = {name: _limits(ctx, d) for name, d in types.items()}
    c.board_types = dict(limits)
    placed: dict[str, tuple[str, Span]] = {}  # level or module -> (board, where)
    for b in boards.values():
        if not b.levels and not b.modules:
            ctx.diags.warning("W0902", f"board {b.name} names no level and no module: it runs nothing and is "
                              "left out of the partition", b.name_span,
                              help=f"give it what it runs (`board {b.name} {{ levels A  modules m }}`) or delete it")
        spec = ir.BoardSpec(b.name, b.span, b.type_name)
        if b.type_name is not None and b.type_span is not None:
            if b.type_name in limits:
                spec.limits = limits[b.type_name]
            elif b.type_name != BoardType().name:
                ctx.diags.error("E0901", f"board {b.name}: unknown board type '{b.type_name}'", b.type_span,
                                help=(did_you_mean(b.type_name, [*limits, BoardType().name], "board type") or "")
                                + " (declare it: `board type NAME { ram = 128, ... }`)")
        for kind, written, pool, out in (("level", b.levels, list(c.levels), spec.levels),
                                         ("module", b.modules, list(c.modules), spec.modules)):
            for name, span in written:
                found = _resolve(ctx, c, name, span, pool, kind, b.name)
                for ent in found:
                    if ent in placed:
                        first = placed[ent]
                        d = ctx.diags.error("E0902", f"{kind} '{ent}' is placed on board {b.name} and on board "
                                            f"{first[0]}", span, help=f"a {kind} runs on one board: keep one")
                        d.notes.append((f"placed on {first[0]} here", first[1]))
                        continue
                    placed[ent] = (b.name, span)
                    out.append(ent)
        c.boards[b.name] = spec


def _once(ctx: PassContext, seen: dict, d: A.BoardTypeDecl | A.BoardDecl, what: str) -> None:
    if d.name in seen:
        e = ctx.diags.error("E0902", f"{what} '{d.name}' is declared twice", d.name_span,
                            help=f"every {what} needs its own name")
        e.notes.append(("first declared here", seen[d.name].name_span))
        return
    seen[d.name] = d


def _limits(ctx: PassContext, d: A.BoardTypeDecl) -> dict[str, int]:
    known = {f.name for f in fields(BoardType)} - {"name"}
    out: dict[str, int] = {}
    for name, value, span in d.limits:
        field_name = LIMITS.get(name, name)
        if field_name not in known:
            ctx.diags.error("E0901", f"board type {d.name}: unknown limit '{name}'", span,
                            help=did_you_mean(name, list(LIMITS), "limit"))
        elif value <= 0:
            ctx.diags.error("E0901", f"board type {d.name}: {name} = {value}; a limit is a positive number", span)
        else:
            out[field_name] = value
    return out


def _resolve(ctx: PassContext, c: ir.Circuit, name: str, span: Span, pool: list[str], kind: str,
             board: str) -> list[str]:
    """A level or module as written -> entity names (a module array's name: all its elements)."""
    found = resolve_in(c.names, name, pool)
    if isinstance(found, str):
        return [found]
    if kind == "module":
        elements = [m for m in pool if m.startswith(name + "[")]
        if elements:
            return elements
    if isinstance(found, Ambiguous):
        ctx.diags.error("E0901", f"board {board}: {found.message()}", span)
    else:
        ctx.diags.error("E0901", f"board {board}: the circuit has no {kind} '{name}'", span,
                        help=did_you_mean(name, pool, kind))
    return []
