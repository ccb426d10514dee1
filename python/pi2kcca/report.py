"""The report of a results folder: ``summary.json`` (every number), ``summary.md``
(tables like the paper's Tables 1–4 and the verdict) and ``plots/*.png``. Rebuilt from
the saved files alone, so ``pi2kcca-cli report DIR`` gives what ``run`` gave."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from . import run_store
from .errors import BadInput
from .summary import BASELINE, CHALLENGER, METHOD_LABELS, load_finished_runs, load_saved_config
from .summary import summarize_results


def write_report(out: Path) -> dict[str, Any]:
    """Writes summary.json, summary.md and the plots; returns the summary."""
    out = Path(out)
    if not (out / run_store.CONFIG_FILE).is_file():
        raise BadInput(f"{out}: not a results folder (no {run_store.CONFIG_FILE})")
    summary = summarize_results(out)
    if not summary["methods"]:
        raise BadInput(f"{out}: holds no finished runs")
    from .plots import write_plots  # matplotlib stays out of everything but the report

    config = load_saved_config(out)
    from .demonstration_plots import write_demonstration_plots

    demonstration = run_store.load_demonstration(out)
    plots = write_plots(out, load_finished_runs(out, config), demonstration, config)
    plots += write_demonstration_plots(out / "plots", demonstration)
    run_store.write_text_atomically(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    run_store.write_text_atomically(out / "summary.md", markdown(summary, [p.relative_to(out) for p in plots]))
    return summary


def _g(value: float) -> str:
    return f"{value:.4g}"


def _percent(value: float) -> str:
    return f"{100 * value:.2f}"


def _ci(stats: dict[str, float], scale=_g) -> str:
    return f"[{scale(stats['ci_low'])}, {scale(stats['ci_high'])}]"


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + \
           ["| " + " | ".join(row) + " |" for row in rows]


def markdown(summary: dict[str, Any], plots: list[Path]) -> str:
    """summary.md: the verdict, then final cost, reduction rate, via-point error and the
    rank test, each as a table."""
    methods = summary["per_method"]
    label = lambda m: METHOD_LABELS[m]  # noqa: E731
    title = summary["name"] or "experiment"
    lines = [f"# {title}", "",
             f"{summary['seeds']} seeds × {len(methods)} methods, {summary['updates']} updates of "
             f"{summary['rollouts_per_update']} rollouts each. Costs are the noise-free cost of eq. 4.", "",
             f"**Result.** {summary['verdict']}", "",
             "## Final cost (paper Tables 1–3)", ""]
    lines += _table(["method", "runs", "initial cost", "mean", "median", "std", "95 % CI of mean"],
                    [[label(m), str(s["runs"]), _g(s["initial_cost"]["median"]), _g(s["final_cost"]["mean"]),
                      _g(s["final_cost"]["median"]), _g(s["final_cost"]["std"]), _ci(s["final_cost"])]
                     for m, s in methods.items()])
    lines += ["", "## Reduction rate 1 − J_final/J_0 per run, in % (paper Table 4)", ""]
    lines += _table(["method", "mean", "median", "std", "95 % CI of mean"],
                    [[label(m), _percent(s["reduction_rate"]["mean"]), _percent(s["reduction_rate"]["median"]),
                      _percent(s["reduction_rate"]["std"]), _ci(s["reduction_rate"], _percent)]
                     for m, s in methods.items()])
    if {CHALLENGER, BASELINE} <= set(methods):
        gain = methods[CHALLENGER]["reduction_rate"]["mean"] - methods[BASELINE]["reduction_rate"]["mean"]
        lines += ["", f"Optimization (the paper's last column: PI²-KCCA's mean reduction rate minus "
                      f"PI²-CMA's): {100 * gain:+.1f} percentage points."]
    lines += _via_section(summary)
    lines += _comparison_section(summary["comparison"])
    lines += _modes_section(methods)
    lines += ["", "## Plots", ""] + [f"- [{plot.name}]({plot.as_posix()})" for plot in plots]
    return "\n".join(lines) + "\n"


def _via_section(summary: dict[str, Any]) -> list[str]:
    vias = summary["via_points"]
    if not vias:
        return []
    header = ["method"] + [f"via {i + 1} at {v['time']} s: median (max) [{v['unit']}]" for i, v in enumerate(vias)]
    rows = [[METHOD_LABELS[m]] + [f"{_g(e['median'])} ({_g(e['max'])})" for e in s["via_errors"]]
            for m, s in summary["per_method"].items()]
    return ["", "## Via-point error of the learned movement", ""] + _table(header, rows)


def _comparison_section(comparison: Any) -> list[str]:
    if comparison is None:
        return []
    return ["", "## PI²-KCCA against PI²-CMA (final cost)", "",
            f"Two-sided Mann–Whitney U test: U = {comparison['u']:.1f}, p = {comparison['p_value']:.3g} "
            f"({'' if comparison['significant'] else 'not '}significant at α = {comparison['alpha']}), "
            f"rank-biserial r = {comparison['rank_biserial']:+.2f} (negative: PI²-KCCA's costs tend to be "
            f"lower), {comparison['n_a']} vs {comparison['n_b']} runs."]


def _modes_section(methods: dict[str, Any]) -> list[str]:
    if CHALLENGER not in methods:
        return []
    modes = methods[CHALLENGER]["modes"]
    total = sum(modes.values())
    return ["", "## PI²-KCCA exploration modes", "",
            f"Over all runs' {total} updates: " + ", ".join(f"{name} {count}" for name, count in modes.items())
            + " (record: KCCA fitted after a large cost drop; guided: noise drawn through the PCM)."]
