"""``pi2kcca-cli report DIR``: rebuilds summary.json, summary.md, report.html and plots from
saved runs, of a results folder or of a sweep folder (its summary at the top and every
point's report)."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..report import console_lines, write_report
from ..sweep_summary import POINTS_DIR, SWEEP_FILE, write_sweep_report


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="rebuild the summary, report.html and plots of a results or sweep folder")
    p.add_argument("dir", type=Path, help="results folder written by `run`, or sweep folder written by `sweep`")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    if (args.dir / SWEEP_FILE).is_file():
        points = json.loads((args.dir / SWEEP_FILE).read_text())["points"]
        for point in points:
            write_report(args.dir / POINTS_DIR / point["name"])
        write_sweep_report(args.dir)
        print(f"wrote {args.dir}/summary.md, summary.json, plots/ and the reports of {len(points)} points")
        return 0
    print("\n".join(console_lines(write_report(args.dir), args.dir)))
    return 0
