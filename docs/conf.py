"""Sphinx configuration of the herbertc documentation site.

Built by tests/test_docs.py with warnings as errors (`python -m sphinx -W -b html docs OUT`);
the pages are the Markdown files of docs/ (MyST), the API reference comes from the
docstrings (autodoc + napoleon), the CLI reference from the argparse definitions
(sphinx-argparse), and ```hb blocks are highlighted by herbertc's own Pygments lexer.
"""
from __future__ import annotations

import herbertc

project = "herbertc"
release = version = herbertc.__version__
author = "the herbertc authors"
copyright = "the herbertc authors"

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.napoleon", "sphinxarg.ext"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "figures/**", "schema/**"]
myst_heading_anchors = 4  # `cli.md#units` links resolve to the heading's slug
myst_enable_extensions = ["colon_fence"]

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "undoc-members": False}
napoleon_google_docstring = True
napoleon_numpy_docstring = False

html_theme = "alabaster"
html_title = f"herbertc {release}"
html_static_path: list[str] = []
# the pages link to the repository's files (circuits/, herbertc/...): not documents
suppress_warnings: list[str] = []
pygments_style = "sphinx"

# Pages kept beside the code they describe, included into the site as documents: a link
# to one from docs/ goes to its site page (GitHub, reading docs/ as files, follows the
# original link).
REPO_PAGES = {"../herbertc/backend_c/README.md": "backend-c.md"}


def _link_repo_pages(app, docname, source) -> None:
    for path, page in REPO_PAGES.items():
        source[0] = source[0].replace(f"]({path})", f"]({page})")


def setup(app):
    app.connect("source-read", _link_repo_pages)
