"""The ``pi2kcca-cli`` command. Each subcommand lives in ``pi2kcca.commands.<name>``
and registers itself through ``register(subparsers)``.

Exit codes: 0 done, 2 bad input (one line naming what is wrong), 1 anything else.
"""
from __future__ import annotations

import argparse
import re
import sys
from typing import NoReturn

from . import commands
from .errors import BadInput


class OneLineParser(argparse.ArgumentParser):
    """Bad arguments are reported like every other bad input: one line, exit code 2
    (argparse's own report is the whole usage text); ``--help`` still shows it."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="pi2kcca-cli",
        description="Robot motor skills from one demonstration: DMPs improved by PI2, PI2-CMA "
        "and PI2-KCCA. Exit codes: 0 done, 2 bad input, 1 other errors.")
    sub = parser.add_subparsers(dest="command", required=True)
    for module in commands.ALL:
        module.register(sub)
    return parser


def attach_negative_values(argv: list[str]) -> list[str]:
    """``--joints -0.5,0`` → ``--joints=-0.5,0``: argparse takes a value that starts with
    "-" for an option unless it is a single negative number, and no option of this CLI
    starts with "-" and a digit, so such a token is always the previous option's value."""
    joined: list[str] = []
    for token in argv:
        if (joined and joined[-1].startswith("--") and "=" not in joined[-1]
                and re.match(r"-\.?\d", token)):
            joined[-1] = f"{joined[-1]}={token}"
        else:
            joined.append(token)
    return joined


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(attach_negative_values(sys.argv[1:] if argv is None else list(argv)))
    try:
        return int(args.handler(args) or 0)
    except BadInput as exc:
        print(f"pi2kcca-cli: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pi2kcca-cli: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # noqa: BLE001 - the CLI promises one line, never a traceback
        first_line = (str(exc).splitlines() or [""])[0]
        print(f"pi2kcca-cli: failed: {type(exc).__name__}: {first_line}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
