"""The numbers of a results folder: per run (initial, early and final cost, reduction
rates, via-point errors, and for the guided methods what the guidance did), per method
(statistics across seeds, the dependence diagnostic) and the paired comparison of every
method with PI²-CMA; all from the saved files, so ``report DIR`` rebuilds them exactly.
The report's tables are built from these numbers in ``tables``."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Optional

import numpy as np
import yaml

from . import run_store
from .config import GUIDED_METHODS, ReportConfig
from .convergence import convergence_notes
from .formatting import number, p_value
from .statistics import COST_BOUNDS, RATE_BOUNDS, holm, mann_whitney, reduction_rates, summarize
from .statistics import wilcoxon_signed_rank

SIGNIFICANCE = 0.05
CHALLENGER, BASELINE, CONTROL = "pi2-kcca", "pi2-cma", "pi2-kcca-shuffled"
METHOD_LABELS = {"pi2": "PI²", "pi2-cma": "PI²-CMA", "pi2bb": "PIᴮᴮ", "pi2-kcca": "PI²-KCCA",
                 "pi2-kcca-shuffled": "PI²-KCCA shuffled", "pi2-coupled": "PI²-coupled", "pi2-block": "PI²-block"}

# The paper's figures: final costs of Tables 1–3 (one PI²-CMA run, five PI²-KCCA runs) and
# the reduction rates of Table 4 (fractions). Its initial cost is not given; 1 − rate =
# J_final/J₀ implies J₀ = J_final/(1 − rate), from either method's row.
PAPER = {
    1: {"final_cost": {"pi2-cma": [2.561e8], "pi2-kcca": [1.229e8, 1.452e8, 1.556e8, 1.758e8, 1.373e8]},
        "reduction_rate": {"pi2-cma": 0.942, "pi2-kcca": 0.969}},
    2: {"final_cost": {"pi2-cma": [2.284e8], "pi2-kcca": [1.207e8, 1.297e8, 1.491e8, 1.296e8, 1.269e8]},
        "reduction_rate": {"pi2-cma": 0.830, "pi2-kcca": 0.905}},
    3: {"final_cost": {"pi2-cma": [4.326e9], "pi2-kcca": [7.627e8, 5.127e8, 8.790e8, 7.310e8, 6.591e8]},
        "reduction_rate": {"pi2-cma": 0.736, "pi2-kcca": 0.960}},
}


def paper_figures(experiment: Optional[int]) -> Optional[dict[str, Any]]:
    """The paper's Table 4 rates and the initial cost they imply, for experiment 1, 2 or 3."""
    if experiment is None:
        return None
    figures = PAPER[experiment]
    implied = {m: float(np.mean(figures["final_cost"][m]) / (1.0 - figures["reduction_rate"][m]))
               for m in figures["reduction_rate"]}
    return {"experiment": experiment, "reduction_rate": dict(figures["reduction_rate"]),
            "implied_initial_cost": implied}


def load_saved_config(out: Path) -> dict[str, Any]:
    """The resolved config of a results folder as plain data (its paths need not exist)."""
    return yaml.safe_load((out / run_store.CONFIG_FILE).read_text())


def seed_range(config: dict[str, Any]) -> range:
    """The seeds of a saved config (folders written before first_seed existed start at 0)."""
    first = config.get("first_seed", 0)
    return range(first, first + config["seeds"])


def early_update(config: dict[str, Any]) -> int:
    """The report's early horizon, capped at the number of updates."""
    return min(_report_settings(config)["early_update"], config["learner"]["updates"])


def load_finished_runs(out: Path, config: dict[str, Any]) -> dict[str, list[run_store.RunRecord]]:
    """Finished runs per method, in seed order."""
    return {method: [run_store.load_run(out, method, seed) for seed in seed_range(config)
                     if run_store.is_finished(out, method, seed)]
            for method in config["learner"]["methods"]}


