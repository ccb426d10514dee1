"""Subcommands of pi2kcca-cli; each module has ``register(subparsers)`` that sets
``handler`` on its parser."""
from . import demo, report, robot, run, table, validate

ALL = [demo, run, validate, report, table, robot]
