"""Subcommands of pi2kcca-cli; each module has ``register(subparsers)`` that sets
``handler`` on its parser."""
from . import export, fit_demo, report, robot, run, sweep, table, validate

ALL = [fit_demo, run, sweep, validate, report, table, robot, export]
