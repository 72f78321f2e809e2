"""Model -> DOT text, deterministically: one statement per line, sorted, no
timestamps; a vertex's attributes sit on its own line, so changing one module
changes only that module's line.  Rendering runs graphviz's `dot`."""
from __future__ import annotations

import shutil

from .model import Model, Vertex

GRAPH_ATTRS = {"rankdir": "LR", "newrank": "true", "nodesep": "0.25", "ranksep": "0.45", "splines": "spline",
               "fontname": "Helvetica", "fontsize": "12", "labelloc": "t", "start": "1"}
NODE_ATTRS = {"fontname": "Helvetica", "fontsize": "11", "margin": "0.08,0.04"}
EDGE_ATTRS = {"arrowsize": "0.6", "fontname": "Helvetica"}
CLUSTER_ATTRS = {"style": "rounded", "color": "gray50", "fontname": "Helvetica-Bold", "fontsize": "12", "labeljust": "l"}


def quote(s: str) -> str:
    """A DOT double-quoted id/string."""
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _value(k: str, v: str) -> str:
    if k == "label" and v.startswith("<") and v.endswith(">"):
        return v  # HTML label, already escaped
    return quote(v)


def attr_list(attrs: dict[str, str]) -> str:
    items = [f"{k}={_value(k, v)}" for k, v in sorted(attrs.items()) if v != ""]
    return f" [{', '.join(items)}]" if items else ""


def _vertex_line(v: Vertex, indent: str) -> str:
    return f"{indent}{quote(v.id)}{attr_list(v.attrs)};"


def to_dot(m: Model) -> str:
    out = [f"digraph {quote(m.name)} {{",
           f"  graph{attr_list(dict(GRAPH_ATTRS, label=m.title))};",
           f"  node{attr_list(NODE_ATTRS)};",
           f"  edge{attr_list(EDGE_ATTRS)};"]
    by_cluster: dict[str | None, list[Vertex]] = {}
    for v in m.vertices.values():
        by_cluster.setdefault(v.cluster if v.cluster in m.clusters else None, []).append(v)
    for lv in sorted(m.clusters):
        members = sorted(by_cluster.get(lv, []), key=lambda v: v.id)
        if not members:
            continue
        out.append(f"  subgraph {quote('cluster_level:' + lv)} {{")
        out.append(f"    graph{attr_list(dict(CLUSTER_ATTRS, **m.clusters[lv]))};")
        out += [_vertex_line(v, "    ") for v in members]
        out.append("  }")
    rest = sorted(by_cluster.get(None, []), key=lambda v: v.id)
    out += [_vertex_line(v, "  ") for v in rest]
    for rank in ("source", "sink"):
        ids = [quote(v.id) for v in rest if v.rank == rank]
        if ids:
            out.append(f"  {{ rank={rank}; {'; '.join(ids)}; }}")
    for e in sorted(m.edges.values(), key=lambda e: (e.src, e.dst, sorted(e.attrs.items()))):
        out.append(f"  {quote(e.src)} -> {quote(e.dst)}{attr_list(e.attrs)};")
    out.append("}")
    return "\n".join(out) + "\n"


class GraphvizMissing(Exception):
    pass


class GraphvizFailed(GraphvizMissing):
    """dot ran and could not lay the graph out (graphviz 2.43's "trouble in init_rank" on
    the whole of herbert.hb): reported like a missing dot -- the .dot output still works."""


INSTALL_HINT = ("graphviz's `dot` program is not installed; -o FILE.dot works without it.\n"
                "  help: install graphviz: `apt-get install graphviz` (Debian/Ubuntu), `brew install graphviz` (macOS), "
                "`conda install graphviz`; see https://graphviz.org/download/")


def have_dot() -> bool:
    return shutil.which("dot") is not None


def render(dot_text: str, fmt: str) -> bytes:
    """Lay out and render with graphviz (`fmt`: svg, png, pdf)."""
    if not have_dot():
        raise GraphvizMissing(INSTALL_HINT)
    import graphviz
    try:
        return graphviz.Source(dot_text).pipe(format=fmt)
    except graphviz.CalledProcessError as e:
        err = (e.stderr or b"").decode(errors="replace").strip().splitlines()
        raise GraphvizFailed(f"graphviz's dot could not lay this diagram out ({err[0] if err else e}); "
                             "-o FILE.dot works, and --actuator NAME draws one resource's network") from None
