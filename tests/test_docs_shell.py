"""Every shell example in README.md and docs/*.md (the ```sh blocks) runs and exits 0.

Each page's commands run in order in one scratch directory that sees the repository's
circuits/, world/, editors/, bench/ and tests/ (so a later command reads what an earlier
one wrote), with this interpreter's `herbertc` and `python` first on PATH.  A command
that takes minutes (a GIF animation, an experiment campaign), installs or writes outside the scratch directory is in SKIP with its
reason; it is still checked without running it: every `herbertc ...` in it is parsed by
the CLI's own argparse (a renamed flag or subcommand fails), every `python -m MOD` must
import, every `python FILE` and path named must exist, every `pip install '.[EXTRA]'`
extra must be in pyproject.toml.

A fence with no language whose first line is a command must say what it is: ```sh (runs
here) or ```text (a synopsis, not run)."""
from __future__ import annotations

import importlib.util
import os
import re
import shlex
import shutil
import subprocess
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

import pytest

from helpers import ROOT, c_backend_available

PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\w*)\n(.*?)^```$", re.S | re.M)
PROGRAMS = ("herbertc ", "python ", "pip ", "cc ", "pygmentize ")

# (page, a regex the command matches from its start) -> why it is only parsed, not run
ANIMATION = "a 120 s world run drawn as a GIF: minutes (the same run without --animate runs in viewer.md)"
SKIP: dict[tuple[str, str], str] = {
    ("README.md", r"herbertc simulate .* --animate"): ANIMATION,
    ("navigation.md", r"herbertc simulate .* --animate"): ANIMATION,
    ("world.md", r"python -m herbertc\.world\.plot .* --animate"): "draws a 120 s run as a GIF: minutes",
    ("README.md", r"pip install -e \.$"): "installs into the environment the tests run in",
    ("README.md", r"pip install -e '\.\[test\]'$"): "installs into the environment the tests run in",
    ("README.md", r"python -m pytest"): "the test suite itself",
    ("testing.md", r"pip install -e '\.\[test\]'$"): "installs into the environment the tests run in",
    ("testing.md", r"(HERBERTC_\w+=\w+ )?python -m pytest"): "the test suite itself",
    ("arm.md", "herbertc experiment run"): "an experiment campaign: minutes per experiment",
    ("arm.md", r"python -m herbertc\.experiment\.arm_figures"): "reads the campaign's store (skipped above)",
    ("creature.md", "for s in"): "an experiment campaign: minutes per seed",
    ("creature.md", "python -c"): "reads the campaign's store (skipped above)",
    ("editors.md", "ln -s"): "writes into the user's ~/.vscode",
    ("experiments.md", "herbertc experiment"): "the experiment campaign behind the page: tens of minutes",
    ("multiprocessor.md", "herbertc experiment run"): "the asynchrony campaign: tens of minutes",
    ("multiprocessor.md", r"python -m herbertc\.experiment\.hardware"): "reads the campaign's store (skipped above)",
    ("navigation.md", r"python tests/test_navigation_generated\.py"): "30-100 world trials: minutes",
    ("navigation.md", "NAV_CIRCUIT="): "a pattern (COPY.hb, ...), not a command",
    ("world.md", r"python bench/world\.py"): "a benchmark: three 120 s runs, timed",
}


@dataclass(frozen=True)
class Command:
    page: str
    line: int
    text: str

    def skipped(self) -> str | None:
        return next((why for (page, pattern), why in SKIP.items()
                     if page == self.page and re.match(pattern, self.text, re.S)), None)


def fences(page: Path) -> list[tuple[str, int, str]]:
    """(language, line of the first line inside, body) of every fenced block."""
    text = page.read_text(encoding="utf-8")
    return [(m.group(1), text.count("\n", 0, m.start()) + 2, m.group(2)) for m in FENCE.finditer(text)]


def _complete(buf: str) -> bool:
    if buf.rstrip().endswith("\\"):
        return False
    try:
        shlex.split(buf, comments=True)
    except ValueError:  # an open quote: the command goes on (python -c '...')
        return False
    return True


def commands(page: Path) -> list[Command]:
    out: list[Command] = []
    for lang, first, body in fences(page):
        if lang != "sh":
            continue
        buf, start = "", first
        for i, line in enumerate(body.splitlines()):
            if not buf:
                if not line.strip() or line.lstrip().startswith("#"):
                    continue
                start = first + i
            buf += line + "\n"
            if _complete(buf):  # `a && b`: two commands, each skipped or run on its own
                parts = buf.strip().split(" && ")
                parts = parts if all(map(_complete, parts)) else [buf.strip()]
                out += [Command(page.name, start, part.strip()) for part in parts]
                buf = ""
        assert not buf, f"{page.name}:{start}: a command that never ends: {buf!r}"
    return out


def simple_commands(text: str) -> list[list[str]]:
    """The argv of each simple command in a shell line: split at | ; && ||, redirections
    and `for/do/done` dropped, $VARIABLES given the value 1."""
    lex = shlex.shlex(text.replace("\\\n", " "), posix=True, punctuation_chars=True)
    lex.whitespace_split, lex.commenters = True, "#"
    out, cur, redirect = [], [], False
    for tok in lex:
        if tok in ("|", ";", "&&", "||"):
            out.append(cur)
            cur = []
        elif tok in ("<", ">", ">>", "2>"):
            redirect = True
        elif redirect:
            redirect = False
        else:
            cur.append(re.sub(r"\$\w+", "1", tok))
    out.append(cur)
    for argv in out:
        while argv and (argv[0] in ("do", "done", "then", "fi") or re.match(r"\w+=", argv[0])):
            argv.pop(0)
    return [a for a in out if a and a[0] != "for"]


def static_check(cmd: Command) -> None:
    """What can be checked without running the command (see the module docstring)."""
    from herbertc.cli import build_parser
    from herbertc.errors import UsageError
    where = f"{cmd.page}:{cmd.line}: {cmd.text}"
    for argv in simple_commands(cmd.text):
        prog, args = argv[0], argv[1:]
        if prog == "herbertc":
            try:
                build_parser().parse_args(args)
            except SystemExit as e:
                raise AssertionError(f"{where}\n  the CLI refuses `herbertc {shlex.join(args)}` (status {e.code})")
            except UsageError as e:  # an output directory an earlier (skipped) command makes is fine
                assert re.search(r"directory \S+ does not exist", str(e)), f"{where}\n  {e}"
        elif prog == "python" and args[:1] == ["-m"]:
            assert importlib.util.find_spec(args[1]) is not None, f"{where}\n  no module {args[1]}"
        elif prog == "python" and args[:1] == ["-c"]:
            compile(args[1], where, "exec")
        elif prog == "python":
            assert (ROOT / args[0]).exists(), f"{where}\n  no file {args[0]}"
        elif prog == "pip" and args[:1] == ["install"]:
            extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
            for spec in args[1:]:
                for extra in re.findall(r"\[([\w,-]+)\]", spec):
                    missing = set(extra.split(",")) - set(extras)
                    assert not missing, f"{where}\n  pyproject.toml has no extra {missing}"
        elif prog == "ln":
            src = next(a for a in args if not a.startswith("-"))
            assert (ROOT / src.replace("1/", "")).exists(), f"{where}\n  no {src}"


ALL = [c for p in PAGES for c in commands(p)]


def test_every_command_fence_says_what_it_is():
    loose = [f"{p.name}:{line}: {body.splitlines()[0]}" for p in PAGES for lang, line, body in fences(p)
             if lang == "" and body.strip() and body.lstrip().startswith(PROGRAMS)]
    assert not loose, "label these ```sh (run by this test) or ```text (a synopsis):\n" + "\n".join(loose)


def test_the_docs_have_shell_examples():
    assert len(ALL) >= 30 and sum(c.skipped() is None for c in ALL) >= 20


def test_every_skip_names_a_command():
    used = {(c.page, pat) for c in ALL for (page, pat) in SKIP if page == c.page and re.match(pat, c.text, re.S)}
    assert set(SKIP) == used, f"SKIP entries that match no example: {set(SKIP) - used}"


@pytest.mark.parametrize("cmd", ALL, ids=lambda c: f"{c.page}:{c.line}")
def test_command_parses(cmd: Command):
    static_check(cmd)


def _scratch(tmp_path: Path) -> Path:
    for d in ("circuits", "world", "editors", "bench", "tests"):
        (tmp_path / d).symlink_to(ROOT / d)
    (tmp_path / "docs" / "figures").mkdir(parents=True)  # pages that write docs/... write here instead
    return tmp_path


def _needs(cmd: Command) -> str | None:
    """Why this machine cannot run the command (a missing tool), or None."""
    if re.search(r"^cc |--backend c|--per-board", cmd.text, re.M):
        return c_backend_available()
    if "herbertc.viewer.screenshot" in cmd.text:
        from herbertc.viewer.screenshot import unavailable
        return unavailable()
    return None


@pytest.mark.parametrize("page", [p for p in PAGES if any(c.skipped() is None for c in commands(p))],
                         ids=lambda p: p.name)
def test_shell_examples_run(page: Path, tmp_path):
    cwd = _scratch(tmp_path)
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}",
               MPLBACKEND="Agg")
    missing = []
    for cmd in commands(page):
        if cmd.skipped():
            continue
        why = _needs(cmd)
        if why is not None:
            if os.environ.get("CI"):
                pytest.fail(f"{cmd.page}:{cmd.line}: {why}")
            missing.append(f"{cmd.line}: {why}")
            continue
        r = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", cmd.text], cwd=cwd, env=env,
                           capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, (f"{cmd.page}:{cmd.line}: `{cmd.text}` exited {r.returncode}\n"
                                   f"{r.stdout[-2000:]}{r.stderr[-3000:]}")
    if missing:
        pytest.skip("not run here: " + "; ".join(missing))
