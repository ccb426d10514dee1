"""`make bench`: every benchmark case, pi2kcca's and its peers', measured interleaved in one
run, then one table (docs/design.md §6; the protocol is in bench/README.md).

Each of `--rounds` rounds (7 by default) runs every case once, each in a fresh process,
in one order per round (a shuffle seeded by the round's number, so no case always runs
right after the same neighbour). A case process prints its own figure (the best of its
inner repeats); the table gives, per case, the min and the median over the rounds, and
per peer the ratio peer ÷ pi2kcca of the medians.

    python bench/interleave.py [--rounds 7] [--only 'kcca.*'] [--out build/bench]

Programs: the C++ executables <out>/cpp/bench/bench_* (bench/run.sh builds them there),
bench/bench_*.py (pi2kcca from Python, run by this interpreter, which must import
pi2kcca) and bench/peers_*.py (run in the venv their VENV names, bench/venvs.py, made
under <out>/venvs). Writes <out>/table.md (printed too) and <out>/samples.json (every
round's figures, order, load and INFO lines), from which bench/readme_table.py fills the
README's table.
"""
from __future__ import annotations

import argparse
import fnmatch
import json
import os
import platform
import random
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from rows import QUOTED_NOTE, ROWS
from table import Quoted, cases_of, main_table, other_cases_table, parse_listing, parse_output, summarise
from venvs import ensure_venv

BENCH = Path(__file__).resolve().parent
REPO = BENCH.parent
CASE_TIMEOUT_SECONDS = 300
LIST_TIMEOUT_SECONDS = 60


@dataclass(frozen=True)
class Program:
    name: str
    command: tuple[str, ...]  # without --list / --case
    unavailable: str | None = None  # why its cases cannot run (its venv did not install)


def script_venv(script: Path) -> str:
    match = re.search(r'^VENV = "(\w+)"', script.read_text(), re.MULTILINE)
    if not match:
        raise SystemExit(f"bench: {script.name} sets no VENV = \"<name>\" (bench/README.md)")
    return match.group(1)


def programs(build: Path, venv_root: Path) -> list[Program]:
    found = [Program(exe.name, (str(exe),)) for exe in sorted((build / "bench").glob("bench_*"))
             if exe.is_file() and os.access(exe, os.X_OK)]
    found += [Program(script.name, (sys.executable, str(script))) for script in sorted(BENCH.glob("bench_*.py"))]
    for script in sorted(BENCH.glob("peers_*.py")):
        python, why = ensure_venv(venv_root, script_venv(script))
        found.append(Program(script.name, (str(python or sys.executable), str(script)), why))
    return found


def list_cases(program: Program) -> dict[str, str]:
    # Listing needs no peer (cases.py is standard library only): a program whose venv
    # failed still lists, with this interpreter.
    command = program.command if program.unavailable is None else (sys.executable, *program.command[1:])
    try:
        done = subprocess.run([*command, "--list"], capture_output=True, text=True, timeout=LIST_TIMEOUT_SECONDS)
    except subprocess.TimeoutExpired:
        raise SystemExit(f"bench: {program.name} --list took over {LIST_TIMEOUT_SECONDS} s: does it speak the "
                         "protocol of bench/README.md?") from None
    if done.returncode != 0:
        raise SystemExit(f"bench: {program.name} --list failed: {done.stderr.strip()}")
    return parse_listing(done.stdout)


def load_average() -> float:
    return os.getloadavg()[0]


def run_case(program: Program, case: str) -> dict:
    """One case in a fresh process: its figure, or why there is none."""
    if program.unavailable:
        return {"missing": program.unavailable}
    try:
        done = subprocess.run([*program.command, "--case", case], capture_output=True, text=True,
                              timeout=CASE_TIMEOUT_SECONDS)
    except subprocess.TimeoutExpired:
        return {"failed": f"no result within {CASE_TIMEOUT_SECONDS} s"}
    try:
        out = parse_output(done.stdout)
    except ValueError as error:
        return {"failed": str(error)}
    record = {"versions": out.versions, "info": out.info}
    if case in out.rows and done.returncode == 0:
        record["seconds"] = out.rows[case]
    elif case in out.missing:
        record["missing"] = out.missing[case]
    else:
        lines = [line for line in done.stderr.splitlines() if line.strip()]
        record["failed"] = f"exit {done.returncode}: {lines[-1] if lines else 'no ROW line'}"
    return record