def via_step(time: float, dt: float) -> int:
    """The sample of a via time, rounded half up like the core's std::lround."""
    return int(np.floor(time / dt + 0.5))


def via_measures(config: dict[str, Any]) -> list[dict[str, Any]]:
    """What the report measures at the via-points, in order: each via-point's distance, and
    right after it a via pose's orientation error. ``via`` is the via-point's index."""
    measures = []
    for i, via in enumerate(config["task"]["via_points"]):
        measures.append({"via": i, "time": via["time"], "space": via["space"], "unit": _via_unit(via)})
        if via.get("orientation") is not None:
            measures.append({"via": i, "time": via["time"], "space": "orientation", "unit": "deg"})
    return measures


def via_errors(run: run_store.RunRecord, config: dict[str, Any]) -> list[float]:
    """Each via measure at its time (via_measures): mm for Cartesian, joint units for
    joint, and for a via pose the angle (deg) of the rotation from the tool's orientation
    to the target's."""
    errors = []
    for measure in via_measures(config):
        via = config["task"]["via_points"][measure["via"]]
        step = via_step(via["time"], config["dmp"]["dt"])
        if measure["space"] == "orientation":
            errors.append(float(np.degrees(rotation_angle(run.final["tool_orientation"][step], via["orientation"]))))
        elif via["space"] == "cartesian":
            errors.append(1000.0 * float(np.linalg.norm(run.final["tool"][step] - via["target"])))
        else:
            errors.append(float(np.linalg.norm(run.final["position"][step] - via["target"])))
    return errors


def rotation_angle(a: Any, b: Any) -> float:
    """Angle (rad) of the relative rotation between two quaternions (x, y, z, w; any norm)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    cosine = abs(float(np.dot(a, b))) / (np.linalg.norm(a) * np.linalg.norm(b))
    return 2.0 * float(np.arccos(min(1.0, cosine)))


def summarize_results(out: Path) -> dict[str, Any]:
    """Everything summary.json holds (deterministic: no times, no absolute paths)."""
    config = load_saved_config(out)
    runs = load_finished_runs(out, config)
    early = early_update(config)
    per_run = [_run_numbers(run, config, early) for method_runs in runs.values() for run in method_runs]
    methods = {method: _method_numbers([r for r in per_run if r["method"] == method])
               for method in runs if runs[method]}
    comparisons = compare_with_baseline(per_run, list(methods))
    return {
        "name": config.get("name"),
        "methods": list(methods),
        "first_seed": config.get("first_seed", 0),
        "seeds": config["seeds"],
        "updates": config["learner"]["updates"],
        "early_update": early,
        "rollouts_per_update": config["learner"]["rollouts"],
        "noise": config["learner"]["noise"],
        "via_points": via_measures(config),
        "paper": paper_figures(_report_settings(config)["paper_experiment"]),
        "runs": per_run,
        "per_method": methods,
        "comparisons": comparisons,
        "verdict": verdict(methods, comparisons),
        "convergence": convergence_notes(per_run, via_measures(config), _report_settings(config),
                                         config["learner"]["updates"], METHOD_LABELS),
    }


def _report_settings(config: dict[str, Any]) -> dict[str, Any]:
    """The saved config's report section (folders written before it existed: defaults)."""
    return ReportConfig.model_validate(config.get("report") or {}).model_dump()


def _via_unit(via: dict[str, Any]) -> str:
    return "mm" if via["space"] == "cartesian" else "joint units"


def _run_numbers(run: run_store.RunRecord, config: dict[str, Any], early: int) -> dict[str, Any]:
    initial, early_cost, final = float(run.cost[0]), float(run.cost[early]), float(run.cost[-1])
    numbers = {"method": run.method, "seed": run.seed, "initial_cost": initial, "early_cost": early_cost,
               "final_cost": final, "reduction_rate": float(reduction_rates(initial, final)),
               "early_reduction_rate": float(reduction_rates(initial, early_cost)),
               "via_errors": via_errors(run, config)}
    if run.method in GUIDED_METHODS:
        numbers["guidance"] = guidance_counts(run)
        numbers["dependence"] = dependence_cases(run)
    return numbers


