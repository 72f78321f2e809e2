"""The diagram `herbertc diagram` draws, as inline SVG whose groups the page can find:
each vertex and edge gets a DOT `id` (graphviz copies it onto the SVG <g>), which
changes nothing in the layout."""
from __future__ import annotations

import copy
import re

from herbertc.diagram import GraphvizMissing, Model, render, to_dot


def diagram_svg(m: Model) -> tuple[str, dict[str, str], dict[tuple[str, str], list[str]]]:
    """(svg text, vertex id -> svg id, (src, dst) -> svg edge ids).  Without graphviz
    the svg text is "" and the page says so."""
    m = copy.deepcopy(m)
    vids: dict[str, str] = {}
    for i, vid in enumerate(sorted(m.vertices)):
        vids[vid] = f"v{i}"
        m.vertices[vid].attrs["id"] = f"v{i}"
    eids: dict[tuple[str, str], list[str]] = {}
    for i, key in enumerate(sorted(m.edges, key=lambda k: (k[0], k[1], k[2]))):
        e = m.edges[key]
        e.attrs["id"] = f"e{i}"
        eids.setdefault((e.src, e.dst), []).append(f"e{i}")
    try:
        svg = render(to_dot(m), "svg").decode("utf-8")
    except GraphvizMissing:
        return "", vids, eids
    svg = svg[svg.index("<svg"):]  # no XML prolog or DOCTYPE (its DTD URL is not fetched, but why keep it)
    svg = re.sub(r"<!--.*?-->\n?", "", svg, flags=re.S)
    return svg, vids, eids
