"""Pass 11: warnings that do not stop compilation: unused sensors and declarations,
modules that can never win arbitration, node holds shorter than packet periods.
"""
from __future__ import annotations

from .. import ir
from .context import PassContext
from .prune_unused import imported


def _modules_under(src) -> list[ir.Module]:
    if isinstance(src, ir.Output):
        return [src.module]
    out = []
    for p in src.ports:
        out.extend(_modules_under(p.source))
    return out


def always_on(m: ir.Module) -> bool:
    """Applicable on every tick with a packet on every tick: nothing below it gets through."""
    if m.once or m.period != 1:
        return False
    if m.applicability is None:
        return True
    return m.applicability.folded == 1


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    g = c.graph
    for s in c.sensors.values():
        if g.out_degree(s.key) == 0 and not imported(c, s) and c.modules:  # (no modules: a device file)
            ctx.diags.warning("W0001", f"sensor '{s.name}' is not used", s.span,
                              help="remove it, or use it in a predicate")
    for table, what in ((c.signals, "signal"), (c.consts, "constant"), (c.monostables, "monostable")):
        for e in table.values():
            if getattr(e, "module", None) is not None or imported(c, e):
                continue
            if g.out_degree(e.key) == 0 and id(getattr(e, "decl", None)) not in ctx.bound_decls:
                ctx.diags.warning("W0002", f"{what} '{e.name}' is not used", e.span)
    for n in c.nodes.values():
        if n.kind in ("suppress", "inhibit", "lock"):
            dom = _modules_under(n.port("dominant").source)
            blockers = [m for m in dom if always_on(m)]
            if blockers:
                for m in _modules_under(n.port("inferior").source):
                    if always_on(m):
                        continue  # a default behaviour: it acts when the dominant's level is switched off (§2.3)
                    ctx.diags.warning("W0003", f"module '{m.name}' can never win arbitration on {n.target}: "
                                      f"'{blockers[0].name}' is always applicable and dominates it", m.span,
                                      help=f"give '{blockers[0].name}' an applicability predicate, or put it below '{m.name}'")
        if n.hold_explicit:
            for port in n.ports:
                for m in _modules_under(port.source):
                    if port.role in ("dominant", "blocker") and m.period > n.hold.ticks:
                        ctx.diags.warning("W0004", f"node {n.id} holds {n.hold} ({n.hold.ticks} ticks) but '{m.name}' "
                                          f"sends a packet every {m.period} ticks: the inferior leaks through between packets",
                                          n.span, help="make the hold slightly longer than the packet period (§2.3)")
