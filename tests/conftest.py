"""Shared test data: the repository's configs and the learning methods they compare."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pi2kcca

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"
EXPERIMENT_CONFIGS = ["scara_via_one.yaml", "scara_via_two.yaml", "ur5_via_one.yaml"]
# The same experiments in the paper's regime (per-step noise, via weight 1e12/m²).
PAPER_CONFIGS = [f"paper/{name}" for name in EXPERIMENT_CONFIGS]


METHODS = ["pi2", "pi2-cma", "pi2-kcca"]

# The paper's Experiment 1 (SCARA, one via-point) as a small learning fixture: via
# accuracy dominates, acceleration is a light regulariser.
DT = 0.001
VIA = np.array([0.164, 0.112, 0.0])


@pytest.fixture(scope="module")
def scara_experiment():
    """(robot, dmp fitted to the minimum-jerk demonstration, via-one-point task)."""
    robot = pi2kcca.Robot.from_urdf(pi2kcca.robot_path("scara"))
    demo = pi2kcca.minimum_jerk([0, 0, 0, 0], [0.7068, 1.1796, 0, 0], 0.5, DT)
    dmp = pi2kcca.Dmp.fit(demo, DT)
    task = pi2kcca.Task([pi2kcca.ViaPoint(0.3, VIA, "cartesian", 1e6)], robot,
                        acceleration_weight=0.01, goal_weight=1e4)
    return robot, dmp, task
