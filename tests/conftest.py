"""Shared test data: the repository's configs and the learning methods they compare."""
from __future__ import annotations

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"
EXPERIMENT_CONFIGS = ["scara_via_one.yaml", "scara_via_two.yaml", "ur5_via_one.yaml"]


METHODS = ["pi2", "pi2-cma", "pi2-kcca"]
