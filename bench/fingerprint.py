"""A fingerprint of many learning runs, for optimisation work that must keep every result
bit for bit (docs/design.md §6): run it with the installed module before a change, rebuild
(`make setup`), run it again and compare the digests. Not a test and not timed.

The runs: the three experiment configs (SCARA one and two via-points, UR5), each in both
noise modes, with re-use 0 and 3 (per-rollout noise only: a per-step rollout has no single
θ_k), the evolution path off and on, every method (PI²-KCCA with the thresholds lowered to
0.1 / 0.05 so that its guidance acts; pi2-coupled and pi2-block with per-step noise on the
first SCARA experiment only, where it is cheap), seeds 0 and 7, 40 updates. Every run's
noise-free costs and their terms, the rollouts' mean and minimum costs, the exploration
magnitudes, the final weights, T_rate and the exploration modes go into one SHA-256.

    python bench/fingerprint.py            # one line: the number of runs and the digest
    python bench/fingerprint.py --runs     # a line per run too, to find the one that moved
"""
from __future__ import annotations

import argparse
import hashlib
from pathlib import Path

import numpy as np

from pi2kcca.config import load_config
from pi2kcca.experiment import build, run_seed

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
EXPERIMENTS = ("scara_via_one", "scara_via_two", "ur5_via_one")
METHODS = ("pi2", "pi2-cma", "pi2-kcca", "pi2bb", "pi2-coupled", "pi2-block")
SEEDS = (0, 7)
UPDATES = 40
FIELDS = ("cost", "cost_terms", "rollout_mean_cost", "rollout_min_cost", "exploration", "weights", "trate", "mode")


def variants():
    """(experiment, noise, re-use, path): every learner setting of the fingerprint."""
    for name in EXPERIMENTS:
        for noise in ("per_rollout", "per_step"):
            for reuse in ((0, 3) if noise == "per_rollout" else (0,)):
                for path in (False, True):
                    yield name, noise, reuse, path


def experiment_for(name: str, noise: str, reuse: int, path: bool):
    """The experiment of that config with the fingerprint's learner settings."""
    source = CONFIGS / f"{name}.yaml"
    config = load_config(source)
    data = config.model_dump()
    learner = data["learner"]
    learner.update(updates=UPDATES, noise=noise, reuse=reuse)
    learner["cma"]["evolution_path"]["enabled"] = path
    learner["kcca"].update(trate_max=0.1, trate_min=0.05)
    return build(type(config).model_validate(data, context={"base_dir": Path("/")}), source)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", action="store_true", help="print each run's own digest too")
    args = parser.parse_args()
    digest, count = hashlib.sha256(), 0
    for name, noise, reuse, path in variants():
        experiment = experiment_for(name, noise, reuse, path)
        for method in METHODS:
            if noise == "per_step" and method in ("pi2-coupled", "pi2-block") and name != "scara_via_one":
                continue
            for seed in SEEDS:
                history = experiment.learner(method).run(seed=run_seed(seed))
                run = hashlib.sha256()
                for field in FIELDS:
                    value = getattr(history, field, None)
                    if value is not None:
                        run.update(np.ascontiguousarray(np.asarray(value)).tobytes())
                digest.update(run.digest())
                count += 1
                if args.runs:
                    print(name, noise, f"reuse={reuse}", f"path={path}", method, f"seed={seed}", run.hexdigest()[:16])
    print(count, "runs", digest.hexdigest())


if __name__ == "__main__":
    main()
