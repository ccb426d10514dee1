"""How numbers and counts are written in reports, tables and console lines, in one place
so that every table shows the same quantity the same way: a fixed number of significant
digits, never "-0", and "1 via-point" but "2 via-points"."""
from __future__ import annotations

import math

SIGNIFICANT = 4          # costs, errors, rates: significant digits
P_VALUE_SIGNIFICANT = 2  # a p-value needs no more to be read against α
MISSING = "–"            # NaN: a quantity that has no value (e.g. a CI from one run)


def _fixed_range(value: float) -> bool:
    # Plain notation where it is still short; scientific outside.
    return value == 0 or 1e-3 <= abs(value) < 1e6


def _without_negative_zero(text: str) -> str:
    """'-0', '-0.00', '-0.0e+00' → unsigned: a value that rounds to zero has no sign."""
    digits = text.lstrip("+-").split("e")[0]
    return text.lstrip("+-") if digits.strip("0.") == "" else text


def number(value: float, significant: int = SIGNIFICANT) -> str:
    """``value`` to ``significant`` digits: 5446, 0.1234, 3.166e+05; NaN as MISSING."""
    value = float(value)
    if math.isnan(value):
        return MISSING
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if not _fixed_range(value):
        return _without_negative_zero(f"{value:.{significant - 1}e}")
    magnitude = math.floor(math.log10(abs(value))) if value else 0
    decimals = max(0, significant - 1 - magnitude)
    return _without_negative_zero(f"{value:.{decimals}f}")


def signed(value: float, decimals: int = 2) -> str:
    """A difference with its sign and fixed decimals: +0.35, -1.20, 0.00 (no sign on zero)."""
    value = float(value)
    if math.isnan(value):
        return MISSING
    return _without_negative_zero(f"{value:+.{decimals}f}")


def percent(fraction: float, decimals: int = 2) -> str:
    """A fraction as a percentage with fixed decimals (no % sign: headers carry it)."""
    fraction = float(fraction)
    return MISSING if math.isnan(fraction) else _without_negative_zero(f"{100 * fraction:.{decimals}f}")


def p_value(value: float) -> str:
    """A p-value to P_VALUE_SIGNIFICANT digits; tiny ones as < 0.0001."""
    value = float(value)
    if math.isnan(value):
        return MISSING
    return "< 0.0001" if value < 1e-4 else number(value, P_VALUE_SIGNIFICANT)


def count(n: int, noun: str, plural: str | None = None) -> str:
    """'1 via-point', '2 via-points', '0 via-points'."""
    return f"{n} {noun if n == 1 else plural or noun + 's'}"
