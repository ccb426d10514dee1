"""The summary at the top of a sweep folder, from the point folders' saved runs alone (so
``pi2kcca-cli report SWEEP_DIR`` rebuilds it): per point × method the median final cost
with a bootstrap interval, and each method against PI²-CMA at the same point, paired by
seed (Wilcoxon signed-rank), with the p-values Holm-corrected over every comparison of
the whole sweep; ``summary.json``, ``summary.md`` and the figures of ``sweep_plots``."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from . import run_store
from .errors import BadInput
from .statistics import COST_BOUNDS, bootstrap_interval, holm, wilcoxon_signed_rank
from .summary import BASELINE, METHOD_LABELS, SIGNIFICANCE

SWEEP_FILE = "sweep.json"
POINTS_DIR = "points"


def final_costs(folder: Path, methods: list[str], seeds: range) -> dict[str, dict[int, float]]:
    """Per method, seed → final noise-free cost of the finished runs of one point."""
    costs: dict[str, dict[int, float]] = {}
    for method in methods:
        costs[method] = {}
        for seed in seeds:
            if run_store.is_finished(folder, method, seed):
                table, _ = run_store.read_history_csv(run_store.run_dir(folder, method, seed) / "history.csv")
                costs[method][seed] = float(table["cost"][-1])
    return costs


def summarize_sweep(out: Path) -> dict[str, Any]:
    """Everything the sweep's summary.json holds (deterministic: seeded bootstrap)."""
    sweep = json.loads((out / SWEEP_FILE).read_text())
    methods = sweep["methods"]
    points = []
    for point in sweep["points"]:
        seeds = range(sweep["first_seed"], sweep["first_seed"] + sweep["seeds"])
        costs = final_costs(out / POINTS_DIR / point["name"], methods, seeds)
        points.append({"name": point["name"], "values": point["values"],
                       "methods": {m: _cost_numbers(costs[m]) for m in methods if costs[m]},
                       "comparisons": _comparisons(costs, methods)})
    _holm_over_the_sweep(points)
    return {"name": sweep["name"], "parameters": sweep["parameters"], "methods": methods,
            "first_seed": sweep["first_seed"], "seeds": sweep["seeds"], "baseline": BASELINE if BASELINE in methods else None,
            "alpha": SIGNIFICANCE, "points": points}


def _cost_numbers(costs: dict[int, float]) -> dict[str, Any]:
    values = np.array(list(costs.values()))
    low, high = bootstrap_interval(values, np.median, bounds=COST_BOUNDS) if values.size > 1 else (np.nan, np.nan)
    return {"runs": int(values.size), "median": float(np.median(values)), "ci_low": low, "ci_high": high,
            "mean": float(np.mean(values))}


def _comparisons(costs: dict[str, dict[int, float]], methods: list[str]) -> dict[str, Any]:
    """Each method against PI²-CMA at one point, on the seeds both finished."""
    if BASELINE not in methods:
        return {}
    found = {}
    for method in methods:
        seeds = sorted(set(costs[method]) & set(costs[BASELINE]))
        if method == BASELINE or len(seeds) < 2:
            continue
        test = wilcoxon_signed_rank([costs[method][s] for s in seeds], [costs[BASELINE][s] for s in seeds])
        found[method] = test.as_dict()
    return found


def _holm_over_the_sweep(points: list[dict[str, Any]]) -> None:
    """Adds the Holm-corrected p-value to every comparison: the family is the whole
    sweep (every point × method), since one looks for the best of all of them."""
    tests = [test for point in points for test in point["comparisons"].values()]
    for test, adjusted in zip(tests, holm([t["p_value"] for t in tests]) if tests else []):
        test["p_holm"] = adjusted
        test["significant"] = adjusted < SIGNIFICANCE


def write_sweep_report(out: Path) -> dict[str, Any]:
    """Writes the sweep's summary.json, summary.md and plots/; returns the summary."""
    out = Path(out)
    if not (out / SWEEP_FILE).is_file():
        raise BadInput(f"{out}: not a sweep folder (no {SWEEP_FILE})")
    summary = summarize_sweep(out)
    from .sweep_plots import write_sweep_plots  # matplotlib only for the figures

    plots = write_sweep_plots(out, summary)
    run_store.write_text_atomically(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    run_store.write_text_atomically(out / "summary.md", markdown(summary, [p.relative_to(out) for p in plots]))
    return summary


def _g(value: float) -> str:
    return f"{value:.4g}"


def _percent(share: float) -> str:
    return f"{100 * share:.0f} %"


def table(summary: dict[str, Any]) -> list[str]:
    """The point × method table (markdown lines): the varied values, each method's median
    final cost, and per method against PI²-CMA the median per-seed cost ratio, the
    shares of seeds where its cost is lower and equal, and p (Wilcoxon) with its
    Holm-corrected value."""
    methods, parameters = summary["methods"], summary["parameters"]
    others = [m for m in methods if summary["baseline"] and m != summary["baseline"]]
    header = list(parameters) + [f"{METHOD_LABELS[m]} median final cost" for m in methods]
    for method in others:
        header += [f"{METHOD_LABELS[method]} / PI²-CMA: median ratio; seeds lower / equal", "p (Holm)"]
    rows = []
    for point in summary["points"]:
        row = [_g(v) if isinstance(v, float) else str(v) for v in (point["values"].get(p, "–") for p in parameters)]
        row += [_g(point["methods"][m]["median"]) if m in point["methods"] else "–" for m in methods]
        for method in others:
            test = point["comparisons"].get(method)
            if test is None:
                row += ["–", "–"]
                continue
            mark = " *" if test["significant"] else ""
            shares = f"{_percent(test['share_lower'])} / {_percent(test['share_equal'])}"
            row += [f"{test['median_ratio']:.3f}; {shares}",
                    f"{test['p_value']:.2g} ({test['p_holm']:.2g}){mark}"]
        rows.append(row)
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + \
           ["| " + " | ".join(row) + " |" for row in rows]


def markdown(summary: dict[str, Any], plots: list[Path]) -> str:
    tests = [t for point in summary["points"] for t in point["comparisons"].values()]
    significant = sum(t["significant"] for t in tests)
    lines = [f"# Sweep {summary['name']}", "",
             f"{len(summary['points'])} points × {len(summary['methods'])} methods × {summary['seeds']} seeds "
             f"({summary['first_seed']} … {summary['first_seed'] + summary['seeds'] - 1}); "
             f"varied: {', '.join(summary['parameters'])}. Final cost: the noise-free cost of eq. 4 after the "
             "last update; each point's own report is in points/<point>/summary.md.", ""]
    if tests:
        lines += [f"Each method against PI²-CMA at the same point, paired by seed: two-sided Wilcoxon "
                  f"signed-rank test, p-values Holm-corrected over all {len(tests)} comparisons of the sweep; "
                  f"* marks Holm p < {summary['alpha']} ({significant} of {len(tests)}). A ratio below 1: "
                  "lower cost than PI²-CMA.", ""]
    lines += table(summary)
    lines += ["", "## Plots", "", "Median final cost against each varied parameter, per method, with 95 % "
              "percentile-bootstrap intervals of the median; one line per setting of the other varied parameters, each "
              "shifted a little sideways so that coinciding lines stay visible.", ""]
    lines += [f"- [{plot.name}]({plot.as_posix()})" for plot in plots]
    return "\n".join(lines) + "\n"
