"""`herbertc diagram`: subsumption diagrams of circuits (and of the difference of two).

    build(circuit) -> Model       (model.py: what is drawn; tables.py: a space table
                                   drawn as one box unless agents=True)
    select(model, level, actuator) one part of a big circuit
    merge(old, new, changes)       one model, additions green, removals red, changes amber
    to_dot(model) -> str           (dot.py: deterministic DOT text)
    render(dot, "svg") -> bytes    (graphviz)
"""
from __future__ import annotations

import networkx as nx

from .dot import INSTALL_HINT, GraphvizMissing, have_dot, render, to_dot
from . import model as _model
from .model import Edge, Model, Vertex
from .tables import collapse

__all__ = ["build", "select", "merge", "to_dot", "render", "have_dot", "GraphvizMissing", "INSTALL_HINT",
           "Model", "Vertex", "Edge", "circuit_dot"]

GHOST = {"color": "gray60", "fontcolor": "gray50", "style": "dashed"}
ADDED = {"color": "#1e8449", "fillcolor": "#d5f5e3", "fontcolor": "#145a32"}
REMOVED = {"color": "#c0392b", "fillcolor": "#fdedec", "fontcolor": "#c0392b"}
CHANGED = {"color": "#b9770e", "fillcolor": "#fdebd0"}


def build(c, agents: bool = False) -> Model:
    """The drawing of circuit `c`; agents=True draws every agent of a space table."""
    m = _model.build(c)
    return m if agents else collapse(m, c)


def _graph(m: Model) -> nx.DiGraph:
    g = nx.DiGraph()
    g.add_nodes_from(m.vertices)
    g.add_edges_from((e.src, e.dst) for e in m.edges.values())
    return g


def select(m: Model, level: str | None = None, actuator: str | None = None) -> Model:
    """The part of `m` around a level's modules and/or one actuator's tree; inputs from
    outside the part are drawn as grey ghosts."""
    g = _graph(m)
    keep = set(m.vertices)
    if level is not None:
        seeds = {v.id for v in m.vertices.values() if v.cluster == level and v.id.startswith("module:")}
        part = set(seeds)
        for s in seeds:
            part |= nx.ancestors(g, s) | nx.descendants(g, s)
        keep &= part
    if actuator is not None:
        keep &= nx.ancestors(g, f"actuator:{actuator}") | {f"actuator:{actuator}"}
    out = Model(m.name, m.title + (f" — level {level}" if level else "") + (f" — {actuator}" if actuator else ""))
    out.clusters = {lv: a for lv, a in m.clusters.items() if level is None or lv == level}
    for vid in keep:
        out.add(m.vertices[vid])
    targets = set(keep)
    while targets:  # ghost the outside inputs of kept vertices (and of ghosted split points)
        nxt: set[str] = set()
        for e in m.edges.values():
            if e.dst in targets and (e.src in keep or not e.src.startswith(("sensor:", "signal:", "mono:"))):
                if e.src not in keep and e.src not in out.vertices:
                    v = m.vertices[e.src]
                    out.add(Vertex(v.id, dict(v.attrs, **GHOST), None, None))
                    if v.id.startswith(("split:", "join:")):
                        nxt.add(v.id)
                out.edges[e.key] = e
        targets = nxt
    return out


def _style(attrs: dict[str, str], status: dict[str, str], vertex: bool) -> dict[str, str]:
    a = dict(attrs)
    for k, v in status.items():
        if k == "fillcolor" and not vertex:
            continue
        a[k] = v
    if vertex and "fillcolor" in status and a.get("shape") not in ("plaintext", "point"):
        a["style"] = ",".join(s for s in (a.get("style", ""), "filled") if s)
    if status is REMOVED:
        a["style"] = ",".join(s for s in (a.get("style", ""), "dashed") if s)
        if not vertex:
            a["style"] = "dashed"
    if vertex and a.get("shape") == "point" and "color" in status:
        a["fillcolor"] = status["color"]
    return a


def _shown(v: Vertex) -> dict[str, str]:
    """What a vertex says (layout hints such as `group` excluded)."""
    return {k: x for k, x in v.attrs.items() if k != "group"}


def merge(old: Model, new: Model, changed: dict[str, str]) -> Model:
    """Both versions in one drawing.  `changed`: vertex ids reported changed by semdiff."""
    out = Model(new.name, f"{old.title} → {new.title}" if old.title != new.title else new.title)
    changed = dict(changed)
    for k in list(changed):  # an agent's change colours its space table
        for m in (old, new):
            if k in m.aliases:
                changed.setdefault(m.aliases[k], "~")
    out.clusters = dict(old.clusters)
    out.clusters.update(new.clusters)
    for lv in out.clusters:
        if lv not in old.clusters:
            out.clusters[lv] = dict(out.clusters[lv], color=ADDED["color"], fontcolor=ADDED["color"])
        elif lv not in new.clusters:
            out.clusters[lv] = dict(out.clusters[lv], color=REMOVED["color"], fontcolor=REMOVED["color"], style="rounded,dashed")
    for vid in sorted(set(old.vertices) | set(new.vertices)):
        a, b = old.vertices.get(vid), new.vertices.get(vid)
        if b is None:
            out.add(Vertex(vid, _style(a.attrs, REMOVED, True), a.cluster, a.rank))  # type: ignore[union-attr]
        elif a is None:
            out.add(Vertex(vid, _style(b.attrs, ADDED, True), b.cluster, b.rank))
        elif _shown(a) != _shown(b) or changed.get(vid) == "~" or (a.cluster != b.cluster and vid.startswith("module:")):
            out.add(Vertex(vid, _style(b.attrs, CHANGED, True), b.cluster, b.rank))
        else:
            out.add(b)
    for k in sorted(set(old.edges) | set(new.edges)):
        ea, eb = old.edges.get(k), new.edges.get(k)
        if eb is None:
            out.edges[k] = Edge(ea.src, ea.dst, _style(ea.attrs, REMOVED, False))  # type: ignore[union-attr]
        elif ea is None:
            out.edges[k] = Edge(eb.src, eb.dst, _style(eb.attrs, ADDED, False))
        else:
            out.edges[k] = eb
    out.add(Vertex("legend", {"label": LEGEND, "shape": "plaintext"}, None, "sink"))
    return out


def _legend_row(style: dict[str, str], text: str) -> str:
    fill = style.get("fillcolor", "white")
    color = style.get("fontcolor", style.get("color", "black"))
    return f'<tr><td bgcolor="{fill}"><font color="{color}">{text}</font></td></tr>'


# The key to a `diff -o` drawing (the colours above; removed and added things are dashed/bold outlines).
LEGEND = ('<<table border="0" cellborder="1" cellspacing="0" cellpadding="3">'
          '<tr><td><b>diff</b></td></tr>'
          + _legend_row(ADDED, "added (new only)") + _legend_row(REMOVED, "removed (old only)")
          + _legend_row(CHANGED, "changed") + _legend_row({"fontcolor": "black"}, "unchanged")
          + "</table>>")


def circuit_dot(c, level: str | None = None, actuator: str | None = None, agents: bool = False) -> str:
    m = build(c, agents)
    if level is not None or actuator is not None:
        m = select(m, level, actuator)
    return to_dot(m)
