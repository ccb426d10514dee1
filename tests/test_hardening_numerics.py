"""Numerical results leave the core finite, or the call raises a typed error naming the
argument that caused it (regression cases of silent NaN)."""
from __future__ import annotations

import numpy as np
import pytest

import pi2kcca

DEMO = pi2kcca.minimum_jerk([0, 0], [1, 2], 0.5, 0.001)


def test_fit_with_a_tiny_dt_names_dt():
    with pytest.raises(pi2kcca.InvalidArgument, match="the fitted weights overflow: dt = 1e-300 is too small"):
        pi2kcca.Dmp.fit(DEMO, 1e-300)


def test_a_stiff_dmp_is_refused_before_rolling_out_nan():
    dmp = pi2kcca.Dmp.fit(DEMO, 0.001, options=pi2kcca.DmpOptions(alpha_z=1e6))
    with pytest.raises(pi2kcca.InvalidArgument, match="dt = 0.001 is too large for alpha_z = 1e\\+06"):
        dmp.rollout(0.001)


@pytest.mark.parametrize("alpha_z, dt, stable", [
    # x = dt/tau·alpha_z with beta_z = alpha_z/4: stable iff x·(2 + x/4) < 4, x < 1.657.
    (25.0, 0.001, True), (800.0, 0.001, True), (850.0, 0.001, False), (25.0, 0.03, True), (25.0, 0.034, False),
])
def test_the_stability_bound_matches_the_growth_of_the_rollout(alpha_z, dt, stable):
    # Independent check: iterate the step's 2 × 2 matrix on (z, y − g) and see whether it grows.
    tau, h = 0.5, dt / 0.5
    a, b = alpha_z, alpha_z / 4
    step = np.array([[1 - h * a, -h * a * b], [h * (1 - h * a), 1 - h * h * a * b]])
    assert (np.max(np.abs(np.linalg.eigvals(step))) < 1) == stable
    dmp = pi2kcca.Dmp([0.0], [1.0], tau, pi2kcca.DmpOptions(alpha_z=alpha_z))
    if stable:
        assert np.all(np.isfinite(dmp.rollout(dt)["position"]))
    else:
        with pytest.raises(pi2kcca.InvalidArgument, match="the integration diverges"):
            dmp.rollout(dt)


def test_a_rollout_that_overflows_is_a_numerical_error():
    dmp = pi2kcca.Dmp([0.0], [1e300], 0.5)
    with pytest.raises(pi2kcca.NumericalError, match="the rollout overflowed"):
        dmp.rollout_batch(np.full((1, 1, 10), 1e300), 0.001)


@pytest.mark.parametrize("solver", ["fast", "generalized_eigen"])
def test_kernel_widths_out_of_range_are_refused_by_both_solvers(solver):
    x = np.linspace(0, 1, 20)
    for width in (1e-300, 1e300):
        with pytest.raises(pi2kcca.InvalidArgument, match="width_x .* must be within \\[1e-150, 1e\\+150\\]"):
            pi2kcca.Kcca(width_x=width, solver=solver)


def test_the_smallest_width_gives_the_same_correlation_with_both_solvers():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(20, 1))
    y = x ** 2 + 0.1 * rng.normal(size=(20, 1))
    rho = [pi2kcca.Kcca(width_x=1e-150, width_y=1e-150, solver=s).fit(x, y).correlations for s in
           ("fast", "generalized_eigen")]
    assert np.all(np.isfinite(rho)) and rho[0] == pytest.approx(rho[1], abs=1e-9)


def test_samples_too_large_for_the_median_width_are_refused():
    with pytest.raises(pi2kcca.InvalidArgument, match="kernel width"):
        pi2kcca.Kcca().fit(np.linspace(0, 1e200, 20), np.linspace(0, 1, 20))
