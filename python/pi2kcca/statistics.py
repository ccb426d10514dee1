"""Statistics across seeds for the report (and for sweeps): summaries with seeded
percentile-bootstrap confidence intervals, cost reduction rates, learning-curve bands,
the paired Wilcoxon signed-rank test with its paired effect sizes, Holm's correction for
several comparisons, and the Mann–Whitney test as a secondary, unpaired check.

Every function takes plain numbers or numpy arrays and returns plain Python floats, so
the results can go straight into ``summary.json``. Every random number comes from a
seeded generator: the same inputs give the same intervals.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
RESAMPLES = 10_000
BOOTSTRAP_SEED = 0
Bounds = tuple[float, float]
UNBOUNDED: Bounds = (-np.inf, np.inf)


@dataclass(frozen=True)
class Summary:
    """Location and spread of one quantity across runs. ``ci_low``/``ci_high`` bound the
    mean (percentile bootstrap, ``CONFIDENCE`` level, within the quantity's bounds); NaN
    when fewer than two runs."""

    n: int
    mean: float
    median: float
    std: float
    ci_low: float
    ci_high: float
    q25: float
    q75: float
    min: float
    max: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def summarize(values: np.ndarray | list[float], bounds: Bounds = UNBOUNDED) -> Summary:
    """Summary of a sample (std with ddof=1, the sample standard deviation); ``bounds``
    is the range the quantity can take (e.g. (0, inf) for costs)."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("summarize needs at least one value")
    low, high = bootstrap_interval(x, bounds=bounds) if x.size > 1 else (float("nan"), float("nan"))
    q25, median, q75 = np.percentile(x, [25, 50, 75])
    std = float(np.std(x, ddof=1)) if x.size > 1 else float("nan")
    return Summary(int(x.size), float(np.mean(x)), float(median), std, low, high,
                   float(q25), float(q75), float(np.min(x)), float(np.max(x)))


def bootstrap_interval(values: np.ndarray | list[float], statistic: Any = np.mean,
                       resamples: int = RESAMPLES, confidence: float = CONFIDENCE,
                       seed: int = BOOTSTRAP_SEED, bounds: Bounds = UNBOUNDED) -> tuple[float, float]:
    """Percentile bootstrap interval of ``statistic`` (a numpy reduction taking ``axis``):
    ``resamples`` resamples with replacement drawn by ``numpy.random.default_rng(seed)``,
    the (1 − confidence)/2 and (1 + confidence)/2 quantiles of the resampled statistic,
    clipped to ``bounds``. A statistic that stays within the sample's range (mean,
    median) keeps the interval within it anyway; the clip guards any other."""
    x = np.asarray(values, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise ValueError("bootstrap_interval needs a non-empty 1-D sample")
    if resamples < 1:
        raise ValueError(f"resamples must be >= 1, got {resamples}")
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    rng = np.random.default_rng(seed)
    draws = statistic(x[rng.integers(0, x.size, size=(resamples, x.size))], axis=1)
    low, high = np.quantile(draws, [(1 - confidence) / 2, (1 + confidence) / 2])
    return float(np.clip(low, *bounds)), float(np.clip(high, *bounds))


def reduction_rates(initial: np.ndarray, final: np.ndarray) -> np.ndarray:
    """Per run 1 − J_final/J_0 (paper Table 4 in fractions, not percent); at most 1 for
    non-negative costs, negative when the cost rose."""
    return 1.0 - np.asarray(final, dtype=float) / np.asarray(initial, dtype=float)


# The range of a reduction rate and of a cost, for bootstrap_interval and summarize.
RATE_BOUNDS: Bounds = (-np.inf, 1.0)
COST_BOUNDS: Bounds = (0.0, np.inf)


@dataclass(frozen=True)
class PairedTest:
    """Two-sided Wilcoxon signed-rank test of paired samples a and b (one pair per seed)
    and its paired effect sizes.

    ``statistic`` is scipy's (the smaller of the signed-rank sums); zero differences are
    dropped (``zero_method="wilcox"``), so ``n_nonzero`` pairs enter the test, and
    p = 1 when none differ. ``median_ratio`` is the median over pairs of a/b (below 1: a
    tends to be lower) with its bootstrap interval; ``share_lower`` the fraction of pairs
    with a < b and ``share_equal`` those with a = b."""

    statistic: float
    p_value: float
    n_pairs: int
    n_nonzero: int
    median_ratio: float
    ratio_ci_low: float
    ratio_ci_high: float
    share_lower: float
    share_equal: float

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def wilcoxon_signed_rank(a: np.ndarray | list[float], b: np.ndarray | list[float]) -> PairedTest:
    """Wilcoxon signed-rank test (scipy, two-sided) of a against b, paired by position,
    with the median per-pair ratio a/b (b > 0) and the share of pairs where a is lower."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.shape != y.shape or x.ndim != 1 or x.size == 0:
        raise ValueError("wilcoxon_signed_rank needs two non-empty samples of equal length")
    if (y <= 0).any():
        raise ValueError("the ratio a/b needs b > 0")
    nonzero = int(np.count_nonzero(x != y))
    if nonzero == 0:
        statistic, p_value = 0.0, 1.0
    else:
        result = stats.wilcoxon(x, y, zero_method="wilcox", alternative="two-sided")
        statistic, p_value = float(result.statistic), float(result.pvalue)
    ratios = x / y
    low, high = bootstrap_interval(ratios, np.median, bounds=COST_BOUNDS)
    return PairedTest(statistic, p_value, int(x.size), nonzero, float(np.median(ratios)), low, high,
                      float(np.mean(x < y)), float(np.mean(x == y)))


def holm(p_values: np.ndarray | list[float]) -> list[float]:
    """Holm's step-down adjusted p-values (family-wise error control): the i-th smallest
    p times (m − i + 1), made non-decreasing in that order and capped at 1; returned in
    the input's order."""
    p = np.asarray(p_values, dtype=float)
    if p.ndim != 1 or ((p < 0) | (p > 1) | np.isnan(p)).any():
        raise ValueError("holm needs p-values in [0, 1]")
    order = np.argsort(p, kind="stable")
    scaled = p[order] * (p.size - np.arange(p.size))
    adjusted = np.minimum(np.maximum.accumulate(scaled), 1.0)
    out = np.empty_like(p)
    out[order] = adjusted
    return [float(v) for v in out]


@dataclass(frozen=True)
class RankTest:
    """Two-sided Mann–Whitney U test of samples a and b.

    ``u`` is the U statistic of a (pairs with a > b, ties counted ½); ``rank_biserial`` =
    2u/(n_a n_b) − 1 lies in [−1, 1], positive when a tends to be larger than b, negative
    when smaller."""

    u: float
    p_value: float
    rank_biserial: float
    n_a: int
    n_b: int

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def mann_whitney(a: np.ndarray | list[float], b: np.ndarray | list[float]) -> RankTest:
    """Mann–Whitney U test (scipy, two-sided, its default method) with the rank-biserial
    correlation as effect size."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    result = stats.mannwhitneyu(x, y, alternative="two-sided")
    u = float(result.statistic)
    return RankTest(u, float(result.pvalue), 2.0 * u / (x.size * y.size) - 1.0, int(x.size), int(y.size))


@dataclass(frozen=True)
class Band:
    """Median and interquartile band of curves (runs × points), per point."""

    median: np.ndarray
    q25: np.ndarray
    q75: np.ndarray


def curve_band(curves: np.ndarray) -> Band:
    """Median and interquartile range across runs (axis 0) at each point."""
    q25, median, q75 = np.percentile(np.asarray(curves, dtype=float), [25, 50, 75], axis=0)
    return Band(median, q25, q75)
