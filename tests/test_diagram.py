"""`herbertc diagram`: golden DOT, determinism, locality of changes, figure-3-6 structure,
--level/--actuator, graphviz rendering.  Regenerate goldens: HERBERTC_REGEN=1 pytest tests/test_diagram.py"""
from __future__ import annotations

import difflib
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from herbertc.cli import main
from herbertc.diagram import build, circuit_dot, have_dot, render, select
from herbertc.diagram.dot import quote
from herbertc.driver import compile_file

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"
REGEN = bool(os.environ.get("HERBERTC_REGEN"))
CIRCUITS = sorted((ROOT / "circuits").glob("*.hb"))
SAMPLES = sorted((GOLDEN / "samples").glob("*.hb"))
ALL = CIRCUITS + SAMPLES
needs_dot = pytest.mark.skipif(not have_dot(), reason="graphviz `dot` is not installed (apt-get install graphviz)")


def _golden(src: Path) -> Path:
    sub = "samples/" if src.parent.name == "samples" else ""
    return GOLDEN / "dot" / f"{sub}{src.stem}.dot"


def _copy_imports(src: Path, dest: Path) -> None:
    """An edited copy of a circuit still finds what it imports (its neighbours, circuits/devices/)."""
    if (src.parent / "devices").is_dir():
        shutil.copytree(src.parent / "devices", dest / "devices", dirs_exist_ok=True)
    for other in src.parent.glob("*.hb"):
        if other.name != src.name:
            shutil.copy(other, dest / other.name)


def _compile(path: Path | str):
    res = compile_file(str(path))
    assert res.ok, res.diags.render()
    return res.circuit


def _cli_dot(path: Path, hashseed: str, *extra: str) -> bytes:
    env = dict(os.environ, PYTHONHASHSEED=hashseed)
    out = subprocess.run([sys.executable, "-m", "herbertc.cli", "diagram", str(path), *extra],
                         capture_output=True, env=env, cwd=ROOT)
    assert out.returncode == 0, out.stderr.decode()
    return out.stdout


@pytest.mark.parametrize("src", ALL, ids=lambda p: p.stem)
def test_golden_dot(src: Path) -> None:
    dot = circuit_dot(_compile(src))
    gold = _golden(src)
    if REGEN:
        gold.parent.mkdir(parents=True, exist_ok=True)
        gold.write_text(dot, encoding="utf-8")
    assert gold.exists(), f"no golden for {src.name}: run HERBERTC_REGEN=1 pytest tests/test_diagram.py"
    assert dot == gold.read_text(encoding="utf-8"), \
        f"{gold.relative_to(ROOT)} is stale: review, then HERBERTC_REGEN=1 pytest tests/test_diagram.py"


def test_no_orphan_goldens() -> None:
    want = {_golden(s) for s in ALL}
    have = set((GOLDEN / "dot").rglob("*.dot"))
    assert have - want == set(), "goldens without a circuit; delete them"


@pytest.mark.parametrize("src", ALL, ids=lambda p: p.stem)
def test_dot_byte_identical_across_runs(src: Path) -> None:
    """Two processes with different hash seeds (set/dict iteration order) agree byte for byte."""
    assert _cli_dot(src, "1") == _cli_dot(src, "2")


# graphviz 2.43's dot fails on the whole of herbert.hb ("trouble in init_rank"; the
# diagram command reports it as an error, tests/test_creature.py): docs/creature.md, "Not done"
DOT_FAILS = "graphviz 2.43 cannot lay out the whole of herbert.hb (trouble in init_rank)"
DRAWN = [pytest.param(p, marks=pytest.mark.xfail(strict=False, reason=DOT_FAILS)) if p.stem == "herbert" else p
         for p in CIRCUITS]


@needs_dot
@pytest.mark.parametrize("src", DRAWN, ids=lambda p: p.stem)
def test_svg_byte_identical_across_runs(src: Path, tmp_path: Path) -> None:
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    _cli_dot(src, "1", "-o", str(a))
    _cli_dot(src, "3", "-o", str(b))
    assert a.read_bytes() == b.read_bytes()
    assert b"<svg" in a.read_bytes()


