"""Pass 7b (after build-arbitration): bind every node tap (`rotate@flip`) to the arbitration node it reads.

`ACT@X` reads the node X dominates on the chain driving ACT (or ACT.WIRE): the
packets leaving it are X's, or, while X is silent, what X suppresses — the chain's
value just above X, the point `ACT <+ NEW above X` would insert at.  X is a module,
an array element, or a level or a whole array (its highest module on the chain, as
for `above`).  The reader gets a graph edge from the node (a register edge when read
through `prev` or a monostable), so check_causality sees a read downstream of the
reader's own drive as the cycle it is.
"""
from __future__ import annotations

from .. import ast as A
from .. import ir
from ..namespaces import Ambiguous
from .build_arbitration import _module_of, _slots
from .context import PassContext
from .resolve_names import _read
from .walk import entity_exprs, subexprs


def tap_text(e: A.NodeTap) -> str:
    return e.actuator + (f".{e.wire}" if e.wire else "") + "@" + e.point


def tap_names(c: ir.Circuit) -> dict[str, str]:
    """Node id -> how the source spells a tap of it (`rotate@flip`), for every tapped node."""
    out: dict[str, str] = {}
    for (node_id, _), text in tap_reads(c).items():
        out.setdefault(node_id, text)
    return out


def tap_reads(c: ir.Circuit) -> dict[tuple[str, str], str]:
    """(node id, the reading module's key, or the signal's or monostable's) -> the tap as written."""
    seen: dict[tuple[str, str], dict[str, None]] = {}
    for ent, module, expr, _ in entity_exprs(c):
        owner = c.modules[module].key if module is not None and module in c.modules else ent.key
        for e in subexprs(expr):
            if isinstance(e, A.NodeTap) and e.node is not None:
                seen.setdefault((e.node.id, owner), {})[tap_text(e)] = None
    return {k: ", ".join(texts) for k, texts in seen.items()}


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    for _, _, expr, _ in entity_exprs(c):
        for e in subexprs(expr):
            if isinstance(e, A.NodeTap) and e.actuator and e.node is None:
                node = _bind(ctx, e)
                if node is not None:
                    e.node = node
                    _read(c.graph, node.key, e.reader, e.register)


def _bind(ctx: PassContext, e: A.NodeTap) -> ir.Node | None:
    c = ctx.circuit
    a = c.actuators[e.actuator]
    chain = e.actuator + (f".{e.wire}" if e.wire else "")
    if e.wire is not None:
        roots = [a.wire_drivers[e.wire]] if e.wire in a.wire_drivers else []
        if not roots:
            return _fail(ctx, e, f"{chain} has no chain of its own",
                         f"{e.actuator} is arbitrated as a whole: write {e.actuator}@{e.point}"
                         if a.driver is not None else None)
    else:
        roots = [a.driver] if a.driver is not None else [a.wire_drivers[w] for w in sorted(a.wire_drivers)]
    found = c.names.resolve(e.point, e.point_span.file)
    if isinstance(found, Ambiguous):
        ctx.diags.error("E0111", found.message(), e.point_span, help="write the qualified name of the one you mean")
        return None
    name = found or e.point
    whole = name in c.levels or any(m.array == name for m in c.modules.values())  # its highest module
    if name in c.levels:
        wanted = set(c.levels[name])
    elif name in c.modules or whole:
        wanted = {m.name for m in c.modules.values() if m.name == name or m.array == name}
    else:
        from ..suggest import did_you_mean
        pool = _chain_modules(roots)
        return _fail(ctx, e, f"unknown module or level '{e.point}'",
                     did_you_mean(e.point, pool + sorted(c.levels)) or f"the chain is: {', '.join(pool)}")
    hits: list[tuple[ir.Node | None, str, ir.Node | None]] = []  # (its node, module, the node it enters otherwise)
    for root in roots:
        # leaves in priority order (a wire tap W(m.w) stands for m), with their module
        leaves = [(m.name, parent, port) for src, parent, port in _slots(root) if (m := _module_of(src)) is not None
                  and not (isinstance(src, ir.Output) and parent is not None and parent.kind == "wire")]
        mine = [leaf for leaf in leaves if leaf[0] in wanted]
        for mod, parent, port in mine[:1] if whole else mine:
            dominant = parent is not None and parent.ports[port].role == "dominant" and parent.kind != "wire"
            hits.append((parent if dominant else None, mod, parent))
    if not hits:
        chain_mods = _chain_modules(roots)
        return _fail(ctx, e, f"'{e.point}' is not in {chain}'s chain",
                     f"the chain is: {', '.join(chain_mods)}" if chain_mods else None)
    nodes = list(dict.fromkeys(n for n, _, _ in hits if n is not None))
    if len(nodes) > 1:
        d = ctx.diags.error("E0409", f"'{e.point}' has {len(nodes)} nodes on {chain}'s chain: "
                            + ", ".join(n.id for n in nodes), e.point_span,
                            help="name the chain of one wire (ACTUATOR.WIRE@MODULE)" if e.wire is None
                            and len(roots) > 1 else "tap a point with one node: a module above or below it")
        for n in nodes:
            d.notes.append((f"node {n.id}", n.span))
        return None
    if not nodes:
        _, mod, parent = hits[0]
        help_ = "a module has a node where it suppresses or inhibits what is below it"
        if parent is None:
            return _fail(ctx, e, f"'{mod}' has no node of its own on {chain}'s chain (it drives {chain} directly)",
                         f"{help_}; read the command itself: {chain}")
        above = _dominant_module(parent)
        return _fail(ctx, e, f"'{mod}' has no node of its own on {chain}'s chain "
                     f"(its packets enter {parent.id} as its {_role(parent, mod)})",
                     help_ + (f"; {chain}@{above} reads {parent.id}" if above is not None else ""))
    return nodes[0]


def _dominant_module(node: ir.Node) -> str | None:
    for p in node.ports:
        if p.role == "dominant" and node.kind != "wire" and (m := _module_of(p.source)) is not None:
            return m.name
    return None


def _role(node: ir.Node, module: str) -> str:
    for p in node.ports:
        m = _module_of(p.source)
        if m is not None and m.name == module:
            return p.role
    return "input"


def _chain_modules(roots: list) -> list[str]:
    return list(dict.fromkeys(m.name for root in roots for sl in _slots(root) if (m := _module_of(sl[0])) is not None))


def _fail(ctx: PassContext, e: A.NodeTap, msg: str, help_: str | None) -> ir.Node | None:
    """Report E0408; None (no node), for `return _fail(...)`."""
    ctx.diags.error("E0408", f"{tap_text(e)} names no node: {msg}", e.point_span, help=help_)
    return None
