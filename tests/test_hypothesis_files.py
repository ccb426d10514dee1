"""Property-based tests (hypothesis) of mutated input files: URDFs (numbers, parents,
bytes, cuts, duplicated joints) and experiment configs (any key given any value). Each
property runs in its own process (properties/file_cases.py), so a crash fails the test."""
from __future__ import annotations

import pytest

from properties import file_cases
from properties.runner import run_property


@pytest.mark.parametrize("name", [p.__name__ for p in file_cases.PROPERTIES])
def test_file_property(name):
    run_property("file_cases", name)