def guidance_counts(run: run_store.RunRecord) -> dict[str, Any]:
    """What the guidance did in one run: whether a PCM was ever fitted, how many updates
    recorded and were guided, and how many coupling fits passed the held-out test."""
    significant = run.arrays.get("dependence_significant", np.zeros(0, dtype=bool))
    return {"pcm_fitted": bool(np.isfinite(run.arrays["pcm"]).any()),
            "recorded_updates": run.modes.count("record"),
            "guided_updates": run.modes.count("guided"),
            "couplings_tested": int(significant.size),
            "couplings_passed": int(np.count_nonzero(significant))}


def dependence_cases(run: run_store.RunRecord) -> list[dict[str, Any]]:
    """The dependence diagnostic of one run, one case per joint: its last PCM fit (the
    coupling in force at the end), the real held-out correlation against the median of
    its permuted refits, and whether it beats every permutation."""
    arrays = run.arrays
    if "dependence_joint" not in arrays or arrays["dependence_joint"].size == 0:
        return []
    joints, real, permuted = arrays["dependence_joint"], arrays["dependence_heldout"], arrays["dependence_permuted"]
    cases = []
    for joint in np.unique(joints):
        last = np.flatnonzero(joints == joint)[-1]
        cases.append({"joint": int(joint), "fits": int(np.count_nonzero(joints == joint)),
                      "heldout": float(real[last]), "permuted_median": float(np.median(permuted[last])),
                      "beats_all_permutations": bool(real[last] > permuted[last].max()),
                      "permutations": int(permuted.shape[1])})
    return cases


def _method_numbers(numbers: list[dict[str, Any]]) -> dict[str, Any]:
    column = lambda key: [n[key] for n in numbers]  # noqa: E731
    via = np.array(column("via_errors")).reshape(len(numbers), -1)
    result = {
        "runs": len(numbers),
        "initial_cost": summarize(column("initial_cost"), COST_BOUNDS).as_dict(),
        "early_cost": summarize(column("early_cost"), COST_BOUNDS).as_dict(),
        "final_cost": summarize(column("final_cost"), COST_BOUNDS).as_dict(),
        "reduction_rate": summarize(column("reduction_rate"), RATE_BOUNDS).as_dict(),
        "early_reduction_rate": summarize(column("early_reduction_rate"), RATE_BOUNDS).as_dict(),
        "via_errors": [summarize(via[:, i], COST_BOUNDS).as_dict() for i in range(via.shape[1])],
    }
    if "guidance" in numbers[0]:
        result["guidance"] = _guidance_totals([n["guidance"] for n in numbers])
        result["dependence"] = _dependence_summary([case for n in numbers for case in n["dependence"]])
    return result


def _guidance_totals(counts: list[dict[str, Any]]) -> dict[str, Any]:
    total = lambda key: int(sum(c[key] for c in counts))  # noqa: E731
    return {"runs_with_pcm": total("pcm_fitted"), "recorded_updates": total("recorded_updates"),
            "guided_updates": total("guided_updates"), "couplings_tested": total("couplings_tested"),
            "couplings_passed": total("couplings_passed"),
            "runs_recording": int(sum(c["recorded_updates"] > 0 for c in counts)),
            "runs_guided": int(sum(c["guided_updates"] > 0 for c in counts))}


