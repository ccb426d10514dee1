"""``pi2kcca-cli report DIR``: rebuilds summary.json, summary.md and plots from saved runs."""
from __future__ import annotations

import argparse
from pathlib import Path

from ..report import write_report


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="rebuild the summary and plots of a results folder")
    p.add_argument("dir", type=Path, help="results folder written by `run`")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    summary = write_report(args.dir)
    print(summary["verdict"])
    print(f"wrote {args.dir}/summary.md, summary.json and plots/")
    return 0
