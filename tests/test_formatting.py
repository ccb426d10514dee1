"""Numbers and counts as the reports write them."""
import math

import pytest

from pi2kcca.formatting import MISSING, count, number, p_value, percent, signed


@pytest.mark.parametrize("value, text", [
    (5446.3, "5446"), (12345.6, "12346"), (0.12345, "0.1235"), (3.2, "3.200"), (0.0, "0.000"),
    (2.561e8, "2.561e+08"), (3.2e-5, "3.200e-05"), (-0.00001, "-1.000e-05"), (-0.0, "0.000"),
    (-0.00004, "-4.000e-05"), (float("nan"), MISSING), (999999.4, "999999"),
])
def test_number_has_four_significant_digits(value, text):
    assert number(value) == text


def test_values_that_round_to_zero_have_no_sign():
    assert signed(-0.0004) == "0.00"
    assert signed(-0.004) == "0.00"
    assert signed(-0.005001) == "-0.01"
    assert signed(0.35) == "+0.35"
    assert percent(-0.00001) == "0.00"
    assert number(-1e-20, 2) == "-1.0e-20"  # not zero: keeps its sign


def test_percent_and_p_values():
    assert percent(0.98123) == "98.12"
    assert p_value(0.871) == "0.87"
    assert p_value(1.0) == "1.0"
    assert p_value(3e-7) == "< 0.0001"
    assert math.isnan(float("nan")) and p_value(float("nan")) == MISSING


def test_counts_agree_with_their_number():
    assert count(1, "via-point") == "1 via-point"
    assert count(2, "via-point") == "2 via-points"
    assert count(0, "update") == "0 updates"
    assert count(3, "update", "updates in all") == "3 updates in all"
