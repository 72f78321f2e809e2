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
        acts = [k for k in cycle if k.startswith("actuator:")]
        readers = [cycle[(cycle.index(k) + 1) % len(cycle)] for k in acts]
        if acts:  # a wire read (a tap) on the cycle: say who reads what
            reader = readers[0].split(":", 1)[1]
            msg = (f"combinational cycle: '{reader}' reads the command on {acts[0].split(':', 1)[1]}, which it drives: "
                   + " -> ".join(names + [names[0]]))
            help_ = ("read it through a delay: last tick's command, prev(...), or a mode memory or monostable "
                     "set from it (`mode retrig for 100 ms set when ...`) is a register")
        else:
            msg = "combinational cycle: " + " -> ".join(names + [names[0]])
            help_ = "break the loop with a monostable (a register), or compute one side from sensors only"
        d = ctx.diags.error("E0501", msg, first.span, help=help_)
        for k in cycle[1:]:
            d.notes.append((f"'{k.name}' is on the cycle", ctx.circuit.entity(k).span))
