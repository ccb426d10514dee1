"""The report of a results folder: ``summary.json`` (every number), ``summary.md`` and
``report.html`` (the verdict, then the tables and the figures) and ``plots/*.png``. Rebuilt
from the saved files alone, so ``pi2kcca-cli report DIR`` gives what ``run`` gave. The
tables come from :mod:`pi2kcca.tables` and are only rendered here, once as markdown and
once as HTML."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from . import run_store
from .errors import BadInput
from .formatting import count
from .summary import load_finished_runs, load_saved_config, summarize_results
from .tables import Table, report_tables


def write_report(out: Path) -> dict[str, Any]:
    """Writes summary.json, summary.md, report.html and the plots; returns the summary."""
    out = Path(out)
    if not (out / run_store.CONFIG_FILE).is_file():
        raise BadInput(f"{out}: not a results folder (no {run_store.CONFIG_FILE})")
    summary = summarize_results(out)
    if not summary["methods"]:
        raise BadInput(f"{out}: holds no finished runs")
    from .plots import write_plots  # matplotlib stays out of everything but the report
    from .report_html import html_page

    config = load_saved_config(out)
    figures = write_plots(out, load_finished_runs(out, config), run_store.load_demonstration(out), config,
                          joint_units(config, run_store.load_demonstration(out)["position"].shape[1]))
    tables = report_tables(summary)
    run_store.write_text_atomically(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    run_store.write_text_atomically(out / "summary.md", markdown(summary, tables, figures, out))
    run_store.write_text_atomically(out / "report.html", html_page(summary, tables, figures))
    return summary


def joint_units(config: dict[str, Any], dofs: int) -> list[str]:
    """"rad" or "m" per joint from the robot's joint types; "rad | m" where the robot is
    unknown or its URDF is no longer where the config says."""
    robot = config.get("robot")
    if robot and Path(robot["urdf"]).is_file():
        from . import _core

        try:
            types = _core.Robot.from_urdf(robot["urdf"], base=robot.get("base"), tip=robot.get("tip")).joint_types
            return ["m" if kind == "prismatic" else "rad" for kind in types]
        except _core.InvalidArgument:
            pass
    return ["rad | m"] * dofs


def heading(summary: dict[str, Any]) -> tuple[str, str]:
    """(title, one line saying what was run)."""
    title = summary["name"] or "experiment"
    first, seeds = summary["first_seed"], summary["seeds"]
    line = (f"{count(seeds, 'seed')} ({first}–{first + seeds - 1}) × {count(len(summary['methods']), 'method')}, "
            f"{count(summary['updates'], 'update')} of {count(summary['rollouts_per_update'], 'rollout')} each "
            f"(noise {summary['noise']}), {count(len({v.get('via', i) for i, v in enumerate(summary['via_points'])}), 'via-point')}. Costs are the "
            "noise-free cost of eq. 4; every method of one seed uses the same random stream.")
    return title, line


def result_sentences(summary: dict[str, Any]) -> list[str]:
    """The verdict, then one convergence note per via-point a method still misses."""
    return [summary["verdict"]] + list(summary.get("convergence", []))


def guidance_sentence(summary: dict[str, Any]) -> str:
    """How often PI²-KCCA's recording and guidance acted ("" without PI²-KCCA runs)."""
    numbers = summary["per_method"].get("pi2-kcca")
    if numbers is None:
        return ""
    g = numbers["guidance"]
    return (f"PI²-KCCA recorded in {count(g['recorded_updates'], 'update')} and guided "
            f"{count(g['guided_updates'], 'update')} of {numbers['runs'] * summary['updates']} "
            f"({count(numbers['runs'], 'run')} × {count(summary['updates'], 'update')}); a PCM was fitted in "
            f"{g['runs_with_pcm']} of the runs.")


def console_lines(summary: dict[str, Any], out: Path) -> list[str]:
    """What `run` and `report` print: the result, how often the guidance acted, the files."""
    return result_sentences(summary) + [line for line in [guidance_sentence(summary)] if line] + [
        f"wrote {out}/report.html, summary.md, summary.json and plots/"]


def markdown_table(table: Table) -> list[str]:
    lines = ["| " + " | ".join(table.header) + " |", "|" + "---|" * len(table.header)]
    lines += ["| " + " | ".join(row) + " |" for row in table.rows]
    return lines + (["", table.note] if table.note else [])


def markdown(summary: dict[str, Any], tables: list[Table], figures: list[Any], out: Path) -> str:
    """summary.md: the verdict, each table, then the figures with their captions."""
    title, line = heading(summary)
    lines = [f"# {title}", "", line, "", "**Result.** " + " ".join(result_sentences(summary))]
    for table in tables:
        lines += ["", f"## {table.title}", ""] + markdown_table(table)
    lines += ["", "## Figures"]
    for figure in figures:
        lines += ["", f"![{figure.title}]({figure.path.relative_to(out).as_posix()})", "",
                  f"*{figure.title}.* {figure.caption}"]
    return "\n".join(lines) + "\n"
