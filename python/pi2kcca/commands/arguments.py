"""Argument types shared by subcommands (argparse reports their errors with exit code 2)."""
from __future__ import annotations

import argparse

from ..config import METHODS


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if not 1 <= value <= 10_000_000:
        raise argparse.ArgumentTypeError(f"must be between 1 and 10000000: {value}")
    return value


def method_list(text: str) -> list[str]:
    """``pi2,pi2-cma`` → ["pi2", "pi2-cma"], each one of METHODS."""
    methods = [name.strip() for name in text.split(",") if name.strip()]
    unknown = [name for name in methods if name not in METHODS]
    if unknown or not methods:
        raise argparse.ArgumentTypeError(f"unknown method {', '.join(unknown) or '(none)'}; "
                                         f"choose from {', '.join(METHODS)}")
    return methods
