"""Shared fixtures: the repository's configs, and the core learner (or, until its
bindings exist, the stand-in in fake_learner.py)."""
from __future__ import annotations

from pathlib import Path

import pytest

from pi2kcca import _core

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "configs"
EXPERIMENT_CONFIGS = ["scara_via_one.yaml", "scara_via_two.yaml", "ur5_via_one.yaml"]


@pytest.fixture(scope="session")
def learner_core():
    """The real Task/ViaPoint/Learner when the core has them, else the stand-in. Pool
    workers are forked, so they see the same (possibly patched) module."""
    patch = pytest.MonkeyPatch()
    if not hasattr(_core, "Learner"):
        import fake_learner

        for name in ("Task", "ViaPoint", "Learner"):
            patch.setattr(_core, name, getattr(fake_learner, name), raising=False)
    yield _core
    patch.undo()
