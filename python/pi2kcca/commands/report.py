"""``pi2kcca-cli report DIR``: rebuilds summary.json, summary.md, report.html and plots from
saved runs."""
from __future__ import annotations

import argparse
from pathlib import Path

from ..report import console_lines, write_report


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="rebuild the summary, report.html and plots of a results folder")
    p.add_argument("dir", type=Path, help="results folder written by `run`")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    print("\n".join(console_lines(write_report(args.dir), args.dir)))
    return 0
