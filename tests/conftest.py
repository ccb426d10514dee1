"""Shared test data: the repository's configs and which learning methods this build of
the core offers (pi2-kcca arrives after pi2 and pi2-cma)."""
from __future__ import annotations

from pathlib import Path

import pytest

import pi2kcca

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"
EXPERIMENT_CONFIGS = ["scara_via_one.yaml", "scara_via_two.yaml", "ur5_via_one.yaml"]


def _available(method: str) -> bool:
    dmp = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk([0.0], [1.0], 0.1, 0.01), 0.01)
    task = pi2kcca.Task([])
    try:
        pi2kcca.Learner(dmp, task, method=method, updates=1, dt=0.01)
    except (pi2kcca.InvalidArgument, TypeError):
        return False
    return True


AVAILABLE_METHODS = [m for m in ("pi2", "pi2-cma", "pi2-kcca") if _available(m)]
HAS_KCCA = "pi2-kcca" in AVAILABLE_METHODS
needs_kcca = pytest.mark.skipif(not HAS_KCCA, reason="this core build has no pi2-kcca yet")
