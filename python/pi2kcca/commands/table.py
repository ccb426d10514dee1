"""``pi2kcca-cli table DIR...``: several experiments side by side, from each folder's
summary.json: mean reduction rates early and at the end beside the paper's Table 4, every
method against PI²-CMA paired by seed, and what the guidance did with the dependence
diagnostic. The README's results section is this command's output."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from .. import run_store
from ..errors import BadInput
from ..report import markdown_table
from ..tables import experiments_tables


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("table", help="print markdown tables (like the paper's Table 4) of several results folders")
    p.add_argument("dirs", type=Path, nargs="+", help="results folders written by `run`")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    summaries = [_load(folder) for folder in args.dirs]
    for table in experiments_tables(summaries):
        print("\n".join([f"### {table.title}", ""] + markdown_table(table) + [""]))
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
    summary = json.loads(path.read_text())
    if "comparisons" not in summary:
        raise BadInput(f"{folder}: summary.json is of an older version (`pi2kcca-cli report {folder}` rewrites it)")
    return summary
