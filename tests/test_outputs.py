"""herbertc/outputs.py and herbertc/suggest.py: the shared writer and the shared "did you mean"."""
from __future__ import annotations

import threading
from pathlib import Path

import pytest

from herbertc.errors import UsageError
from herbertc.outputs import atomic_output, atomic_write, check_output_path
from herbertc.suggest import did_you_mean


def test_concurrent_writers_never_mix(tmp_path: Path):
    """Unique temporary names: writers racing on one path each publish a whole file."""
    out = tmp_path / "out.txt"
    texts = [str(k) * 200_000 for k in range(8)]
    errors = []

    def write(text: str) -> None:
        try:
            atomic_write(out, text)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=write, args=(t,)) for t in texts]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert out.read_text() in texts
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]  # no temporary file left


def test_a_failed_writer_leaves_the_old_file(tmp_path: Path):
    out = tmp_path / "keep.csv"
    out.write_text("old\n")
    with pytest.raises(RuntimeError):
        with atomic_output(out) as tmp:
            tmp.write_text("half")
            raise RuntimeError("writer failed")
    assert out.read_text() == "old\n" and [p.name for p in tmp_path.iterdir()] == ["keep.csv"]


def test_the_temporary_name_keeps_the_format(tmp_path: Path):
    with atomic_output(tmp_path / "map.png") as tmp:
        assert tmp.suffix == ".png" and tmp.parent == tmp_path and tmp.name != "map.png"
        tmp.write_bytes(b"x")
    assert (tmp_path / "map.png").read_bytes() == b"x"


def test_published_file_has_the_usual_mode(tmp_path: Path):
    import os
    atomic_write(tmp_path / "a.txt", "a")
    mask = os.umask(0)
    os.umask(mask)
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o666 & ~mask


@pytest.mark.parametrize("path,expect", [
    ("x.jpg", "unsupported format ('.jpg'); supported: .png, .svg"),
    ("noext", "unsupported format (no extension); supported: .png, .svg"),
])
def test_check_output_path_messages(path, expect):
    with pytest.raises(UsageError) as e:
        check_output_path(path, (".png", ".svg"), flag="--plot")
    assert str(e.value) == f"--plot {path}: {expect}"


def test_did_you_mean():
    assert did_you_mean("grib", ["grab", "deposit"]) == "did you mean 'grab'?"
    assert did_you_mean("ir.tpo", ["ir.top", "ir.top.1", "compass"], n=2) == "did you mean 'ir.top' or 'ir.top.1'?"
    assert did_you_mean("zzz", ["b", "a"], "module") == "modules: a, b"
    assert did_you_mean("zzz", [], "module") == "there are no modules"
    assert did_you_mean("zzz", ["a"]) is None
