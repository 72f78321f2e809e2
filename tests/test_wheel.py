"""A non-editable install works: build the wheel, install it into a fresh virtual
environment, and run the README's demo, the README's API example and examples/hand.py
there, from a directory outside the repository (so nothing is imported from the
working tree).  The environment sees this interpreter's site-packages for the
dependencies (`--system-site-packages`, `pip install --no-index`: no downloads)."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import venv
from pathlib import Path

import pytest

from helpers import ROOT


def _run(argv, cwd, **kw):
    r = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=600, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, argv))}\n{r.stdout}\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    import importlib.util
    if importlib.util.find_spec("build") is None:
        if os.environ.get("CI"):
            pytest.fail("the `build` package is missing: pip install -e '.[test]'")
        pytest.skip("the `build` package is not installed (pip install -e '.[test]')")
    tmp = tmp_path_factory.mktemp("wheel")
    dist = tmp / "dist"
    _run([sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir", str(dist), str(ROOT)], cwd=tmp)
    [wheel] = dist.glob("herbertc-*.whl")
    env_dir = tmp / "venv"
    venv.EnvBuilder(system_site_packages=True, with_pip=True).create(env_dir)
    py = env_dir / "bin" / "python"
    _run([str(py), "-m", "pip", "install", "--no-index", "--no-deps", "--quiet", str(wheel)], cwd=tmp)
    work = tmp / "work"
    work.mkdir()
    for d in ("circuits", "world"):
        (work / d).symlink_to(ROOT / d)
    return py, work


def test_the_wheel_is_what_runs(installed):
    py, work = installed
    r = _run([str(py), "-c", "import herbertc, herbertc.runtime.cosim as c, herbertc.world.scenario as s; "
                             "print(herbertc.__file__); print(c.__file__); print(s.__file__)"], cwd=work)
    for path in r.stdout.split():
        assert not Path(path).resolve().is_relative_to(ROOT), f"{path} is the working tree, not the wheel"


def test_readme_demo_from_the_wheel(installed):
    py, work = installed
    readme = (ROOT / "README.md").read_text()
    demo = re.search(r"pip install -e \. && (herbertc simulate .*)", readme).group(1)
    argv = demo.split()[1:]
    _run([str(py), "-m", "herbertc", *argv, "--html", "snail.html"], cwd=work)
    assert (work / "snail.csv").read_text().startswith("tick,")
    assert (work / "snail.png").read_bytes()[:4] == b"\x89PNG"
    assert "<html" in (work / "snail.html").read_text()[:300].lower()  # the viewer's assets are packaged


def test_api_examples_from_the_wheel(installed):
    py, work = installed
    readme = (ROOT / "README.md").read_text()
    example = re.search(r"^```python\n(.*?)^```$", readme, re.S | re.M).group(1)
    r = _run([str(py), "-c", "import matplotlib; matplotlib.use('Agg')\n" + example], cwd=work)
    assert "grab" in r.stdout and (work / "grasp.png").exists()
    r = _run([str(py), str(ROOT / "examples/hand.py"), str(work / "out")], cwd=work)
    assert "crush+grab" in r.stdout and (work / "out" / "hand-sweep.png").exists()
