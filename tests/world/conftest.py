"""Fixtures for the world tests (helpers live in world_probes.py)."""
import pytest


@pytest.fixture
def herbert():
    from herbertc.world.robot import load_robot
    return load_robot()
