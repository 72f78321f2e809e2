"""Editor support: the Pygments lexer (registered as a plugin) tokenises every shipped
circuit without error tokens and classes the keywords; the TextMate grammar in
editors/vscode/ scopes the keywords of the shipped circuits; the problem matcher reads
`herbertc check`'s diagnostics."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from pygments.lexers import get_lexer_by_name, get_lexer_for_filename
from pygments.token import Comment, Error, Keyword, Name, Operator

ROOT = Path(__file__).resolve().parents[1]
CIRCUITS = sorted((ROOT / "circuits").glob("*.hb")) + sorted((ROOT / "tests" / "golden" / "samples").glob("*.hb"))


def test_lexer_is_a_registered_plugin():
    assert type(get_lexer_by_name("hb")).__name__ == "HbLexer"
    assert type(get_lexer_for_filename("navigation.hb")).__name__ == "HbLexer"


@pytest.mark.parametrize("path", CIRCUITS, ids=lambda p: p.name)
def test_lexer_tokenises_circuit_without_errors(path: Path):
    text = path.read_text(encoding="utf-8")
    toks = list(get_lexer_by_name("hb").get_tokens(text))
    assert "".join(v for _, v in toks) == (text if text.endswith("\n") else text + "\n")
    errors = [v for t, v in toks if t in Error]
    assert errors == []
    kinds = {v: t for t, v in toks}
    assert kinds["circuit"] in Keyword.Declaration and kinds["module"] in Keyword.Declaration
    assert any(t in Name.Function for t, _ in toks)  # module names
    code = re.sub(r"#[^\n]*", "", text)
    for word in ("and", "or", "not"):
        if re.search(rf"\b{word}\b", code):
            assert kinds[word] in Operator.Word


def test_lexer_flags_a_bad_character():
    toks = get_lexer_by_name("hb").get_tokens((ROOT / "tests" / "bad" / "04-syntax-bad-character.hb").read_text())
    assert [v for t, v in toks if t in Error] == ["$"]


# --- the TextMate grammar, applied with Python's re (its regexes avoid Oniguruma-only syntax) ---

VSCODE = ROOT / "editors" / "vscode"
GRAMMAR = json.loads((VSCODE / "syntaxes" / "hb.tmLanguage.json").read_text())


def _rules(patterns: list[dict]) -> list[dict]:
    out = []
    for p in patterns:
        if "include" in p:
            out += _rules([GRAMMAR["repository"][p["include"].lstrip("#")]])
        elif "patterns" in p:
            out += _rules(p["patterns"])
        else:
            out.append(dict(p, regex=re.compile(p["match"])))
    return out


RULES = _rules(GRAMMAR["patterns"])


def scopes(text: str) -> dict[int, str]:
    """Offset in `text` -> scope name, the TextMate way: at each position the rule
    matching leftmost wins, ties going to the earlier rule."""
    out: dict[int, str] = {}
    base = 0
    for line in text.split("\n"):
        pos = 0
        while pos < len(line):
            found = [(m.start(), k, m) for k, r in enumerate(RULES) if (m := r["regex"].search(line, pos))]
            if not found:
                break
            _, k, m = min(found, key=lambda f: (f[0], f[1]))
            r = RULES[k]
            if "name" in r:
                for i in range(m.start(), m.end()):
                    out[base + i] = r["name"]
            for g, cap in r.get("captures", {}).items():
                if m.group(int(g)) is not None:
                    for i in range(m.start(int(g)), m.end(int(g))):
                        out[base + i] = cap["name"]
            pos = max(m.end(), pos + 1)
        base += len(line) + 1
    return out


def _words(scope: str) -> set[str]:
    rule = next(r for r in RULES if r.get("name") == scope)
    return set(re.fullmatch(r"\\b\((.*)\)\\b", rule["match"]).group(1).split("|"))


def test_grammar_word_lists_are_the_lexers():
    from herbertc import pygments_lexer as L
    assert _words("keyword.declaration.hb") == set(L.DECLARATIONS)
    assert _words("keyword.control.hb") == set(L.CLAUSES)
    assert _words("keyword.operator.word.hb") == set(L.WORD_OPS)


def test_every_keyword_of_the_language_is_highlighted():
    from herbertc import pygments_lexer as L
    lark = (ROOT / "herbertc" / "grammar" / "hb.lark").read_text()
    literals = set(re.findall(r'"([a-z]+)"', re.sub(r"//[^\n]*", "", lark)))
    known = set(L.DECLARATIONS) | set(L.CLAUSES) | set(L.WORD_OPS) | set(L.TYPES) | {"true", "false"}
    assert literals - known == set()


# the lexer's token class -> the grammar's scope (most specific first)
SCOPE_OF = [(Keyword.Declaration, "keyword.declaration.hb"), (Keyword.Type, "storage.type.hb"),
            (Keyword.Constant, "constant.language.hb"), (Keyword, "keyword.control.hb"),
            (Operator.Word, "keyword.operator.word.hb"), (Name.Function, "entity.name.function.hb"),
            (Comment, "comment.")]


@pytest.mark.parametrize("path", CIRCUITS, ids=lambda p: p.name)
def test_grammar_scopes_keywords_like_the_lexer(path: Path):
    text = path.read_text(encoding="utf-8")
    sc = scopes(text)
    checked = 0
    for start, tok, value in get_lexer_by_name("hb").get_tokens_unprocessed(text):
        want = next((scope for cls, scope in SCOPE_OF if tok in cls), None)  # the first class that holds tok
        if want is None:
            continue
        got = sc.get(start, "")
        assert got == want or (want == "comment." and got.startswith(want)), (value, start, got)
        checked += 1
    assert checked > 20


PROBLEM = json.loads((VSCODE / "package.json").read_text())["contributes"]["problemMatchers"][0]


def test_problem_matcher_reads_check_output():
    from tests.test_cli import run_cli
    rx = re.compile(PROBLEM["pattern"]["regexp"])
    pat = PROBLEM["pattern"]
    seen = 0
    for bad in sorted((ROOT / "tests" / "bad").glob("*.hb")):
        _, _, err = run_cli("check", str(bad))
        heads = [ln for ln in err.splitlines() if re.match(r"^\S.*:\d+:\d+: (error|warning)\[", ln)]
        for ln in heads:
            m = rx.match(ln)
            assert m, ln
            assert m.group(pat["file"]) == str(bad) or m.group(pat["file"]).endswith(".hb")
            assert int(m.group(pat["line"])) >= 1 and m.group(pat["severity"]) in ("error", "warning")
            seen += 1
    assert seen >= len(list((ROOT / "tests" / "bad").glob("*.hb"))) // 2


def test_extension_manifest_points_at_its_files():
    pkg = json.loads((VSCODE / "package.json").read_text())
    c = pkg["contributes"]
    (lang,) = c["languages"]
    (gram,) = c["grammars"]
    assert lang["extensions"] == [".hb"] and gram["language"] == lang["id"] == "hb"
    assert gram["scopeName"] == GRAMMAR["scopeName"] == "source.hb"
    assert (VSCODE / gram["path"]).is_file() and (VSCODE / lang["configuration"]).is_file()
    json.loads((VSCODE / lang["configuration"]).read_text())
    task = json.loads((VSCODE / "example" / ".vscode" / "tasks.json").read_text())["tasks"][0]
    assert task["problemMatcher"] == "$" + PROBLEM["name"]
