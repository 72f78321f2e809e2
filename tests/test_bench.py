"""bench/all.py covers every benchmark docs/performance.md quotes, and each exists."""
from __future__ import annotations

import importlib.util
import re

from helpers import ROOT


def _all():
    spec = importlib.util.spec_from_file_location("bench_all", ROOT / "bench" / "all.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_documented_benchmark_is_rerun_by_all():
    names = {b[0] for b in _all().BENCHMARKS}
    for name in names:
        assert (ROOT / "bench" / f"{name}.py").is_file(), name
    quoted = set(re.findall(r"python bench/(\w+)\.py", (ROOT / "docs" / "performance.md").read_text()))
    assert quoted - {"all"} <= names, f"docs/performance.md quotes benchmarks all.py does not run: {quoted - names - {'all'}}"


def test_all_rejects_an_unknown_benchmark(capsys):
    import pytest
    with pytest.raises(SystemExit) as e:
        _all().main(["--only", "nosuch"])
    assert e.value.code == 2 and "unknown benchmarks" in capsys.readouterr().err


def test_the_py_trees_hand_is_the_same_controller_but_for_latches_and_holds(capsys):
    """bench/pytrees.py's tree agrees with the compiled hand.hb on most ticks (it models
    neither the sensors' sampling rates nor the nodes' packet holds); py_trees is a
    benchmark dependency (pip install -e '.[bench]'), so this skips without it."""
    import re
    import pytest
    pytest.importorskip("py_trees")
    spec = importlib.util.spec_from_file_location("bench_pytrees", ROOT / "bench" / "pytrees.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main(["--ticks", "3000", "--repeat", "1"]) == 0
    agree, total = map(int, re.search(r"agree on (\d+) of (\d+) ticks", capsys.readouterr().out).groups())
    assert agree >= 0.9 * total
