"""The report's tables as data (title, header, rows of formatted cells, a note), built once
from a summary and rendered both into summary.md and into report.html, so the two never
disagree; ``experiments_tables`` puts several results folders side by side (the README's
results: ``pi2kcca-cli table``). Every number is formatted by :mod:`pi2kcca.formatting`."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

from .config import GUIDED_METHODS
from .formatting import MISSING, number, p_value
from .formatting import percent as _percent_text
from .summary import BASELINE, CHALLENGER, METHOD_LABELS


@dataclass(frozen=True)
class Table:
    title: str
    header: list[str]
    rows: list[list[str]]
    note: str = ""  # one or two sentences shown under the table


def _g(value: float) -> str:
    return number(value)


def _percent(value: float) -> str:
    return _percent_text(value, 1)


def _ratio(value: float) -> str:
    return number(value, 3)


def _ci(stats: dict[str, float], scale=_g) -> str:
    return f"[{scale(stats['ci_low'])}, {scale(stats['ci_high'])}]"


def _label(method: str) -> str:
    return METHOD_LABELS.get(method, method)


def report_tables(summary: dict[str, Any]) -> list[Table]:
    """Every table of one results folder's report, in reading order."""
    tables = [_final_cost(summary), _initial_cost(summary), _reduction(summary), _comparisons(summary),
              _guidance(summary), _dependence(summary), _per_run_guidance(summary), _via(summary)]
    return [table for table in tables if table is not None]


def _final_cost(summary: dict[str, Any]) -> Table:
    rows = [[_label(m), str(s["runs"]), _g(s["final_cost"]["mean"]), _g(s["final_cost"]["median"]),
             _g(s["final_cost"]["std"]), _ci(s["final_cost"])] for m, s in summary["per_method"].items()]
    return Table("Final cost (paper Tables 1–3)",
                 ["method", "runs", "mean", "median", "std", "95 % CI of mean"], rows,
                 "The noise-free cost of eq. 4 after the last update. CI: seeded percentile bootstrap "
                 "(10 000 resamples), within [0, ∞).")


def _initial_cost(summary: dict[str, Any]) -> Table:
    initial = next(iter(summary["per_method"].values()))["initial_cost"]
    header, row = ["J₀ median", "J₀ range"], [_g(initial["median"]), f"{_g(initial['min'])} – {_g(initial['max'])}"]
    paper, note = summary["paper"], ""
    if paper:
        implied = paper["implied_initial_cost"]
        header += ["paper's J₀ implied by its PI²-CMA run", "by its PI²-KCCA runs"]
        row += [_g(implied[BASELINE]), _g(implied[CHALLENGER])]
        note = "The paper gives no J₀; its final costs (Tables 1–3) over 1 − its rates (Table 4) imply one."
    return Table("Initial cost J₀ (the demonstration's noise-free cost, every method)",
                 header, [row], note)


def _reduction(summary: dict[str, Any]) -> Table:
    early, paper = summary["early_update"], summary["paper"]
    header = ["method", f"mean at update {early}", "95 % CI", f"mean at update {summary['updates']}", "95 % CI",
              "median at the end"]
    if paper:
        header.append(f"paper's Table 4 (experiment {paper['experiment']})")
    rows = []
    for m, s in summary["per_method"].items():
        row = [_label(m), _percent(s["early_reduction_rate"]["mean"]), _ci(s["early_reduction_rate"], _percent),
               _percent(s["reduction_rate"]["mean"]), _ci(s["reduction_rate"], _percent),
               _percent(s["reduction_rate"]["median"])]
        if paper:
            rate = paper["reduction_rate"].get(m)
            row.append(MISSING if rate is None else _percent(rate))
        rows.append(row)
    return Table("Reduction rate 1 − J/J₀ per run, in % (paper Table 4)", header, rows,
                 "CI: seeded percentile bootstrap, within (−∞, 100 %].")


