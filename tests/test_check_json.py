"""`herbertc check --format json`: every bad example's diagnostics validate against the
schema in docs/ and agree with the text rendering (same file:line:col, code, message)."""
from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import pytest

from tests.test_cli import run_cli

ROOT = Path(__file__).resolve().parents[1]
SCHEMA = json.loads((ROOT / "docs" / "schema" / "diagnostics.schema.json").read_text())
BAD = sorted((ROOT / "tests" / "bad").glob("*.hb"))
HEAD = re.compile(r"^(\S+):(\d+):(\d+): (error|warning)\[(\w+)\]: (.*)$", re.M)


def test_schema_is_valid():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.mark.parametrize("bad", BAD, ids=lambda p: p.name)
def test_json_matches_text(bad: Path):
    rc_t, _, text = run_cli("check", str(bad))
    rc_j, out, err = run_cli("check", "--format", "json", str(bad))
    assert rc_j == rc_t and err == ""
    items = json.loads(out)
    jsonschema.validate(items, SCHEMA)
    heads = [(f, int(l), int(c), s, code, m) for f, l, c, s, code, m in HEAD.findall(text)]
    assert [(d["file"], d["line"], d["column"], d["severity"], d["code"], d["message"])
            for d in items if d["line"] is not None] == heads
    assert sum(len(d["notes"]) for d in items) == text.count("  note: ")
    assert sum(d["help"] is not None for d in items) == text.count("  help: ")


def test_clean_circuits_give_empty_array():
    files = [str(p) for p in sorted((ROOT / "circuits").glob("*.hb"))]
    rc, out, _ = run_cli("check", "--format", "json", *files)
    assert rc == 0 and json.loads(out) == []


@pytest.mark.parametrize("override", ["nosuch", "nosuch=3"])
def test_bad_override_has_no_position(override):
    snail = str(ROOT / "circuits" / "snail.hb")
    rc, out, _ = run_cli("check", "--format", "json", "-P", override, snail)
    items = json.loads(out)
    jsonschema.validate(items, SCHEMA)
    assert items and items[0]["code"] == "E0601" and items[0]["line"] is None
    assert rc == run_cli("check", "-P", override, snail)[0] == 2  # a usage error, as in the text form


def test_schema_rejects_a_wrong_shape():
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate([{"file": "x.hb", "line": 0, "column": 1, "end": None, "severity": "fatal",
                              "code": "E1", "message": "m", "notes": [], "help": None}], SCHEMA)


def test_hardware_budget_warnings_in_json_match_the_text():
    nav = str(ROOT / "circuits" / "navigation.hb")
    rc_t, _, text = run_cli("check", "--hardware", nav)
    rc_j, out, _ = run_cli("check", "--hardware", "--format", "json", nav)
    items = json.loads(out)
    jsonschema.validate(items, SCHEMA)
    assert rc_t == rc_j == 0 and items and {d["code"] for d in items} == {"W0901"}
    assert [(d["line"], d["message"]) for d in items] == [(int(l), m) for _, l, _, _, _, m in HEAD.findall(text)]
