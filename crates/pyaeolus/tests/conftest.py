"""Shared fixtures: small scenes that build and step quickly."""

import pytest

SMALL = {"grid": 2, "agents_per_area": 1}


@pytest.fixture
def small_config():
    return dict(SMALL)
