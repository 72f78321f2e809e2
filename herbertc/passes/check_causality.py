"""Pass 8: reject combinational cycles.  Monostables and hold timers are registers:
edges into them (register=True) do not order the tick, so a loop through a
monostable is legal; any other loop is an error naming every entity on it.
"""
from __future__ import annotations

import networkx as nx

from .context import PassContext


def combinational(g: nx.DiGraph) -> nx.DiGraph:
    """The graph without its register edges: a copy (nodes and edges in g's order), since
    networkx's algorithms run several times slower on a filtered view of a big circuit."""
    out = nx.DiGraph()
    out.add_nodes_from(g)
    out.add_edges_from((u, v) for u, v, register in g.edges(data="register", default=False) if not register)
    return out


def run(ctx: PassContext) -> None:
    g = combinational(ctx.circuit.graph)
    for comp in sorted((sorted(s) for s in nx.strongly_connected_components(g)), key=lambda s: s[0]):
        if len(comp) == 1 and not g.has_edge(comp[0], comp[0]):
            continue
        sub = g.subgraph(comp)
        cycle = [u for u, _ in nx.find_cycle(sub, source=comp[0])]
        names = [k.name for k in cycle]
        first = ctx.circuit.entity(cycle[0])
        # a wire read (a tap) on the cycle: an actuator's command or a node's output read by a
        # signal, monostable or module (arbitration edges go module -> node -> actuator)
        taps = [(k, cycle[(i + 1) % len(cycle)]) for i, k in enumerate(cycle)
                if k.kind in ("actuator", "node") and cycle[(i + 1) % len(cycle)].kind not in ("node", "actuator")]
        if taps:  # say who reads what
            src, reader = taps[0]
            what = (f"the command on {src.name}, which it drives" if src.kind == "actuator"
                    else f"the output of node {src.name} ({_tap_name(ctx, src.name)}), which its own packets reach")
            msg = f"combinational cycle: '{reader.name}' reads {what}: " + " -> ".join(names + [names[0]])
            help_ = ("read it through a delay: last tick's command, prev(...), or a mode memory or monostable "
                     "set from it (`mode retrig for 100 ms set when ...`) is a register")
        else:
            msg = "combinational cycle: " + " -> ".join(names + [names[0]])
            help_ = "break the loop with a monostable (a register), or compute one side from sensors only"
        d = ctx.diags.error("E0501", msg, first.span, help=help_)
        for k in cycle[1:]:
            d.notes.append((f"'{k.name}' is on the cycle", ctx.circuit.entity(k).span))


def _tap_name(ctx: PassContext, node_id: str) -> str:
    """How the source spells the node a tap reads (`rotate@flip`)."""
    from .bind_taps import tap_names
    return tap_names(ctx.circuit).get(node_id, node_id)
