"""The coupled-exploration benchmark (README "Coupled exploration"): pi2-coupled, its
control pi2-block, and the evolution path, against PI2-CMA and against their controls,
on the three experiment configs, at 20 and 100 updates, over a set of seeds.

Each run is the one `pi2kcca-cli run` makes for that (config, method, seed): the same
experiment build and learner seed (experiment.run_seed), so numbers equal the CLI's. The
20-update cost is the 20th update of the 100-update run: nothing in a run depends on its
horizon, so it is the cost a 20-update run ends with. Pairs are by seed; paired two-sided
Wilcoxon (statistics.wilcoxon_signed_rank), Holm over every comparison of the table
(statistics.holm), median of the per-seed ratios of final costs (below 1: the first
method ends lower).

    python bench/coupled_benchmark.py [--first-seed 0] [--seeds 30] [--workers 2]
"""
from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from pi2kcca.config import load_config
from pi2kcca.experiment import build, run_seed
from pi2kcca.statistics import holm, wilcoxon_signed_rank

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
EXPERIMENTS = ("scara_via_one", "scara_via_two", "ur5_via_one")
METHODS = ("pi2-cma", "pi2-coupled", "pi2-block")
HORIZONS = (20, 100)
# (challenger, baseline): method names, "+path" for the evolution path on.
COMPARISONS = (
    ("pi2-coupled", "pi2-cma"), ("pi2-block", "pi2-cma"), ("pi2-coupled", "pi2-block"),
    ("pi2-cma+path", "pi2-cma"), ("pi2-coupled+path", "pi2-coupled"), ("pi2-block+path", "pi2-block"),
    ("pi2-coupled+path", "pi2-cma"),
)


def _costs(job: tuple[str, bool, str, list[int]]) -> tuple[tuple[str, str], np.ndarray]:
    """Noise-free costs (seeds × (updates + 1)) of one experiment, path setting and method."""
    name, path, method, seeds = job
    config = load_config(CONFIGS / f"{name}.yaml")
    data = config.model_dump()
    data["learner"]["methods"] = [method]
    data["learner"]["updates"] = max(HORIZONS)
    data["learner"]["cma"]["evolution_path"]["enabled"] = path
    experiment = build(type(config).model_validate(data, context={"base_dir": Path("/")}), CONFIGS / f"{name}.yaml")
    learner = experiment.learner(method)
    costs = np.array([learner.run(seed=run_seed(s)).cost for s in seeds])
    return (name, method + ("+path" if path else "")), costs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--seeds", type=int, default=30)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    jobs = [(name, path, method, seeds) for name in EXPERIMENTS for path in (False, True) for method in METHODS]
    started = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        costs = dict(pool.map(_costs, jobs))
    elapsed = time.perf_counter() - started
    rows = []
    for name in EXPERIMENTS:
        for horizon in HORIZONS:
            for challenger, baseline in COMPARISONS:
                a, b = costs[(name, challenger)][:, horizon], costs[(name, baseline)][:, horizon]
                rows.append((name, horizon, challenger, baseline, wilcoxon_signed_rank(a, b)))
    adjusted = holm([r[4].p_value for r in rows])
    print(f"seeds {seeds[0]}-{seeds[-1]}, {len(jobs) * len(seeds)} runs of {max(HORIZONS)} updates "
          f"in {elapsed:.0f} s on {args.workers} workers; Holm over {len(rows)} comparisons\n")
    print("| experiment | updates | method | against | median ratio | seeds lower | Wilcoxon p | Holm p | verdict |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (name, horizon, challenger, baseline, test), p_holm in zip(rows, adjusted):
        verdict = "n.s." if p_holm >= 0.05 else ("better" if test.median_ratio < 1 else "WORSE")
        print(f"| {name} | {horizon} | {challenger} | {baseline} | {test.median_ratio:.2f} | "
              f"{test.share_lower * 100:.0f} % | {test.p_value:.2g} | {p_holm:.2g} | {verdict} |")


if __name__ == "__main__":
    main()
