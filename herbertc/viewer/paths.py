"""What the page lights up, worked out from the IR and the diagram model.

For each actuator and each module that can reach it: the diagram vertices and edges
from the module to the actuator (the winner's path), and the arbitration nodes on it
that the module enters from the dominant side (those nodes pass the dominant input
when that module wins).  Vertex ids are the diagram's (space tables and their node
chains are one vertex, partial suppressors sit between a split and a join).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx

from herbertc import ir
from herbertc.diagram.model import Model

DOMINANT = ("dominant", "blocker")


@dataclass
class Route:
    vertices: list[str]  # diagram vertex ids, module first
    edges: list[tuple[str, str]] = field(default_factory=list)
    dominant: list[str] = field(default_factory=list)  # node vertices entered from the dominant side


def _chains(src: ir.Source, trail: list[tuple[str, str]]):
    """(module name, [(IR key, role it was entered by)]) for every module under `src`."""
    if isinstance(src, ir.Output):
        yield src.module.name, [(src.module.key, "")] + trail
        return
    for p in src.ports:
        yield from _chains(p.source, [(src.key, p.role)] + trail)


def routes(c: ir.Circuit, m: Model) -> dict[str, dict[str, Route]]:
    """actuator -> module -> Route."""
    g = nx.DiGraph()
    g.add_nodes_from(m.vertices)
    g.add_edges_from((e.src, e.dst) for e in m.edges.values())
    out: dict[str, dict[str, Route]] = {}
    for a in c.actuators.values():
        roots = [a.driver] if a.driver is not None else list(a.wire_drivers.values())
        per: dict[str, Route] = {}
        for root in roots:
            for name, trail in _chains(root, []):
                keys = [m.aliases.get(k, k) for k, _ in trail] + [a.key]
                verts: list[str] = []
                for k in keys:
                    if k in m.vertices and (not verts or verts[-1] != k):
                        verts.append(k)
                dom = [m.aliases.get(k, k) for k, role in trail if role in DOMINANT]
                r = per.setdefault(name, Route([]))
                r.vertices += [v for v in verts if v not in r.vertices]
                r.dominant += [v for v in dom if v not in r.dominant]
        for name, r in per.items():
            r.edges = _edges_between(g, r.vertices)
        out[a.name] = per
    return out


def _edges_between(g: nx.DiGraph, verts: list[str]) -> list[tuple[str, str]]:
    """The diagram edges on a way from the module to the actuator through `verts`
    and the split/join points of partial suppressors next to them."""
    keep = set(verts)
    keep |= {n for v in verts for n in (*g.predecessors(v), *g.successors(v)) if n.startswith(("split:", "join:"))}
    sub = g.subgraph(keep)
    src, dst = verts[0], verts[-1]
    fwd = nx.descendants(sub, src) | {src}
    back = nx.ancestors(sub, dst) | {dst}
    return sorted((u, v) for u, v in sub.edges if u in fwd and v in back)
