"""The documented limits of a config and reusable value types that enforce them (pydantic
annotated types): a config that passes them cannot make ``run`` overflow, exhaust memory
or fail in the core, so ``validate`` refuses everything ``run`` would fail on. New keys
use these types; every limit is stated in ``configs/template.yaml``.

Every float of a config is finite (``Strict`` sets ``allow_inf_nan=False``); these types
add the ranges.
"""
from __future__ import annotations

from typing import Annotated

from pydantic import Field

# Files are refused before they are read when larger than this.
MAX_CONFIG_BYTES = 1 << 20          # a config or sweep file: 1 MiB
MAX_CSV_BYTES = 64 << 20            # a demonstration CSV: 64 MiB
# Nesting of YAML collections (a config needs 4; deeper input would exhaust the parser's stack).
MAX_YAML_DEPTH = 50

MAX_MAGNITUDE = 1e6                 # |joint value| (rad or m), |position| (m)
MAX_WEIGHT = 1e20                   # cost weights
MAX_SIGMA = 1e6                     # exploration standard deviation of the weights
MAX_GAIN = 1e6                      # alpha_z, beta_z, h
MAX_EIGENVALUE = 1e20               # covariance eigenvalue bounds (sigma² ≤ 1e12 by default)
MAX_STEPS = 1_000_000               # duration/dt + 1 (the core's limit of a time grid)
MAX_BASIS = 1000                    # basis functions per DOF
MAX_SEEDS = 100_000
MAX_KCCA_SAMPLES = 5000             # learner.kcca.n_max: KCCA is O(n³) in time, O(n²) in memory
# Doubles one run may hold at once (rollouts × steps × DOFs × (basis with per-step
# noise) plus the history of weights): 2.5e8 doubles = 2 GB.
MAX_RUN_DOUBLES = 250_000_000

Magnitude = Annotated[float, Field(ge=-MAX_MAGNITUDE, le=MAX_MAGNITUDE)]
PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]
CostWeight = Annotated[float, Field(ge=0, le=MAX_WEIGHT)]
PositiveCostWeight = Annotated[float, Field(gt=0, le=MAX_WEIGHT)]
Sigma = Annotated[float, Field(gt=0, le=MAX_SIGMA)]
Gain = Annotated[float, Field(gt=0, le=MAX_GAIN)]
Eigenvalue = Annotated[float, Field(gt=0, le=MAX_EIGENVALUE)]
Vector3 = Annotated[list[Magnitude], Field(min_length=3, max_length=3)]
Joints = Annotated[list[Magnitude], Field(min_length=1, max_length=1000)]
# An orientation as a quaternion (x, y, z, w); the core normalises it, so only the zero
# quaternion is refused (config.py).
Quaternion = Annotated[list[Magnitude], Field(min_length=4, max_length=4)]


def run_doubles(rollouts: int, steps: int, dofs: int, basis: int, updates: int, per_step_noise: bool) -> int:
    """About how many doubles one learning run holds at once: per rollout and step the
    trajectory's mixture, costs and projections (and, with per-step noise, the noise of
    every weight), plus the history's weights and PCMs of every update."""
    per_rollout_step = dofs * (basis if per_step_noise else 1) + 4 * dofs
    return rollouts * steps * per_rollout_step + (updates + 1) * dofs * (basis + dofs)
