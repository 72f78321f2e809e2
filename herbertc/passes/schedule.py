"""Pass 9: the order in which one tick evaluates the circuit: a topological order of
the combinational graph, ties broken by name so the generated code is stable.
Registers (monostables, node and actuator hold timers, held/rise/fall) commit after
the whole tick has been computed (docs/semantics.md, "One tick").
"""
from __future__ import annotations

import networkx as nx

from .check_causality import combinational
from .context import PassContext

ORDER = {"sensor": 0, "const": 1, "param": 1, "mono": 2, "signal": 3, "module": 4, "node": 5, "actuator": 6}


def run(ctx: PassContext) -> None:
    g = combinational(ctx.circuit.graph)
    ctx.circuit.schedule = list(nx.lexicographical_topological_sort(
        g, key=lambda k: (ORDER.get(k.kind, 9), k)))
