"""The documentation site: it builds with no warning (Sphinx, -W), every ```hb block
parses, and every Python example in README.md and docs/*.md runs (each page's blocks in
order, one namespace, in a scratch directory that sees the repository's circuits/ and
world/).  The shell examples: tests/test_docs_shell.py.

Sphinx and its extensions are in the `test` extra; under CI a missing one fails."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import ROOT

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```python\n(.*?)^```$", re.S | re.M)


def python_blocks(page: Path) -> list[tuple[int, str]]:
    text = page.read_text(encoding="utf-8")
    return [(text.count("\n", 0, m.start()) + 2, m.group(1)) for m in FENCE.finditer(text)]


def _need(module: str) -> None:
    import importlib.util
    if importlib.util.find_spec(module) is None:
        if os.environ.get("CI"):
            pytest.fail(f"{module} is missing: pip install -e '.[test]'")
        pytest.skip(f"{module} is not installed (pip install -e '.[test]')")


def scratch(tmp_path: Path) -> Path:
    for d in ("circuits", "world"):
        (tmp_path / d).symlink_to(ROOT / d)
    return tmp_path


@pytest.mark.parametrize("page", [p for p in PAGES if python_blocks(p)], ids=lambda p: p.name)
def test_python_examples_run(page: Path, tmp_path, monkeypatch):
    monkeypatch.chdir(scratch(tmp_path))
    ns: dict = {"__name__": "__docs__"}
    for line, code in python_blocks(page):
        try:
            exec(compile(code, f"{page.relative_to(ROOT)}:{line}", "exec"), ns)
        except Exception as e:
            raise AssertionError(f"{page.relative_to(ROOT)}, the example at line {line}: {type(e).__name__}: {e}") from e


def test_the_api_page_has_examples():
    assert len(python_blocks(ROOT / "docs/api.md")) >= 10
    assert python_blocks(ROOT / "README.md"), "README shows the API example"


def test_reference_documents_every_public_name():
    import herbertc
    ref = (ROOT / "docs/reference.md").read_text()
    missing = [n for n in herbertc.__all__ if n != "__version__" and not re.search(rf"[.:]{n}\b", ref)]
    assert not missing, f"docs/reference.md does not document {missing}"


def test_docs_build_with_no_warning(tmp_path):
    for m in ("sphinx", "myst_parser", "sphinxarg"):
        _need(m)
    out = tmp_path / "html"
    r = subprocess.run([sys.executable, "-m", "sphinx", "-E", "-W", "--keep-going", "-q", "-b", "html",
                        str(ROOT / "docs"), str(out)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    cli = (out / "cli-reference.html").read_text(encoding="utf-8")
    from herbertc.cli import build_parser
    sub = next(a for a in build_parser()._actions if a.dest == "cmd")
    headed = set(re.findall(r"<h3>([\w-]+)", cli))
    assert set(sub.choices) <= headed, f"subcommands missing from the CLI reference: {set(sub.choices) - headed}"
    ref = (out / "reference.html").read_text(encoding="utf-8")
    assert "herbertc.load" in ref and "Run.winner" in ref  # autodoc found the docstrings
    lang = (out / "language.html").read_text(encoding="utf-8")
    assert '<span class="k' in lang  # .hb blocks went through herbertc's Pygments lexer


HB_FENCE = re.compile(r"^```hb\n(.*?)^```$", re.S | re.M)
# (page, the block's first line) -> why it is not a sequence of declarations
HB_FRAGMENTS = {
    ("language.md", "bit   u8   s16   bits[16]"): "a list of type expressions",
    ("language.md", "module approach[i in 0..W1, j in 0..H1]"): "`output ...` stands for any transfer function",
}


def test_hb_examples_parse():
    """Every ```hb block in the docs is declarations the parser accepts (a renamed
    keyword fails here), but for the fragments listed in HB_FRAGMENTS."""
    from herbertc.diagnostics import Diagnostics
    from herbertc.parser import parse
    from herbertc.source import SourceFile
    bad, used = [], set()
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for m in HB_FENCE.finditer(text):
            key = next((k for k in HB_FRAGMENTS if k[0] == page.name and m.group(1).startswith(k[1])), None)
            if key:
                used.add(key)
                continue
            diags = Diagnostics()
            parse(SourceFile(f"{page.name}:{text.count(chr(10), 0, m.start()) + 2}", m.group(1)), diags)
            if diags.has_errors:
                bad.append(diags.render().splitlines()[0])
    assert not bad, "\n".join(bad)
    assert used == set(HB_FRAGMENTS), f"HB_FRAGMENTS entries that match no block: {set(HB_FRAGMENTS) - used}"
