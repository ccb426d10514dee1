"""Puts the table of a `make bench` run (build/bench/table.md) into README.md between the
markers <!-- bench-table:begin --> and <!-- bench-table:end -->, replacing everything
between them (so no figure of an older run survives).

    python bench/readme_table.py [build/bench/table.md] [README.md]
"""
from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BEGIN, END = "<!-- bench-table:begin -->", "<!-- bench-table:end -->"


def splice(readme: str, table: str) -> str:
    """`readme` with the text between the markers replaced by `table`."""
    if readme.count(BEGIN) != 1 or readme.count(END) != 1:
        raise ValueError(f"the README needs exactly one {BEGIN} and one {END}")
    head, rest = readme.split(BEGIN)
    _, tail = rest.split(END)
    if END in head or BEGIN in tail:
        raise ValueError(f"{END} comes before {BEGIN} in the README")
    return f"{head}{BEGIN}\n{table.strip()}\n{END}{tail}"


def main(argv: list[str]) -> int:
    table_path = Path(argv[0]) if argv else REPO / "build" / "bench" / "table.md"
    readme_path = Path(argv[1]) if len(argv) > 1 else REPO / "README.md"
    if not table_path.exists():
        print(f"readme_table: no table at {table_path}: run `make bench` first", file=sys.stderr)
        return 2
    try:
        text = splice(readme_path.read_text(), table_path.read_text())
    except ValueError as error:
        print(f"readme_table: {readme_path}: {error}", file=sys.stderr)
        return 2
    readme_path.write_text(text)
    print(f"readme_table: {readme_path} now holds the table of {table_path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
