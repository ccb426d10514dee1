"""Statistics against scipy/numpy on hand-made data, and the report's verdict sentence."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from pi2kcca.statistics import bootstrap_interval, curve_band, mann_whitney, reduction_rates, summarize
from pi2kcca.statistics import holm
from pi2kcca.summary import compare_with_baseline, via_step, verdict

SAMPLE = [3.0, 1.0, 4.0, 1.5, 9.0, 2.6]


def test_summary_matches_numpy_and_scipy():
    s = summarize(SAMPLE)
    x = np.array(SAMPLE)
    assert (s.n, s.min, s.max) == (6, 1.0, 9.0)
    assert s.mean == pytest.approx(x.mean()) and s.median == pytest.approx(np.median(x))
    assert s.std == pytest.approx(x.std(ddof=1))
    assert (s.q25, s.q75) == pytest.approx(tuple(np.percentile(x, [25, 75])))
    assert (s.ci_low, s.ci_high) == bootstrap_interval(x)
    assert x.min() <= s.ci_low < x.mean() < s.ci_high <= x.max()


def test_confidence_interval_edge_cases():
    assert bootstrap_interval(np.array([2.0, 2.0, 2.0])) == (2.0, 2.0)
    single = summarize([5.0])
    assert single.mean == 5.0 and np.isnan(single.std) and np.isnan(single.ci_low)
    with pytest.raises(ValueError):
        summarize([])


def test_reduction_rate_per_run():
    np.testing.assert_allclose(reduction_rates([100.0, 10.0], [5.0, 10.0]), [0.95, 0.0])


def test_mann_whitney_u_and_rank_biserial_by_hand():
    a, b = [1.0, 2.0, 3.0], [2.0, 4.0, 5.0, 6.0]
    # of the 12 pairs, a > b once (3 > 2) and a = b once (2 = 2, counts ½): U_a = 1.5
    test = mann_whitney(a, b)
    assert test.u == 1.5 and (test.n_a, test.n_b) == (3, 4)
    assert test.rank_biserial == pytest.approx(2 * 1.5 / 12 - 1)
    assert test.p_value == pytest.approx(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)
    assert mann_whitney(b, a).rank_biserial == pytest.approx(-test.rank_biserial)


def test_mann_whitney_separated_samples_are_significant():
    low, high = np.arange(10.0), np.arange(10.0) + 100
    test = mann_whitney(low, high)
    assert test.rank_biserial == -1.0 and test.p_value < 1e-3


def test_curve_band_is_median_and_quartiles_per_point():
    curves = np.array([[1.0, 10.0], [2.0, 20.0], [3.0, 30.0], [4.0, 40.0]])
    band = curve_band(curves)
    np.testing.assert_allclose(band.median, [2.5, 25.0])
    np.testing.assert_allclose(band.q25, np.percentile(curves, 25, axis=0))
    np.testing.assert_allclose(band.q75, np.percentile(curves, 75, axis=0))


def test_via_step_rounds_half_up_like_the_core():
    assert via_step(0.3, 0.001) == 300 and via_step(0.0015, 0.001) == 2 and via_step(0.23, 0.001) == 230


def _methods(**medians):
    return {m.replace("_", "-"): {"final_cost": {"median": v}} for m, v in medians.items()}


def _runs(method, finals):
    return [{"method": method, "seed": seed, "final_cost": cost, "early_cost": 2 * cost}
            for seed, cost in enumerate(finals)]


def test_every_method_is_compared_with_pi2_cma_paired_and_holm_corrected():
    cma = [10.0, 12.0, 9.0, 15.0, 11.0, 13.0, 10.5, 14.0]
    kcca = [0.5 * c for c in cma]  # lower in every seed
    shuffled = list(cma)          # equal in every seed
    pi2 = [c + (1.0 if i % 2 else -1.0) for i, c in enumerate(cma)]
    per_run = _runs("pi2-cma", cma) + _runs("pi2-kcca", kcca) + _runs("pi2-kcca-shuffled", shuffled) + _runs("pi2", pi2)
    comparisons = compare_with_baseline(per_run, ["pi2", "pi2-cma", "pi2-kcca", "pi2-kcca-shuffled"])
    assert [(c["method"], c["horizon"]) for c in comparisons] == [
        (m, h) for m in ("pi2", "pi2-kcca", "pi2-kcca-shuffled") for h in ("final", "early")]
    raw = [c["wilcoxon"]["p_value"] for c in comparisons]
    assert [c["holm_p"] for c in comparisons] == pytest.approx(holm(raw))
    kcca_final = comparisons[2]["wilcoxon"]
    assert kcca_final["p_value"] == pytest.approx(stats.wilcoxon(kcca, cma).pvalue)
    assert kcca_final["median_ratio"] == pytest.approx(0.5) and kcca_final["share_lower"] == 1.0
    assert comparisons[4]["wilcoxon"]["p_value"] == 1.0 and comparisons[4]["wilcoxon"]["share_equal"] == 1.0
    text = verdict(_methods(pi2=12.0, pi2_cma=11.5, pi2_kcca=5.75, pi2_kcca_shuffled=11.5), comparisons)
    assert text.startswith("PI²-KCCA reached the lowest median final cost (5.750;")
    assert "PI²-KCCA/PI²-CMA final cost: median per-seed ratio 0.500, lower in 8 and higher in 0 of 8 seeds" in text
    assert "PI²-KCCA shuffled/PI²-CMA final cost: median per-seed ratio 1.00, lower in 0 and higher in 0 of 8 seeds" in text
    assert verdict(_methods(pi2=1.0), []) == "PI² reached the lowest median final cost (1.000)."