def _param_edits() -> list[tuple[Path, str, str]]:
    """(circuit, declared module, param) for every module parameter of every circuit;
    an array (`module veer[i in 0..15]`) is one declaration."""
    out: set[tuple[Path, str, str]] = set()
    for src in ALL:
        res = compile_file(str(src))
        if not res.ok:
            continue  # test_golden_dot reports it
        for m in res.circuit.modules.values():
            if m.span.file == str(src):  # declared in this file (not in one it imports)
                out |= {(src, m.array or m.name, p.name.split(".")[-1]) for p in m.params}
    return sorted(out)


@pytest.mark.parametrize("src,module,param", _param_edits(), ids=lambda x: getattr(x, "stem", x))
def test_param_edit_changes_only_that_modules_lines(src: Path, module: str, param: str, tmp_path: Path) -> None:
    text = src.read_text()
    pat = re.compile(rf"(param {param}\s*(:\s*\w+\s*)?=\s*)(\d+(?:\.\d+)?)")
    decl = re.search(rf"module {re.escape(module)}\b.*?\n(.*?)\n\s*}}", text, re.S)
    assert decl, module
    body = decl.group(1)
    # a duration or untyped number: + 0.5; a typed integer (`param renew : u8 = 0`): + 1
    new_body, n = pat.subn(lambda m: m.group(1) + (str(int(m.group(3)) + 1) if m.group(2) else str(float(m.group(3)) + 0.5)),
                           body, count=1)
    if n == 0:
        pytest.skip(f"{module}.{param} is not a numeric literal")
    edited = tmp_path / src.name
    edited.write_text(text.replace(body, new_body, 1))
    _copy_imports(src, tmp_path)
    old_c = _compile(src)
    drawn = build(old_c).aliases  # an array's agents are drawn as one space-table box
    elements = {drawn.get(m.key, m.key) for m in old_c.modules.values() if (m.array or m.name) == module}
    old_lines = circuit_dot(old_c).splitlines()
    new_lines = circuit_dot(_compile(edited)).splitlines()
    changed = [ln for ln in difflib.unified_diff(old_lines, new_lines, lineterm="", n=0)
               if ln[:1] in "+-" and not ln.startswith(("+++", "---"))]
    assert len(changed) == 2 * len(elements), changed  # each element: one line out, one line in
    assert {ln[1:].strip().split(" ", 1)[0] for ln in changed} == \
        {quote(k) for k in elements}, changed


def test_hand_reads_like_figure_3_6() -> None:
    m = build(_compile(ROOT / "circuits" / "hand.hb"))
    assert set(m.clusters) == {"Grip", "Cradle"}
    grip = {v.id for v in m.vertices.values() if v.cluster == "Grip"}
    assert {"module:claw", "module:grab", "module:deposit"} <= grip
    # suppressors are circles marked S; the dominant enters from the side (north), the inferior from the west
    s = m.vertices["node:hand.S_deposit"].attrs
    assert (s["shape"], s["label"]) == ("circle", "S")
    ports = {(e.src, e.dst): e.attrs.get("headport") for e in m.edges.values()}
    assert ports[("module:deposit", "node:hand.S_deposit")] == "n"
    assert ports[("node:hand.S_grab", "node:hand.S_deposit")] == "w"
    # the bundle splits into open/close; CRUSH and SPREAD each inject on one wire
    split = next(v for v in m.vertices if v.startswith("split:"))
    lanes = {e.attrs.get("label"): e.dst for e in m.edges.values() if e.src == split}
    assert lanes == {"open": "node:hand.P_crush", "close": "node:hand.P_spread"}
    assert ports[("module:crush", "node:hand.P_crush")] == "n"
    assert ports[("module:spread", "node:hand.P_spread")] == "n"
    join = split.replace("split:", "join:")
    assert ("node:hand.S_deposit", split) in ports and (join, "node:hand.S_excess") in ports
    # mode memory marked with its duration; derived predicates are their own nodes
    hold = _compile(ROOT / "circuits" / "hand.hb").params["deposit.hold"].source_text
    assert f"mode: retrig for hold = {hold}" in m.vertices["module:deposit"].attrs["label"]
    assert m.vertices["module:deposit"].attrs["peripheries"] == "2"
    assert "peripheries" not in m.vertices["module:grab"].attrs
    assert ("signal:force_hi", "module:crush") in ports and ("sensor:force", "signal:force_hi") in ports
    assert m.vertices["sensor:beam"].rank == "source" and m.vertices["actuator:hand"].rank == "sink"


