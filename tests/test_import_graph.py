"""The import graph among herbertc/, runtime/ and world/ has no cycles.

Every `import` and `from ... import` counts, at module level and inside functions (a lazy
import still ties the two modules together: it only hides the cycle until the call), and
so do the subcommand modules cli.py loads by name (SUBCOMMANDS).  Not counted: the
implicit import of a module's parent package (every `herbertc.diagram.dot` would otherwise
"import" `herbertc.diagram`, which imports it back) and third-party modules.
"""
from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"herbertc": ROOT / "herbertc", "herbertc.runtime": ROOT / "runtime", "herbertc.world": ROOT / "world"}


def modules() -> dict[str, Path]:
    out = {}
    for pkg, d in PACKAGES.items():
        for f in d.rglob("*.py"):
            rel = f.relative_to(d).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            out[".".join([pkg, *parts])] = f
    return out


def _resolve(name: str, known: set[str]) -> str | None:
    while name and name not in known:  # `from herbertc.types import BitT` -> herbertc.types
        name = name.rpartition(".")[0]
    return name or None


def import_graph() -> nx.DiGraph:
    mods = modules()
    known = set(mods)
    g = nx.DiGraph()
    g.add_nodes_from(known)
    for mod, path in mods.items():
        is_pkg = path.name == "__init__.py"
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        for node in ast.walk(tree):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = mod if is_pkg else mod.rpartition(".")[0]
                    for _ in range(node.level - 1):
                        base = base.rpartition(".")[0]
                    src = f"{base}.{node.module}" if node.module else base
                else:
                    src = node.module or ""
                targets = [f"{src}.{a.name}" if f"{src}.{a.name}" in known else src for a in node.names]
            elif isinstance(node, ast.Assign) and mod == "herbertc.cli" and \
                    any(isinstance(t, ast.Name) and t.id == "SUBCOMMANDS" for t in node.targets):
                targets = list(ast.literal_eval(node.value))
            for t in targets:
                r = _resolve(t, known)
                if r is not None and r != mod and not mod.startswith(r + "."):
                    g.add_edge(mod, r)
    return g


def test_the_graph_sees_known_imports() -> None:
    g = import_graph()
    assert g.has_edge("herbertc.cli", "herbertc.cli_review")  # via SUBCOMMANDS
    assert g.has_edge("herbertc.runtime.cosim", "herbertc.world.office")  # relative, module level
    assert g.has_edge("herbertc.api", "herbertc.runtime.world_run")  # inside a function


def test_no_import_cycles() -> None:
    cycles = [sorted(c) for c in nx.strongly_connected_components(import_graph()) if len(c) > 1]
    assert not cycles, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in cycles)


def test_layers() -> None:
    """world/ (the simulated robot) never imports runtime/ (which drives it); only
    `python -m herbertc` imports the command line, whose subcommand modules never import it back."""
    g = import_graph()
    bad = [(a, b) for a, b in g.edges if a.startswith("herbertc.world.") and b.startswith("herbertc.runtime.")]
    bad += [(a, b) for a, b in g.edges if b == "herbertc.cli" and a != "herbertc.__main__"]
    assert not bad, bad