def _dependence_summary(cases: list[dict[str, Any]]) -> dict[str, Any]:
    """Across (run, joint) cases: the median real and permuted held-out correlation and the
    share of cases whose real value beats every permutation (chance: 1/(permutations + 1))."""
    if not cases:
        return {"cases": 0}
    permutations = cases[0]["permutations"]
    return {"cases": len(cases),
            "heldout_median": float(np.median([c["heldout"] for c in cases])),
            "permuted_median": float(np.median([c["permuted_median"] for c in cases])),
            "share_beating_all": float(np.mean([c["beats_all_permutations"] for c in cases])),
            "chance_share": 1.0 / (permutations + 1), "permutations": permutations}


def compare_with_baseline(per_run: list[dict[str, Any]], methods: list[str]) -> list[dict[str, Any]]:
    """Every method against PI²-CMA, paired by seed, on the final and the early cost: the
    two-sided Wilcoxon signed-rank test (primary) with the median per-seed ratio and the
    share of seeds won, the Mann–Whitney test (secondary), and Holm's correction over all
    the comparisons of the report."""
    if BASELINE not in methods:
        return []
    cost = {(r["method"], r["seed"]): r for r in per_run}
    comparisons = []
    for method in (m for m in methods if m != BASELINE):
        seeds = sorted(s for (m, s) in cost if m == method and (BASELINE, s) in cost)
        if not seeds:
            continue
        for horizon, key in (("final", "final_cost"), ("early", "early_cost")):
            a = [cost[(method, s)][key] for s in seeds]
            b = [cost[(BASELINE, s)][key] for s in seeds]
            comparisons.append({"method": method, "baseline": BASELINE, "horizon": horizon, "quantity": key,
                                "wilcoxon": wilcoxon_signed_rank(a, b).as_dict(),
                                "mann_whitney": mann_whitney(a, b).as_dict()})
    for comparison, adjusted in zip(comparisons, holm([c["wilcoxon"]["p_value"] for c in comparisons])):
        comparison["holm_p"] = adjusted
        comparison["significant"] = adjusted < SIGNIFICANCE
    return comparisons


def find_comparison(comparisons: list[dict[str, Any]], method: str, horizon: str = "final") -> Optional[dict]:
    return next((c for c in comparisons if c["method"] == method and c["horizon"] == horizon), None)


def describe_comparison(c: dict[str, Any]) -> str:
    """e.g. "PI²-KCCA/PI²-CMA final cost: median per-seed ratio 0.98, lower in 14 and higher
    in 13 of 30 seeds, Wilcoxon p = 0.41, Holm p = 1"."""
    w = c["wilcoxon"]
    lower, equal = round(w["share_lower"] * w["n_pairs"]), round(w["share_equal"] * w["n_pairs"])
    return (f"{METHOD_LABELS[c['method']]}/{METHOD_LABELS[c['baseline']]} {c['horizon']} cost: median per-seed "
            f"ratio {number(w['median_ratio'], 3)}, lower in {lower} and higher in {w['n_pairs'] - lower - equal} "
            f"of {w['n_pairs']} seeds, "
            f"Wilcoxon p = {p_value(w['p_value'])}, Holm p = {p_value(c['holm_p'])}")


def verdict(methods: dict[str, Any], comparisons: list[dict[str, Any]]) -> str:
    """Which method reached the lowest median final cost, and how PI²-KCCA and its
    shuffled control compare with PI²-CMA seed by seed."""
    if not methods:
        return "No finished runs."
    medians = {m: numbers["final_cost"]["median"] for m, numbers in methods.items()}
    ranked = sorted(medians, key=medians.get)
    others = ", ".join(f"{METHOD_LABELS[m]} {number(medians[m])}" for m in ranked[1:])
    sentence = f"{METHOD_LABELS[ranked[0]]} reached the lowest median final cost ({number(medians[ranked[0]])}"
    sentence += f"; {others})." if others else ")."
    for method in (CHALLENGER, CONTROL):
        c = find_comparison(comparisons, method)
        if c is not None:
            outcome = "significant" if c["significant"] else "not significant"
            sentence += f" {describe_comparison(c)} ({outcome} at α = {SIGNIFICANCE} after Holm)."
    return sentence
