"""Argument types shared by subcommands (argparse reports their errors with exit code 2)."""
from __future__ import annotations

import argparse

from ..config import METHODS


def _bounded_int(text: str, low: int, high: int) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if not low <= value <= high:
        raise argparse.ArgumentTypeError(f"must be between {low} and {high}: {value}")
    return value


def positive_int(text: str) -> int:
    return _bounded_int(text, 1, 10_000_000)


def non_negative_int(text: str) -> int:
    """A seed: 0 … 2³² − 1."""
    return _bounded_int(text, 0, 2**32 - 1)


def method_list(text: str) -> list[str]:
    """``pi2,pi2-cma`` → ["pi2", "pi2-cma"], each one of METHODS."""
    methods = [name.strip() for name in text.split(",") if name.strip()]
    unknown = [name for name in methods if name not in METHODS]
    if unknown or not methods:
        raise argparse.ArgumentTypeError(f"unknown method {', '.join(unknown) or '(none)'}; "
                                         f"choose from {', '.join(METHODS)}")
    return methods
