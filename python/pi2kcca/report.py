"""The report of a results folder: ``summary.json`` (every number), ``summary.md``
(tables like the paper's Tables 1–4 and the verdict) and ``plots/*.png``. Rebuilt from
the saved files alone, so ``pi2kcca-cli report DIR`` gives what ``run`` gave."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from . import run_store
from .errors import BadInput
from .summary import load_finished_runs, load_saved_config, summarize_results
from .tables import markdown_table, report_tables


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
    plots = write_plots(out, load_finished_runs(out, config), run_store.load_demonstration(out), config)
    run_store.write_text_atomically(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    run_store.write_text_atomically(out / "summary.md", markdown(summary, [p.relative_to(out) for p in plots]))
    return summary


def markdown(summary: dict[str, Any], plots: list[Path]) -> str:
    """summary.md: the verdict, then every table of ``tables.report_tables``."""
    methods = summary["per_method"]
    seeds = range(summary["first_seed"], summary["first_seed"] + summary["seeds"])
    lines = [f"# {summary['name'] or 'experiment'}", "",
             f"Seeds {seeds.start}–{seeds.stop - 1} × {len(methods)} methods, {summary['updates']} updates of "
             f"{summary['rollouts_per_update']} rollouts each, noise {summary['noise']}. Costs are the "
             "noise-free cost of eq. 4; every method of one seed uses the same random stream.", "",
             f"**Result.** {summary['verdict']}", ""]
    for table in report_tables(summary):
        lines += markdown_table(table)
    lines += ["## Plots", ""] + [f"- [{plot.name}]({plot.as_posix()})" for plot in plots]
    return "\n".join(lines) + "\n"
