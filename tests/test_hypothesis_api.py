"""Property-based tests (hypothesis) of the Python API: arrays of every shape, dtype and
memory layout, NaN, inf and extreme magnitudes, into Dmp, Robot, Kcca, the PI² building
blocks and Learner. Each call gives finite numbers or a documented exception, never a
crash (each property runs in its own process: properties/api_cases.py)."""
from __future__ import annotations

import pytest

from properties import api_cases
from properties.runner import run_property


@pytest.mark.parametrize("name", [p.__name__ for p in api_cases.PROPERTIES])
def test_api_property(name):
    run_property("api_cases", name)
