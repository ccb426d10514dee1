"""The numbers of a results folder: per run (initial and final cost, reduction rate,
via-point errors), per method (statistics across seeds) and the comparison of PI²-KCCA
with PI²-CMA; all from the saved files, so ``report DIR`` rebuilds them exactly."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import numpy as np
import yaml

from . import run_store
from .config import ReportConfig
from .convergence import convergence_notes
from .formatting import number, p_value, signed
from .statistics import mann_whitney, reduction_rates, summarize

SIGNIFICANCE = 0.05
CHALLENGER, BASELINE = "pi2-kcca", "pi2-cma"
METHOD_LABELS = {"pi2": "PI²", "pi2-cma": "PI²-CMA", "pi2bb": "PIᴮᴮ", "pi2-kcca": "PI²-KCCA",
                 "pi2-kcca-shuffled": "PI²-KCCA shuffled"}


def load_saved_config(out: Path) -> dict[str, Any]:
    """The resolved config of a results folder as plain data (its paths need not exist)."""
    return yaml.safe_load((out / run_store.CONFIG_FILE).read_text())


def load_finished_runs(out: Path, config: dict[str, Any]) -> dict[str, list[run_store.RunRecord]]:
    """Finished runs per method, in seed order."""
    return {method: [run_store.load_run(out, method, seed) for seed in range(config["seeds"])
                     if run_store.is_finished(out, method, seed)]
            for method in config["learner"]["methods"]}


def via_step(time: float, dt: float) -> int:
    """The sample of a via time, rounded half up like the core's std::lround."""
    return int(np.floor(time / dt + 0.5))


def via_errors(run: run_store.RunRecord, config: dict[str, Any]) -> list[float]:
    """Distance to each via-point at its time: mm for Cartesian, joint units for joint."""
    errors = []
    for via in config["task"]["via_points"]:
        step = via_step(via["time"], config["dmp"]["dt"])
        if via["space"] == "cartesian":
            errors.append(1000.0 * float(np.linalg.norm(run.final["tool"][step] - via["target"])))
        else:
            errors.append(float(np.linalg.norm(run.final["position"][step] - via["target"])))
    return errors


def summarize_results(out: Path) -> dict[str, Any]:
    """Everything summary.json holds (deterministic: no times, no absolute paths)."""
    config = load_saved_config(out)
    runs = load_finished_runs(out, config)
    per_run = [_run_numbers(run, config) for method_runs in runs.values() for run in method_runs]
    methods = {method: _method_numbers(method, [r for r in per_run if r["method"] == method], runs[method])
               for method in runs if runs[method]}
    comparison = _comparison(per_run) if {CHALLENGER, BASELINE} <= set(methods) else None
    return {
        "name": config.get("name"),
        "methods": list(methods),
        "seeds": config["seeds"],
        "updates": config["learner"]["updates"],
        "rollouts_per_update": config["learner"]["rollouts"],
        "via_points": [{"time": v["time"], "space": v["space"], "unit": _via_unit(v)}
                       for v in config["task"]["via_points"]],
        "runs": per_run,
        "per_method": methods,
        "comparison": comparison,
        "verdict": verdict(methods, comparison),
        "convergence": convergence_notes(per_run, config["task"]["via_points"], _report_settings(config),
                                         config["learner"]["updates"], METHOD_LABELS),
    }


def _report_settings(config: dict[str, Any]) -> dict[str, Any]:
    """The saved config's report section (folders written before it existed: defaults)."""
    return ReportConfig.model_validate(config.get("report") or {}).model_dump()


def _via_unit(via: dict[str, Any]) -> str:
    return "mm" if via["space"] == "cartesian" else "joint units"


def _run_numbers(run: run_store.RunRecord, config: dict[str, Any]) -> dict[str, Any]:
    initial, final = float(run.cost[0]), float(run.cost[-1])
    return {"method": run.method, "seed": run.seed, "initial_cost": initial, "final_cost": final,
            "reduction_rate": float(reduction_rates(initial, final)),
            "via_errors": via_errors(run, config)}


def _method_numbers(method: str, numbers: list[dict[str, Any]],
                    runs: list[run_store.RunRecord]) -> dict[str, Any]:
    column = lambda key: [n[key] for n in numbers]  # noqa: E731
    via = np.array(column("via_errors")).reshape(len(numbers), -1)
    modes = [mode for run in runs for mode in run.modes]
    return {
        "runs": len(numbers),
        "initial_cost": summarize(column("initial_cost")).as_dict(),
        "final_cost": summarize(column("final_cost")).as_dict(),
        "reduction_rate": summarize(column("reduction_rate")).as_dict(),
        "via_errors": [summarize(via[:, i]).as_dict() for i in range(via.shape[1])],
        "modes": {name: modes.count(name) for name in ("random", "record", "guided")},
    }


def _comparison(per_run: list[dict[str, Any]]) -> dict[str, Any]:
    """Mann–Whitney test of the final costs of PI²-KCCA (a) against PI²-CMA (b)."""
    final = {m: [r["final_cost"] for r in per_run if r["method"] == m] for m in (CHALLENGER, BASELINE)}
    test = mann_whitney(final[CHALLENGER], final[BASELINE])
    return {"a": CHALLENGER, "b": BASELINE, "quantity": "final_cost", "alternative": "two-sided",
            "alpha": SIGNIFICANCE, "significant": test.p_value < SIGNIFICANCE, **test.as_dict()}


def verdict(methods: dict[str, Any], comparison: Optional[dict[str, Any]]) -> str:
    """One sentence: which method won (lowest median final cost) and whether PI²-KCCA's
    difference from PI²-CMA is significant."""
    if not methods:
        return "No finished runs."
    medians = {m: numbers["final_cost"]["median"] for m, numbers in methods.items()}
    ranked = sorted(medians, key=medians.get)
    others = ", ".join(f"{METHOD_LABELS[m]} {number(medians[m])}" for m in ranked[1:])
    sentence = f"{METHOD_LABELS[ranked[0]]} reached the lowest median final cost ({number(medians[ranked[0]])}"
    sentence += f"; {others})" if others else ")"
    if comparison is None:
        return sentence + "."
    challenger, baseline = medians[CHALLENGER], medians[BASELINE]
    direction = "lower than" if challenger < baseline else "higher than" if challenger > baseline else "equal to"
    significance = "significant" if comparison["significant"] else "not significant"
    return (f"{sentence}; PI²-KCCA's median final cost is {direction} PI²-CMA's, and the "
            f"difference is {significance} at α = {comparison['alpha']} (Mann–Whitney U = "
            f"{comparison['u']:g}, p = {p_value(comparison['p_value'])}, rank-biserial r = "
            f"{signed(comparison['rank_biserial'])}, {comparison['n_a']} vs {comparison['n_b']} runs).")