def machine() -> str:
    """Cores, CPU model (with its family and model numbers, which tell apart CPUs of one
    marketing name, and whether it has AVX-512), operating system."""
    model = ""
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        fields: dict[str, str] = {}
        for line in cpuinfo.read_text().splitlines():
            key, _, value = line.partition(":")
            fields.setdefault(key.strip(), value.strip())
        model = fields.get("model name", "")
        details = [f"{name} {fields[key]}" for name, key in (("family", "cpu family"), ("model", "model"))
                   if key in fields]
        if "avx512f" in fields.get("flags", "").split():
            details.append("AVX-512")
        if model and details:
            model += f" ({', '.join(details)})"
    return f"{os.cpu_count()} cores{', ' + model if model else ''}, {platform.system()} {platform.release()}"


def commit() -> str:
    done = subprocess.run(["git", "-C", str(REPO), "describe", "--always", "--dirty"], capture_output=True, text=True)
    return done.stdout.strip() or "unknown"


def measure(cases: dict[str, Program], rounds: int) -> dict:
    samples: dict[str, list[dict]] = {case: [] for case in cases}
    orders, loads = [], []
    for r in range(rounds):
        order = sorted(cases)
        random.Random(r).shuffle(order)
        orders.append(order)
        loads.append(load_average())
        started = time.monotonic()
        for case in order:
            samples[case].append(run_case(cases[case], case))
        print(f"bench: round {r + 1}/{rounds}: {len(order)} cases in {time.monotonic() - started:.0f} s "
              f"(load {loads[-1]:.2f})", flush=True)
    loads.append(load_average())
    return {"samples": samples, "orders": orders, "loads": loads}


def summaries(samples: dict[str, list[dict]], rounds: int):
    out = {}
    for case, records in samples.items():
        figures = [record["seconds"] for record in records if "seconds" in record]
        problems = [f"missing ({record['missing']})" if "missing" in record else f"failed ({record['failed']})"
                    for record in records if "seconds" not in record]
        out[case] = summarise(figures, rounds, problems[-1] if problems else None)
    return out


def render(run: dict) -> str:
    s = summaries(run["samples"], run["rounds"])
    versions = sorted({f"{name} {version}" for records in run["samples"].values() for record in records
                       for name, version in record.get("versions", {}).items()})
    loads = run["loads"]
    # A run of selected cases (--only) shows the rows it measured; a full run shows every
    # row, so that a row whose case went missing says so.
    rows = [row for row in ROWS if not run["only"] or cases_of(row) & set(s)]
    lines = [
        f"Measured by `make bench` on {run['date']}, commit {run['commit']}: {run['rounds']} interleaved "
        f"round{'s' if run['rounds'] > 1 else ''}, "
        f"each case in a fresh process, one core each; {run['machine']}; load average (1 min) "
        f"{min(loads):.2f}–{max(loads):.2f} over the run. Each figure: median over the rounds (min) of a "
        "process's best inner repeat.",
        "",
        main_table(rows, s),
    ]
    if any(isinstance(peer, Quoted) for row in rows for peer in row.peers):
        lines += ["", QUOTED_NOTE]
    if versions:
        lines += ["", "Peers: " + ", ".join(versions) + "."]
    others = other_cases_table(ROWS, s, run["descriptions"])
    if others:
        lines += ["", "Other cases of the run:", "", others]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7, help="rounds, each running every case once (default 7)")
    parser.add_argument("--only", action="append", default=[], metavar="PATTERN",
                        help="run only the cases matching this glob (repeatable), e.g. 'kcca.*'")
    parser.add_argument("--out", type=Path, default=REPO / "build" / "bench",
                        help="the bench folder: C++ build in <out>/cpp, venvs, table (default build/bench)")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        parser.error(f"--rounds must be at least 1, got {args.rounds}")
    cases, descriptions = {}, {}
    for program in programs(args.out / "cpp", args.out / "venvs"):
        for case, description in list_cases(program).items():
            if case in cases:
                raise SystemExit(f"bench: case '{case}' is listed by {cases[case].name} and {program.name}")
            cases[case], descriptions[case] = program, description
    if args.only:
        cases = {c: p for c, p in cases.items() if any(fnmatch.fnmatch(c, pattern) for pattern in args.only)}
        if not cases:
            parser.error(f"no case matches {args.only}")
    run = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "commit": commit(), "machine": machine(),
           "rounds": args.rounds, "only": args.only, "descriptions": {case: descriptions[case] for case in cases},
           **measure(cases, args.rounds)}
    (args.out / "samples.json").write_text(json.dumps(run, indent=1))
    text = render(run)
    (args.out / "table.md").write_text(text)
    print(text, end="")
    print(f"bench: wrote {args.out / 'table.md'} and {args.out / 'samples.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
