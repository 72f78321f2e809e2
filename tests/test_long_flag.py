"""`pytest --long` (docs/testing.md): campaign sizes and which tests the regular run skips."""
from __future__ import annotations

import subprocess
import sys

from helpers import ROOT, campaign


def test_campaign_sizes(monkeypatch):
    monkeypatch.delenv("HERBERTC_LONG", raising=False)
    monkeypatch.delenv("HB_TEST_SIZE", raising=False)
    assert campaign(10, 200) == 10
    monkeypatch.setenv("HERBERTC_LONG", "1")
    assert campaign(10, 200) == 200
    monkeypatch.setenv("HERBERTC_LONG", "0")
    assert campaign(10, 200) == 10
    monkeypatch.setenv("HB_TEST_SIZE", "7")  # an explicit size wins
    assert campaign(10, 200, "HB_TEST_SIZE") == 7


def test_long_tests_run_only_with_the_flag(tmp_path):
    """A test marked long is skipped (with its reason) in the regular run and run under --long."""
    # the suite's own conftest, beside a two-test file (helpers.py is found on the path)
    (tmp_path / "conftest.py").write_text(f"import sys\nsys.path.insert(0, {str(ROOT / 'tests')!r})\n"
                                          + (ROOT / "tests" / "conftest.py").read_text().replace(
                                              "from __future__ import annotations\n", ""))
    (tmp_path / "test_x.py").write_text("import pytest\n\n@pytest.mark.long\ndef test_big():\n    pass\n\n"
                                        "def test_small():\n    pass\n")
    env_free = {"HERBERTC_LONG": ""}

    def run(*args: str) -> str:
        import os
        r = subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-p", "no:xdist", "-rs",
                            str(tmp_path), *args], capture_output=True, text=True, cwd=tmp_path,
                           env={**os.environ, **env_free})
        return r.stdout + r.stderr
    regular = run()
    assert "1 passed, 1 skipped" in regular and "a long campaign: run with `pytest --long`" in regular
    assert "2 passed" in run("--long")
