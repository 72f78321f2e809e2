"""A drawn circuit as an object: the DOT text, rendered on demand (graphviz), shown inline
by Jupyter (`_repr_svg_`) and saved by suffix.  `herbertc diagram -o` saves through it."""
from __future__ import annotations

from pathlib import Path

FORMATS = ("dot", "svg", "png", "pdf")


class Diagram:
    """The subsumption diagram of a circuit (what `herbertc diagram` draws)."""

    def __init__(self, dot: str, title: str = ""):
        self.dot = dot  # deterministic DOT text (herbertc/diagram/dot.py)
        self.title = title
        self._svg: str | None = None

    def render(self, fmt: str) -> bytes:
        """The diagram as `fmt` ("svg", "png" or "pdf"); needs graphviz's `dot`
        (GraphvizMissing otherwise); "dot" is the text itself."""
        if fmt == "dot":
            return self.dot.encode("utf-8")
        from .dot import render
        return render(self.dot, fmt)

    def svg(self) -> str:
        if self._svg is None:
            self._svg = self.render("svg").decode("utf-8")
        return self._svg

    def _repr_svg_(self) -> str:  # Jupyter shows the picture inline
        return self.svg()

    def save(self, path: str | Path) -> Path:
        """Write the diagram to `path` (atomically); the suffix picks the format:
        .dot (no graphviz needed), .svg, .png or .pdf."""
        from herbertc.outputs import atomic_write
        fmt = Path(path).suffix.lower().lstrip(".")
        if fmt not in FORMATS:
            raise ValueError(f"{path}: a diagram is saved as {', '.join('.' + f for f in FORMATS)}")
        atomic_write(path, self.dot if fmt == "dot" else self.render(fmt))
        return Path(path)

    def __repr__(self) -> str:
        return f"<Diagram {self.title}: {self.dot.count(chr(10))} lines of DOT>"
