"""Shared fixtures: every behavioural test runs on every backend (ref, py, c).

Long campaigns (tests marked `long`: full-size experiment tables, thousands of random
circuits) are skipped by default so that the suite runs in minutes; `pytest --long`
(or HERBERTC_LONG=1) runs them too.  Each long test has a default-run sibling that
keeps its coverage at a smaller size (docs/testing.md)."""
from __future__ import annotations

import os

import pytest

from helpers import c_backend_available

ALL_BACKENDS = ("ref", "py", "c")


def pytest_addoption(parser) -> None:
    parser.addoption("--long", action="store_true", default=False,
                     help="also run the long campaigns (tests marked long; HERBERTC_LONG=1 does the same)")


def pytest_configure(config) -> None:
    config.addinivalue_line("markers", "long: a long campaign, run only with --long (docs/testing.md)")
    if config.getoption("--long"):  # campaign sizes are read at import (helpers.campaign)
        os.environ["HERBERTC_LONG"] = "1"


def long_run(config) -> bool:
    return bool(config.getoption("--long")) or os.environ.get("HERBERTC_LONG", "") not in ("", "0")


def pytest_collection_modifyitems(config, items) -> None:
    if long_run(config):
        return
    skip = pytest.mark.skip(reason="a long campaign: run with `pytest --long`")
    for item in items:
        if "long" in item.keywords:
            item.add_marker(skip)


@pytest.fixture(params=ALL_BACKENDS)
def backend(request) -> str:
    if request.param == "c":
        reason = c_backend_available()
        if reason:
            pytest.skip(reason)
    return request.param
