"""Convergence notes for the verdict: a method whose final movements still miss a via-point
by more than the report's tolerance has not finished learning, whatever its cost says.
A low final cost can hide that (the cost is a weighted sum), so the report says it."""
from __future__ import annotations

from typing import Any

from .formatting import count, number

# The unit word of each via-point space, as summary.json writes it.
UNITS = {"cartesian": "mm", "joint": "joint units", "orientation": "deg"}


def tolerance_of(via: dict[str, Any], report: dict[str, Any]) -> float:
    """The tolerance for one via measure: mm for Cartesian via-points, deg for a via pose's
    orientation, joint units otherwise."""
    if via["space"] == "orientation":
        return report["via_tolerance_deg"]
    return report["via_tolerance_mm"] if via["space"] == "cartesian" else report["via_tolerance_joint"]


def convergence_notes(per_run: list[dict[str, Any]], via_points: list[dict[str, Any]],
                      report: dict[str, Any], updates: int, labels: dict[str, str]) -> list[str]:
    """One sentence per via-point that some run's final movement misses by more than the
    tolerance, e.g. "Not converged after 100 updates: via-point 2 (0.23 s) is missed by more
    than 1 mm in 27 of 30 PI²-CMA runs (48–80 mm) and ..."."""
    notes = []
    methods = list(dict.fromkeys(run["method"] for run in per_run))
    for i, via in enumerate(via_points):
        tolerance, unit = tolerance_of(via, report), UNITS[via["space"]]
        parts = []
        for method in methods:
            errors = sorted(run["via_errors"][i] for run in per_run if run["method"] == method)
            missed = [e for e in errors if e > tolerance]
            if missed:
                spread = number(missed[0]) if len(missed) == 1 else f"{number(missed[0])}–{number(missed[-1])}"
                parts.append(f"{len(missed)} of {len(errors)} {labels.get(method, method)} runs ({spread} {unit})")
        if parts:
            what = f"via-point {via.get('via', i) + 1}" + (" orientation" if via["space"] == "orientation" else "")
            notes.append(f"Not converged after {count(updates, 'update')}: {what} ({via['time']:g} s) "
                         f"is missed by more than {tolerance:g} {unit} in " + _and(parts) + ".")
    return notes


def _and(parts: list[str]) -> str:
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