def _comparisons(summary: dict[str, Any]) -> Optional[Table]:
    comparisons = summary["comparisons"]
    if not comparisons:
        return None
    rows = []
    for c in comparisons:
        w = c["wilcoxon"]
        rows.append([_label(c["method"]), c["horizon"], _ratio(w["median_ratio"]),
                     f"[{_ratio(w['ratio_ci_low'])}, {_ratio(w['ratio_ci_high'])}]",
                     _lower_higher(w), str(round(w["share_equal"] * w["n_pairs"])), p_value(w["p_value"]),
                     p_value(c["holm_p"]),
                     p_value(c["mann_whitney"]["p_value"])])
    return Table(f"Each method against {_label(BASELINE)}, paired by seed",
                 ["method", "cost at", "median ratio", "95 % CI", "seeds lower / higher", "seeds equal",
                  "Wilcoxon p", "Holm p", "Mann–Whitney p"], rows,
                 "Ratio: the method's cost over PI²-CMA's of the same seed (below 1: lower). Primary test: "
                 "two-sided Wilcoxon signed-rank on the paired costs (zero differences dropped); Holm's "
                 "correction over every row; Mann–Whitney (unpaired) as a secondary check.")


def _lower_higher(w: dict[str, Any]) -> str:
    """Seeds where the method's cost is lower / higher than the baseline's."""
    lower, equal = round(w["share_lower"] * w["n_pairs"]), round(w["share_equal"] * w["n_pairs"])
    return f"{lower} / {w['n_pairs'] - lower - equal}"


def _guided(summary: dict[str, Any]) -> dict[str, Any]:
    return {m: s for m, s in summary["per_method"].items() if "guidance" in s}


def _guidance(summary: dict[str, Any]) -> Optional[Table]:
    guided = _guided(summary)
    if not guided:
        return None
    rows = [[_label(m), f"{g['runs_with_pcm']} / {s['runs']}", f"{g['runs_recording']} / {s['runs']}",
             str(g["recorded_updates"]), f"{g['runs_guided']} / {s['runs']}", str(g["guided_updates"]),
             f"{g['couplings_passed']} / {g['couplings_tested']}"]
            for m, s in guided.items() for g in [s["guidance"]]]
    total_updates = summary["updates"]
    return Table("What the guidance did",
                 ["method", "runs with a PCM", "runs recording", "recorded updates", "runs guided",
                  "guided updates", "couplings passing the held-out test"], rows,
                 f"Updates summed over runs ({total_updates} per run). A coupling is tested at every "
                 "PCM fit; at level 0.05 about 5 % pass without any dependence.")


def _dependence(summary: dict[str, Any]) -> Optional[Table]:
    rows = []
    for m, s in _guided(summary).items():
        d = s["dependence"]
        if d["cases"] == 0:
            rows.append([_label(m), "0"] + [MISSING] * 4)
            continue
        rows.append([_label(m), str(d["cases"]), number(d["heldout_median"], 3), number(d["permuted_median"], 3),
                     _percent(d["share_beating_all"]), _percent(d["chance_share"])])
    if not rows:
        return None
    return Table("Dependence diagnostic of the recorded noise",
                 ["method", "(run, joint) cases", "median held-out r", "median r, ε_j permuted",
                  "% beating every permutation", "% by chance"], rows,
                 "Per run and joint, the last PCM fit: the held-out canonical correlation of (ε₁, ε_j) "
                 "against the same fit with ε_j permuted among the samples of each update.")


def _per_run_guidance(summary: dict[str, Any]) -> Optional[Table]:
    guided = [r for r in summary["runs"] if "guidance" in r]
    if not guided:
        return None
    baseline = {r["seed"]: r["final_cost"] for r in summary["runs"] if r["method"] == BASELINE}
    rows = []
    for r in guided:
        g = r["guidance"]
        ratio = r["final_cost"] / baseline[r["seed"]] if r["seed"] in baseline else float("nan")
        rows.append([_label(r["method"]), str(r["seed"]), "yes" if g["pcm_fitted"] else "no",
                     str(g["recorded_updates"]), str(g["guided_updates"]),
                     f"{g['couplings_passed']} / {g['couplings_tested']}", _g(ratio)])
    return Table("Per run: the guidance's counts",
                 ["method", "seed", "PCM fitted", "recorded updates", "guided updates",
                  "couplings passed / tested", f"final cost / {_label(BASELINE)}'s"], rows)


