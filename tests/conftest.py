"""Shared fixtures: every behavioural test runs on every backend (ref, py, c)."""
from __future__ import annotations

import pytest

from helpers import c_backend_available

ALL_BACKENDS = ("ref", "py", "c")


@pytest.fixture(params=ALL_BACKENDS)
def backend(request) -> str:
    if request.param == "c":
        reason = c_backend_available()
        if reason:
            pytest.skip(reason)
    return request.param