def test_every_node_kind_has_its_mark() -> None:
    m = build(_compile(GOLDEN / "samples" / "kinds.hb"), agents=True)
    labels = {v.attrs["label"] for k, v in m.vertices.items() if k.startswith("node:")}
    assert {"S", "I", "OR", "AN"} <= labels and any(lb.startswith("W") for lb in labels)
    assert "packets every 100 ms" in m.vertices["module:veer[0]"].attrs["label"]
    assert "packets once" in m.vertices["module:flash"].attrs["label"]
    assert "mono:startle" in m.vertices
    edges = {(e.src, e.dst): e.attrs for e in m.edges.values()}
    assert edges[("module:block", "node:lamp.AN_block")]["headport"] == "n"  # the blocker from the side
    assert {edges[(s, "actuator:grip")]["label"] for s, d in edges if d == "actuator:grip"} == {"open", "close"}


def test_a_space_table_is_one_box_with_one_node_per_actuator() -> None:
    c = _compile(ROOT / "circuits" / "navigation.hb")
    m = build(c)
    assert not any(k.startswith("module:veer[") or k.startswith("node:rotate.S_veer[") for k in m.vertices)
    assert "VEER[0..15]" in m.vertices["table:veer"].attrs["label"]
    assert "space table: 16 agents" in m.vertices["table:veer"].attrs["label"]
    edges = {(e.src, e.dst) for e in m.edges.values()}
    assert ("table:veer", "tablenode:rotate.veer") in edges and ("signal:free", "table:veer") in edges
    # the chain stays one wire: VEER's node feeds SHY's, whose inferior is SHY_POINT's, then HUG's
    assert ("tablenode:rotate.shy", "tablenode:rotate.veer") in edges
    assert ("tablenode:rotate.shy_point", "tablenode:rotate.shy") in edges
    assert ("tablenode:rotate.hug", "tablenode:rotate.shy_point") in edges
    assert m.aliases["module:veer[3]"] == "table:veer"
    full = build(c, agents=True)
    assert "module:veer[3]" in full.vertices and not any(k.startswith("table:") for k in full.vertices)


def test_a_changed_agent_colours_its_table(tmp_path: Path, capsys) -> None:
    from herbertc.diagram import merge
    old = _compile(ROOT / "circuits" / "navigation.hb")
    src = (ROOT / "circuits" / "navigation.hb").read_text().replace("param hold = 1 s", "param hold = 2 s")
    p = tmp_path / "navigation.hb"
    p.write_text(src)
    _copy_imports(ROOT / "circuits" / "navigation.hb", tmp_path)
    new = _compile(p)
    from herbertc.semdiff import changed_keys, diff_circuits
    m = merge(build(old), build(new), changed_keys(diff_circuits(old, new)))
    assert m.vertices["table:veer"].attrs.get("fillcolor") == "#fdebd0"   # amber: changed
    assert "fillcolor" not in m.vertices["table:hug"].attrs


def test_select_actuator_draws_only_its_tree() -> None:
    m = select(build(_compile(GOLDEN / "samples" / "kinds.hb")), actuator="lamp")
    mods = {v for v in m.vertices if v.startswith("module:")}
    assert mods == {"module:flash", "module:glow", "module:dim", "module:block"}
    assert {v for v in m.vertices if v.startswith("actuator:")} == {"actuator:lamp"}
    assert "mono:startle" in m.vertices and "sensor:n" not in m.vertices


def test_select_level_ghosts_outside_inputs() -> None:
    m = select(build(_compile(ROOT / "circuits" / "hand.hb")), level="Cradle")
    assert set(m.clusters) == {"Cradle"}
    assert m.vertices["module:excess"].attrs.get("style") != "dashed"
    # the Grip side of the tree appears as grey ghosts, the Grip modules do not
    assert m.vertices["node:hand.S_deposit"].attrs["style"] == "dashed"
    assert "module:grab" not in m.vertices and "sensor:beam" not in m.vertices


