"""``pi2kcca-cli table DIR...``: one markdown table across experiments, like the paper's
Table 4 (mean reduction rate per method and PI²-KCCA's gain over PI²-CMA), from each
folder's summary.json. The README's results section is this command's output."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from .. import run_store
from ..errors import BadInput
from ..formatting import number, p_value, percent, signed
from ..summary import BASELINE, CHALLENGER, METHOD_LABELS


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("table", help="print a Table-4-like markdown table of several results folders")
    p.add_argument("dirs", type=Path, nargs="+", help="results folders written by `run`")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    summaries = [_load(folder) for folder in args.dirs]
    methods = list(dict.fromkeys(m for s in summaries for m in s["methods"]))
    header = (["experiment", "seeds"] + [f"{METHOD_LABELS[m]} reduction % (median final cost)" for m in methods]
              + ["PI²-KCCA − PI²-CMA [pp]", "Mann–Whitney p", "lowest median cost"])
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for summary in summaries:
        print("| " + " | ".join(_row(summary, methods)) + " |")
    return 0


def _load(folder: Path) -> dict:
    """A folder's summary.json; a one-line error that says what the folder lacks."""
    if not folder.is_dir():
        raise BadInput(f"{folder}: no such folder")
    if not (folder / run_store.CONFIG_FILE).is_file():
        raise BadInput(f"{folder}: not a results folder (no {run_store.CONFIG_FILE}; `pi2kcca-cli run` writes one)")
    path = folder / "summary.json"
    if not path.is_file():
        raise BadInput(f"{folder}: no summary.json yet (`pi2kcca-cli report {folder}` writes it)")
    return json.loads(path.read_text())


def _row(summary: dict, methods: list[str]) -> list[str]:
    per_method = summary["per_method"]
    cells = [summary["name"] or "?", str(summary["seeds"])]
    for method in methods:
        numbers = per_method.get(method)
        cells.append("–" if numbers is None else
                     f"{percent(numbers['reduction_rate']['mean'])} ({number(numbers['final_cost']['median'])})")
    comparison = summary["comparison"]
    if comparison is None:
        cells += ["–", "–"]
    else:
        gain = per_method[CHALLENGER]["reduction_rate"]["mean"] - per_method[BASELINE]["reduction_rate"]["mean"]
        cells += [signed(100 * gain), p_value(comparison["p_value"])]
    best = min(per_method, key=lambda m: per_method[m]["final_cost"]["median"])
    return cells + [METHOD_LABELS[best]]
