"""A small sweep of the SCARA experiment and a way to compare sweep folders run by run."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from conftest import CONFIGS


def write_sweep(folder: Path, updates: int = 4, seeds: int | dict = 2, **keys) -> Path:
    """A 2 × 2 grid (σ × Trate_max) of PI²-CMA and PI²-KCCA on scara_via_one; ``seeds``
    a count or the sweep's whole seeds key; ``keys`` replace or add sweep keys."""
    data = {"base": str(CONFIGS / "scara_via_one.yaml"),
            "grid": {"learner.sigma": [5.0, 10.0], "learner.kcca.trate_max": [0.3, 0.4]},
            "methods": ["pi2-cma", "pi2-kcca"], "updates": updates,
            "seeds": seeds if isinstance(seeds, dict) else {"count": seeds},
            "output": str(folder / "out")}
    data.update(keys)
    path = folder / "sweep.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def run_contents(out: Path, pattern: str = "points/*/runs/*/seed_*/*") -> dict[str, object]:
    """Every run file of every point folder under ``out`` (or of one results folder, with
    ``pattern="runs/*/seed_*/*"``): history.csv as text (floats are written exactly),
    the npz files as arrays."""
    contents: dict[str, object] = {}
    for path in sorted(out.glob(pattern)):
        key = str(path.relative_to(out))
        if path.suffix == ".npz":
            with np.load(path) as data:
                contents[key] = {name: data[name] for name in data.files}
        else:
            contents[key] = path.read_text()
    return contents


def assert_same_runs(a: dict[str, object], b: dict[str, object]) -> None:
    assert sorted(a) == sorted(b)
    for key in a:
        if isinstance(a[key], dict):
            assert sorted(a[key]) == sorted(b[key]), key
            for name in a[key]:
                np.testing.assert_array_equal(a[key][name], b[key][name], err_msg=f"{key}:{name}")
        else:
            assert a[key] == b[key], key