def test_quote_escapes_dot_strings() -> None:
    assert quote('a"b\\c\nd') == '"a\\"b\\\\c\\nd"'


def test_html_labels_are_escaped() -> None:
    dot = circuit_dot(_compile(ROOT / "circuits" / "hand.hb"))
    assert "force &lt; -LO" in dot and "force < -LO" not in dot


def test_cli_unknown_level_is_usage_error(capsys) -> None:
    assert main(["diagram", str(ROOT / "circuits" / "hand.hb"), "--level", "Gripp"]) == 2
    assert "did you mean 'Grip'" in capsys.readouterr().err


def test_cli_bad_extension_is_usage_error(tmp_path: Path) -> None:
    assert main(["diagram", str(ROOT / "circuits" / "hand.hb"), "-o", str(tmp_path / "x.gif")]) == 2


def test_cli_without_dot(tmp_path: Path, monkeypatch, capsys) -> None:
    import herbertc.diagram.dot as d
    monkeypatch.setattr(d.shutil, "which", lambda name: None)
    hand = str(ROOT / "circuits" / "hand.hb")
    assert main(["diagram", hand, "-o", str(tmp_path / "h.dot")]) == 0
    assert (tmp_path / "h.dot").read_text() == circuit_dot(_compile(hand))
    assert main(["diagram", hand, "-o", str(tmp_path / "h.svg")]) == 2  # a format this machine cannot draw: usage
    assert "install graphviz" in capsys.readouterr().err and not (tmp_path / "h.svg").exists()


@needs_dot
def test_svg_shows_modules_and_clusters(tmp_path: Path) -> None:
    out = tmp_path / "hand.svg"
    assert main(["diagram", str(ROOT / "circuits" / "hand.hb"), "-o", str(out)]) == 0
    svg = out.read_text()
    for word in ("CLAW", "GRAB", "DEPOSIT", "EXCESS", "CRUSH", "SPREAD", "Grip", "Cradle", ">open<", ">close<"):
        assert word in svg, word
    png = tmp_path / "hand.png"
    assert main(["diagram", str(ROOT / "circuits" / "hand.hb"), "--actuator", "hand", "-o", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _dot_version() -> str:
    out = subprocess.run(["dot", "-V"], capture_output=True, text=True)
    m = re.search(r"version (\S+)", out.stderr + out.stdout)
    return m.group(1) if m else "?"


@needs_dot
@pytest.mark.parametrize("src", DRAWN, ids=lambda p: p.stem)
def test_docs_diagrams_are_current(src: Path) -> None:
    svg = ROOT / "docs" / "diagrams" / f"{src.stem}.svg"
    data = render(circuit_dot(_compile(src)), "svg")
    if REGEN:
        svg.parent.mkdir(parents=True, exist_ok=True)
        svg.write_bytes(data)
    assert svg.exists(), f"docs/diagrams/{svg.name} missing: HERBERTC_REGEN=1 pytest tests/test_diagram.py"
    stale = f"docs/diagrams/{svg.name} is stale: HERBERTC_REGEN=1 pytest tests/test_diagram.py"
    # what the diagram says (its nodes, edges, clusters and texts) does not depend on graphviz's
    # version; coordinates do, so bytes are compared only when the versions match
    assert svg_content(svg.read_bytes()) == svg_content(data), stale
    made_by = re.search(rb"graphviz version (\S+)", svg.read_bytes())
    if made_by is not None and made_by.group(1).decode() == _dot_version():
        assert svg.read_bytes() == data, stale


def svg_content(svg: bytes) -> list[str]:
    """An SVG's titles (node, edge and cluster ids) and texts, sorted: its layout-free content."""
    text = svg.decode("utf-8")
    return sorted(re.findall(r"<title>(.*?)</title>", text) + re.findall(r"<text[^>]*>(.*?)</text>", text))


def test_svg_content_ignores_layout_but_not_labels() -> None:
    a = b'<g><title>module:grab</title><text x="1" y="2">GRAB</text></g>'
    assert svg_content(a) == svg_content(a.replace(b'x="1"', b'x="7.5"'))
    assert svg_content(a) != svg_content(a.replace(b"GRAB", b"GRIP"))
