"""Statistics across seeds for the report: summaries with confidence intervals, cost
reduction rates, learning-curve bands and a two-sample rank test with its effect size.

Every function takes plain numbers or numpy arrays and returns plain Python floats, so
the results can go straight into ``summary.json``.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

CONFIDENCE = 0.95


@dataclass(frozen=True)
class Summary:
    """Location and spread of one quantity across runs. ``ci_low``/``ci_high`` bound the
    mean (Student t, ``CONFIDENCE`` level); NaN when fewer than two runs."""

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


def summarize(values: np.ndarray | list[float]) -> Summary:
    """Summary of a sample (std with ddof=1, the sample standard deviation)."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        raise ValueError("summarize needs at least one value")
    low, high = mean_confidence_interval(x)
    q25, median, q75 = np.percentile(x, [25, 50, 75])
    std = float(np.std(x, ddof=1)) if x.size > 1 else float("nan")
    return Summary(int(x.size), float(np.mean(x)), float(median), std, low, high,
                   float(q25), float(q75), float(np.min(x)), float(np.max(x)))


def mean_confidence_interval(values: np.ndarray, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """Two-sided Student-t interval for the mean; (NaN, NaN) below two values, and the
    point itself when all values are equal."""
    x = np.asarray(values, dtype=float)
    if x.size < 2:
        return float("nan"), float("nan")
    mean = float(np.mean(x))
    half = stats.t.ppf(0.5 + confidence / 2, df=x.size - 1) * np.std(x, ddof=1) / np.sqrt(x.size)
    return mean - float(half), mean + float(half)


def reduction_rates(initial: np.ndarray, final: np.ndarray) -> np.ndarray:
    """Per run 1 − J_final/J_0 (paper Table 4 in fractions, not percent)."""
    return 1.0 - np.asarray(final, dtype=float) / np.asarray(initial, dtype=float)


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
