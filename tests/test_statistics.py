"""The paired statistics of the report (and of sweeps): Wilcoxon signed-rank with its
paired effect sizes, Holm's correction and the seeded percentile bootstrap, against
scipy and against small cases worked out by hand."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from pi2kcca.statistics import COST_BOUNDS, RATE_BOUNDS, bootstrap_interval, holm, wilcoxon_signed_rank


def test_wilcoxon_matches_scipy_and_effect_sizes_by_hand():
    a = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0])
    b = np.array([2.0, 2.5, 2.0, 5.0, 5.0, 9.0, 8.0, 16.0])
    test = wilcoxon_signed_rank(a, b)
    reference = stats.wilcoxon(a, b, zero_method="wilcox", alternative="two-sided")
    assert test.p_value == pytest.approx(reference.pvalue)
    assert test.statistic == pytest.approx(reference.statistic)
    assert (test.n_pairs, test.n_nonzero) == (8, 7)  # the pair (5, 5) is a zero difference
    # ratios 0.5, 0.8, 1.5, 0.8, 1, 2/3, 0.875, 0.5: sorted middle pair 0.8, 0.8
    assert test.median_ratio == pytest.approx(0.8)
    assert test.share_lower == 6 / 8 and test.share_equal == 1 / 8
    assert test.ratio_ci_low <= test.median_ratio <= test.ratio_ci_high


def test_wilcoxon_of_identical_samples_is_p_one():
    test = wilcoxon_signed_rank([3.0, 4.0, 5.0], [3.0, 4.0, 5.0])
    assert test.p_value == 1.0 and test.median_ratio == 1.0 and test.share_lower == 0.0
    assert test.share_equal == 1.0


def test_wilcoxon_rejects_unpaired_input():
    with pytest.raises(ValueError):
        wilcoxon_signed_rank([1.0, 2.0], [1.0])
    with pytest.raises(ValueError):
        wilcoxon_signed_rank([1.0, 2.0], [1.0, 0.0])


def test_holm_by_hand():
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1: 0.02, 0.03, 0.06, 0.04 → running max
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert holm([0.5, 0.9]) == [1.0, 1.0]  # capped at 1
    assert holm([0.2]) == [0.2]
    with pytest.raises(ValueError):
        holm([0.1, 1.5])


def test_bootstrap_two_point_sample_by_hand():
    # The mean of two draws from {0, 1} is 0, ½, 1 with probabilities ¼, ½, ¼: the 2.5 %
    # and 97.5 % quantiles are 0 and 1.
    assert bootstrap_interval([0.0, 1.0]) == (0.0, 1.0)


def test_bootstrap_agrees_with_scipy_percentile_bootstrap():
    x = np.random.default_rng(3).lognormal(size=30)
    ours = bootstrap_interval(x, np.median)
    theirs = stats.bootstrap((x,), np.median, n_resamples=10_000, method="percentile",
                             random_state=np.random.default_rng(4)).confidence_interval
    spread = x.max() - x.min()
    assert ours == pytest.approx((theirs.low, theirs.high), abs=0.05 * spread)


def test_bootstrap_is_seeded():
    x = np.random.default_rng(5).normal(size=20)
    assert bootstrap_interval(x) == bootstrap_interval(x)
    assert bootstrap_interval(x, seed=1) != bootstrap_interval(x, seed=2)


def test_bootstrap_bounds_hold():
    rates = np.array([0.999, 1.0, 1.0, 0.998, 1.0])
    inflated = lambda a, axis: 1.01 * np.mean(a, axis=axis)  # noqa: E731  (may leave the range)
    low, high = bootstrap_interval(rates, inflated, bounds=RATE_BOUNDS)
    assert low <= high <= 1.0
    costs = np.array([0.0, 1e-3, 0.0, 2e-3])
    shifted = lambda a, axis: np.mean(a, axis=axis) - 1e-3  # noqa: E731
    assert bootstrap_interval(costs, shifted, bounds=COST_BOUNDS)[0] >= 0.0
    assert 0.0 <= bootstrap_interval(costs, bounds=COST_BOUNDS)[0]