def _via(summary: dict[str, Any]) -> Optional[Table]:
    vias = summary["via_points"]
    if not vias:
        return None
    header = ["method"] + [f"via {v.get('via', i) + 1}{' orientation' if v['space'] == 'orientation' else ''} at "
                           f"{v['time']:g} s: median (max) [{v['unit']}]" for i, v in enumerate(vias)]
    rows = [[_label(m)] + [f"{_g(e['median'])} ({_g(e['max'])})" for e in s["via_errors"]]
            for m, s in summary["per_method"].items()]
    return Table("Via-point error of the learned movement", header, rows,
                 "Distance of the final movement from each via-point at its via time (for a via pose "
                 "also the angle of the rotation from the tool's orientation to the target's).")


def experiments_tables(summaries: list[dict[str, Any]]) -> list[Table]:
    """Several results folders side by side: reduction rates (early and final) beside the
    paper's, the paired comparisons with PI²-CMA, and what the guidance did."""
    methods = list(dict.fromkeys(m for s in summaries for m in s["methods"]))
    rates, comparisons, guidance = [], [], []
    for s in summaries:
        name = s["name"] or "?"
        cells = [name, s["noise"], _g(_median_initial(s))]
        cells += [MISSING if m not in s["per_method"] else
                  f"{_percent(s['per_method'][m]['early_reduction_rate']['mean'])} → "
                  f"{_percent(s['per_method'][m]['reduction_rate']['mean'])}" for m in methods]
        paper = s["paper"]
        cells.append(MISSING if not paper else
                     f"{_percent(paper['reduction_rate'][BASELINE])} / {_percent(paper['reduction_rate'][CHALLENGER])}"
                     f" (J₀ {_g(paper['implied_initial_cost'][BASELINE])})")
        rates.append(cells)
        for c in (c for c in s["comparisons"] if c["method"] in GUIDED_METHODS):
            w = c["wilcoxon"]
            comparisons.append([name, _label(c["method"]), c["horizon"], _ratio(w["median_ratio"]),
                                f"[{_ratio(w['ratio_ci_low'])}, {_ratio(w['ratio_ci_high'])}]",
                                _lower_higher(w), str(round(w["share_equal"] * w["n_pairs"])),
                                p_value(w["p_value"]), p_value(c["holm_p"])])
        for m, numbers in s["per_method"].items():
            if "guidance" not in numbers:
                continue
            g, d = numbers["guidance"], numbers["dependence"]
            diagnostic = (MISSING if d["cases"] == 0 else
                          f"{number(d['heldout_median'], 3)} vs {number(d['permuted_median'], 3)}; "
                          f"{_percent(d['share_beating_all'])} % (chance {_percent(d['chance_share'])} %)")
            guidance.append([name, _label(m), f"{g['runs_with_pcm']} / {numbers['runs']}",
                             str(g["recorded_updates"]), str(g["guided_updates"]),
                             f"{g['couplings_passed']} / {g['couplings_tested']}", diagnostic])
    early = sorted({s["early_update"] for s in summaries})
    return [
        Table("Mean reduction rate in %, early → end",
              ["experiment", "noise", "J₀ (median)"] + [_label(m) for m in methods] +
              ["paper PI²-CMA / PI²-KCCA (implied J₀)"], rates,
              f"Early: after update {', '.join(map(str, early))}; end: after the last update."),
        Table(f"PI²-KCCA and its shuffled control against {_label(BASELINE)}, paired by seed",
              ["experiment", "method", "cost at", "median ratio", "95 % CI", "seeds lower / higher",
               "seeds equal", "Wilcoxon p", "Holm p"], comparisons, "Holm's correction over every comparison of one experiment's "
               "report (PI² against PI²-CMA included; each summary.md lists them all)."),
        Table("What the guidance did and the dependence diagnostic",
              ["experiment", "method", "runs with a PCM", "recorded updates", "guided updates",
               "couplings passed / tested", "held-out r vs permuted; % beating all 10 permutations"],
              guidance),
    ]


def _median_initial(summary: dict[str, Any]) -> float:
    return next(iter(summary["per_method"].values()))["initial_cost"]["median"]


__all__ = ["Table", "experiments_tables", "report_tables"]
