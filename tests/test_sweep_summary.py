"""The sweep's summary: per point × method the median final cost of the saved runs with a
bootstrap interval around it, each method against PI²-CMA paired by seed (Wilcoxon, as
scipy computes it on the saved costs), Holm-corrected over every comparison of the sweep,
a figure per varied parameter, and `report` on the sweep folder rebuilds all of it."""
from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import stats

from pi2kcca import run_store
from pi2kcca.cli import main
from pi2kcca.sweep_config import load_sweep
from sweep_helpers import write_sweep


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    folder = tmp_path_factory.mktemp("summary")
    path = write_sweep(folder, updates=3, seeds=6, methods=["pi2", "pi2-cma", "pi2-kcca"])
    assert main(["sweep", str(path), "--quiet", "--workers", "2"]) == 0
    return load_sweep(path), folder / "out"


def saved_final_costs(out, point, method, seeds):
    return np.array([run_store.read_history_csv(run_store.run_dir(out / "points" / point, method, s)
                                                / "history.csv")[0]["cost"][-1] for s in range(seeds)])


def holm_by_hand(p):
    """Holm's step-down: sorted p_(i) · (m − i + 1), running maximum, capped at 1."""
    order = sorted(range(len(p)), key=lambda i: p[i])
    adjusted, running = [0.0] * len(p), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[i]))
        adjusted[i] = running
    return adjusted


def test_medians_and_paired_tests_match_the_saved_runs(swept):
    sweep, out = swept
    summary = json.loads((out / "summary.json").read_text())
    assert [p["name"] for p in summary["points"]] == [p.name for p in sweep.points]
    p_values, holm_values = [], []
    for point in summary["points"]:
        baseline = saved_final_costs(out, point["name"], "pi2-cma", 6)
        for method in ("pi2", "pi2-cma", "pi2-kcca"):
            costs = saved_final_costs(out, point["name"], method, 6)
            numbers = point["methods"][method]
            assert numbers["median"] == pytest.approx(np.median(costs), rel=1e-12)
            assert 0 <= numbers["ci_low"] <= numbers["median"] <= numbers["ci_high"]
            assert costs.min() <= numbers["ci_low"] and numbers["ci_high"] <= costs.max()
        assert "pi2-cma" not in point["comparisons"]
        for method in ("pi2", "pi2-kcca"):
            test = point["comparisons"][method]
            costs = saved_final_costs(out, point["name"], method, 6)
            if np.any(costs != baseline):
                expected = stats.wilcoxon(costs, baseline, alternative="two-sided").pvalue
            else:
                expected = 1.0
            assert test["p_value"] == pytest.approx(expected, rel=1e-12)
            assert test["median_ratio"] == pytest.approx(np.median(costs / baseline), rel=1e-12)
            p_values.append(test["p_value"])
            holm_values.append(test["p_holm"])
    # The family is the whole sweep: 4 points × 2 methods against PI²-CMA.
    assert len(p_values) == 8
    assert holm_values == pytest.approx(holm_by_hand(p_values), rel=1e-12)


def test_markdown_table_and_one_figure_per_parameter(swept):
    sweep, out = swept
    text = (out / "summary.md").read_text()
    assert text.count("\n| 5") + text.count("\n| 10") == 4  # one row per point
    assert "Holm-corrected over all 8 comparisons" in text
    for name in ("final_cost_vs_learner.sigma.png", "final_cost_vs_learner.kcca.trate_max.png"):
        assert (out / "plots" / name).is_file() and f"plots/{name}" in text


def test_report_rebuilds_the_sweep_summary(swept, capsys):
    _, out = swept
    before = (out / "summary.json").read_text(), (out / "summary.md").read_text()
    (out / "summary.json").unlink()
    assert main(["report", str(out)]) == 0
    assert "reports of 4 points" in capsys.readouterr().out
    assert ((out / "summary.json").read_text(), (out / "summary.md").read_text()) == before


def test_figure_lines_leave_out_parameters_that_move_together():
    from pi2kcca.sweep_plots import _groups

    points = [{"values": {"learner.kcca.trate_max": high, "learner.kcca.trate_min": high / 2, "learner.sigma": sigma}}
              for high in (0.1, 0.2, 0.4) for sigma in (5.0, 10.0)]
    # The thresholds are set as pairs: against one of them, one line per σ of 3 points.
    groups = _groups(points, "learner.kcca.trate_max")
    assert sorted(groups) == ["sigma=10.0", "sigma=5.0"] and all(len(g) == 3 for g in groups.values())
    # Against σ, one line per threshold pair (both named).
    groups = _groups(points, "learner.sigma")
    assert sorted(groups) == ["trate_max=0.1, trate_min=0.05", "trate_max=0.2, trate_min=0.1",
                              "trate_max=0.4, trate_min=0.2"]
