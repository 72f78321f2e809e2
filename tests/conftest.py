"""Shared fixtures: every behavioural test runs on every backend (ref, py, c)."""
from __future__ import annotations

import importlib.util
import shutil

import pytest

ALL_BACKENDS = ("ref", "py", "c")


def c_backend_available() -> str | None:
    """None when the C backend can run here, else the reason it cannot."""
    if importlib.util.find_spec("herbertc.backend_c.loader") is None:
        return "the C backend is not built into this checkout"
    if not (shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")):
        return "no C compiler on this machine"
    return None


@pytest.fixture(params=ALL_BACKENDS)
def backend(request) -> str:
    if request.param == "c":
        reason = c_backend_available()
        if reason:
            pytest.skip(reason)
    return request.param
