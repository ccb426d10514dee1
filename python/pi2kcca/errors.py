"""Errors of the Python layer. ``BadInput`` is what the CLI reports with exit code 2."""
from __future__ import annotations

from ._core import InvalidArgument


class BadInput(Exception):
    """Bad input from a user (config, file, array): the message names what is wrong."""


def bad_input_from(exc: InvalidArgument, where: str) -> BadInput:
    """Wrap a core InvalidArgument as BadInput, prefixed by where it came from."""
    return BadInput(f"{where}: {exc}")
