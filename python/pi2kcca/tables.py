"""The report's tables as data (title, header, rows of formatted cells, a note), built once
from a summary and rendered both into summary.md and into report.html, so the two never
disagree. Every number is formatted by :mod:`pi2kcca.formatting`."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .formatting import count, number, p_value, percent, signed
from .summary import BASELINE, CHALLENGER, METHOD_LABELS


@dataclass(frozen=True)
class Table:
    title: str
    header: list[str]
    rows: list[list[str]]
    note: str = ""  # one or two sentences shown under the table


def report_tables(summary: dict[str, Any]) -> list[Table]:
    """Every table of the report, in reading order."""
    tables = [_final_cost(summary), _reduction_rate(summary), _via_errors(summary),
              _rank_test(summary), _exploration_modes(summary)]
    return [table for table in tables if table is not None]


def _label(method: str) -> str:
    return METHOD_LABELS.get(method, method)


def _ci(stats: dict[str, float], scale=number) -> str:
    return f"[{scale(stats['ci_low'])}, {scale(stats['ci_high'])}]"


def _final_cost(summary: dict[str, Any]) -> Table:
    rows = [[_label(m), str(s["runs"]), number(s["initial_cost"]["median"]), number(s["final_cost"]["mean"]),
             number(s["final_cost"]["median"]), number(s["final_cost"]["std"]), _ci(s["final_cost"])]
            for m, s in summary["per_method"].items()]
    return Table("Final cost (paper Tables 1–3)",
                 ["method", "runs", "initial cost (median)", "mean", "median", "std", "95 % CI of mean"], rows,
                 "The noise-free cost of eq. 4 after the last update.")


def _reduction_rate(summary: dict[str, Any]) -> Table:
    methods = summary["per_method"]
    rows = [[_label(m), percent(s["reduction_rate"]["mean"]), percent(s["reduction_rate"]["median"]),
             percent(s["reduction_rate"]["std"]), _ci(s["reduction_rate"], percent)]
            for m, s in methods.items()]
    note = ""
    if {CHALLENGER, BASELINE} <= set(methods):
        gain = methods[CHALLENGER]["reduction_rate"]["mean"] - methods[BASELINE]["reduction_rate"]["mean"]
        note = (f"Optimization (the paper's last column: PI²-KCCA's mean reduction rate minus PI²-CMA's): "
                f"{signed(100 * gain)} percentage points.")
    return Table("Reduction rate 1 − J_final/J_0 per run, in % (paper Table 4)",
                 ["method", "mean", "median", "std", "95 % CI of mean"], rows, note)


def _via_errors(summary: dict[str, Any]) -> Table | None:
    vias = summary["via_points"]
    if not vias:
        return None
    header = ["method"] + [f"via {i + 1} at {v['time']:g} s: median (max) [{v['unit']}]"
                           for i, v in enumerate(vias)]
    rows = [[_label(m)] + [f"{number(e['median'])} ({number(e['max'])})" for e in s["via_errors"]]
            for m, s in summary["per_method"].items()]
    return Table("Via-point error of the learned movement", header, rows,
                 "Distance of the final movement from each via-point at its via time.")


def _rank_test(summary: dict[str, Any]) -> Table | None:
    c = summary["comparison"]
    if c is None:
        return None
    verdict = "significant" if c["significant"] else "not significant"
    return Table("PI²-KCCA against PI²-CMA (final cost)",
                 ["test", "U", "p", f"at α = {c['alpha']}", "rank-biserial r", "runs"],
                 [["two-sided Mann–Whitney", f"{c['u']:g}", p_value(c["p_value"]), verdict,
                   signed(c["rank_biserial"]), f"{c['n_a']} vs {c['n_b']}"]],
                 "Negative r: PI²-KCCA's final costs tend to be lower than PI²-CMA's.")


def _exploration_modes(summary: dict[str, Any]) -> Table | None:
    numbers = summary["per_method"].get(CHALLENGER)
    if numbers is None:
        return None
    modes = numbers["modes"]
    total = sum(modes.values())
    rows = [[name, str(n), percent(n / total if total else float("nan"), 1)] for name, n in modes.items()]
    return Table("PI²-KCCA exploration modes", ["mode", "updates", "share %"], rows,
                 f"Over {count(numbers['runs'], 'run')} of {count(summary['updates'], 'update')} each. "
                 "record: the update's noise was added to the KCCA training set after a large cost drop; "
                 "guided: the noise was drawn through the PCM; random: plain noise.")
