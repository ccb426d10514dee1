"""``pi2kcca-cli table DIR...``: several experiments side by side, from each folder's
summary.json: mean reduction rates early and at the end beside the paper's Table 4, every
method against PI²-CMA paired by seed, and what the guidance did with the dependence
diagnostic. The README's results section is this command's output."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..errors import BadInput
from ..tables import experiments_tables, markdown_table


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("table", help="print markdown tables (like the paper's Table 4) of several results folders")
    p.add_argument("dirs", type=Path, nargs="+", help="results folders written by `run`")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    summaries = [_load(folder) for folder in args.dirs]
    for table in experiments_tables(summaries):
        print("\n".join(markdown_table(table, heading="###")))
    return 0


def _load(folder: Path) -> dict:
    path = folder / "summary.json"
    if not path.is_file():
        raise BadInput(f"{folder}: no summary.json (run `pi2kcca-cli report {folder}` first)")
    summary = json.loads(path.read_text())
    if "comparisons" not in summary:
        raise BadInput(f"{folder}: summary.json is of an older version (run `pi2kcca-cli report {folder}`)")
    return summary
