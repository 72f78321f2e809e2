"""mypy over herbertc/, runtime/ and world/, against a baseline that only shrinks.

The three directories are checked as the installed package (herbertc, herbertc.runtime,
herbertc.world: pyproject's package-dir), through a tree of symlinks under .mypy_cache/
(git-ignored, as is mypy's incremental cache beside it).  More errors than
tests/mypy-baseline.txt fails; fewer fails too, asking for the baseline to be lowered,
so that a fixed error stays fixed.  Settings: [tool.mypy] in pyproject.toml.
"""
from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "tests" / "mypy-baseline.txt"
CACHE = ROOT / ".mypy_cache"


def layout() -> Path:
    """.mypy_cache/layout/herbertc: herbertc/'s entries plus runtime/ and world/, as installed."""
    pkg = CACHE / "layout" / "herbertc"
    pkg.mkdir(parents=True, exist_ok=True)
    want = {p.name: p for p in (ROOT / "herbertc").iterdir() if p.name != "__pycache__"}
    want.update(runtime=ROOT / "runtime", world=ROOT / "world")
    for old in pkg.iterdir():
        if old.name not in want or not old.is_symlink() or old.resolve() != want[old.name].resolve():
            old.unlink()
    for name, target in want.items():
        if not (pkg / name).is_symlink():
            (pkg / name).symlink_to(target)
    return pkg.parent


def baseline() -> int:
    return int(re.search(r"\d+", BASELINE.read_text(encoding="utf-8")).group(0))


@pytest.mark.skipif(importlib.util.find_spec("mypy") is None, reason="mypy is not installed (pip install -e '.[test]')")
def test_type_errors_do_not_grow():
    r = subprocess.run([sys.executable, "-m", "mypy", "-p", "herbertc", "--cache-dir", str(CACHE),
                        "--config-file", str(ROOT / "pyproject.toml"), "--no-error-summary", "--no-pretty"],
                       cwd=layout(), capture_output=True, text=True, env=dict(os.environ, MYPY_FORCE_COLOR="0"))
    errors = [line for line in r.stdout.splitlines() if ": error:" in line]
    assert r.returncode in (0, 1), r.stdout + r.stderr  # 2: mypy itself failed
    limit = baseline()
    assert len(errors) <= limit, (f"{len(errors)} mypy errors, baseline {limit}: fix the new ones\n"
                                  + "\n".join(errors))
    assert len(errors) == limit, (f"{len(errors)} mypy errors, fewer than the baseline {limit}: "
                                  f"write {len(errors)} into {BASELINE.relative_to(ROOT)}")
