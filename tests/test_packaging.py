"""The distribution ships every package and data file (runtime/ and world/ inside herbertc)."""
from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_is_listed():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    dirs = cfg["package-dir"]
    listed = set(cfg["packages"])
    found = set()
    for pkg_root, src in dirs.items():
        base = ROOT / src
        for init in base.rglob("__init__.py"):
            rel = init.parent.relative_to(base)
            name = ".".join([pkg_root, *rel.parts]) if rel.parts else pkg_root
            if not any(part.startswith((".", "__")) for part in rel.parts):
                found.add(name)
    # subpackages of herbertc.runtime/world live under their own roots, not under herbertc/
    found = {f for f in found if not (f.startswith("herbertc.runtime.") or f.startswith("herbertc.world.")) or f in listed}
    assert found <= listed, f"packages missing from pyproject.toml: {sorted(found - listed)}"
    assert {"herbertc.runtime", "herbertc.world"} <= listed
    assert dirs["herbertc.runtime"] == "runtime" and dirs["herbertc.world"] == "world"


def test_data_files_are_declared():
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]
    assert "*.lark" in cfg["herbertc.grammar"]
    assert {"scenarios/*.toml", "robots/*.toml"} <= set(cfg["herbertc.world"])
