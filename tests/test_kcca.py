"""pi2kcca.Kcca against independent numpy/scipy computations (paper §3.2, eq. 14 with D_κ)."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from scipy.spatial.distance import cdist, pdist

import pi2kcca


def related(rng, n, p=1, q=1):
    x = rng.standard_normal((n, p))
    y = rng.standard_normal((n, q))
    y[:, 0] = x[:, 0] ** 2 + 0.3 * y[:, 0]
    return x, y


def square_link(rng, n):
    x = rng.uniform(-1.0, 1.0, n)
    return x, x**2 + 0.05 * rng.standard_normal(n)


def reference_kcca(x, y, kappa, m):
    """The regularised problem written out: R v = λ D_κ v, D_κ = blockdiag((K̃+nκI)²), by scipy."""
    x, y = np.atleast_2d(x.T).T, np.atleast_2d(y.T).T
    n = len(x)
    widths = np.median(pdist(x)), np.median(pdist(y))
    grams = [np.exp(-cdist(v, v, "sqeuclidean") / (2 * w * w)) for v, w in zip((x, y), widths)]
    h = np.eye(n) - np.ones((n, n)) / n
    kx, ky = (h @ g @ h for g in grams)
    ridge = n * kappa
    zero = np.zeros((n, n))
    r = np.block([[zero, kx @ ky], [ky @ kx, zero]])
    ax, ay = kx + ridge * np.eye(n), ky + ridge * np.eye(n)
    d = np.block([[ax @ ax, zero], [zero, ay @ ay]])
    values, vectors = scipy.linalg.eigh(r, d)
    top = np.argsort(values)[::-1][:m]
    alpha, beta = vectors[:n, top], vectors[n:, top]
    alpha /= np.linalg.norm(ax @ alpha, axis=0)
    beta /= np.linalg.norm(ay @ beta, axis=0)

    def transform(xt, yt):
        xt, yt = np.atleast_2d(xt.T).T, np.atleast_2d(yt.T).T
        out = []
        for new, train, w, g, coef in ((xt, x, widths[0], grams[0], alpha), (yt, y, widths[1], grams[1], beta)):
            kt = np.exp(-cdist(new, train, "sqeuclidean") / (2 * w * w))
            kt = kt - kt.mean(axis=1, keepdims=True) - g.mean(axis=0) + g.mean()
            out.append(kt @ coef)
        return out

    return values[top], widths, transform


def same_up_to_sign(a, b, tol):
    """Columns of a equal columns of b, each up to one sign shared by the stacked (u, v)."""
    for k in range(a.shape[1]):
        assert min(np.abs(a[:, k] - b[:, k]).max(), np.abs(a[:, k] + b[:, k]).max()) < tol, k


@pytest.mark.parametrize("n,p,q,kappa", [(15, 1, 1, 1e-2), (60, 2, 1, 1e-3), (100, 3, 3, 0.2)])
def test_fast_path_matches_generalized_eigen(n, p, q, kappa):
    rng = np.random.default_rng(n)
    x, y = related(rng, n, p, q)
    xt, yt = related(rng, 30, p, q)
    models = [pi2kcca.Kcca(kappa=kappa, n_components=3, solver=s).fit(x, y) for s in ("fast", "generalized_eigen")]
    np.testing.assert_allclose(models[0].correlations, models[1].correlations, atol=1e-9)
    stacked = [np.vstack(m.transform(np.vstack([x, xt]), np.vstack([y, yt]))) for m in models]
    same_up_to_sign(stacked[0], stacked[1], 1e-6)


@pytest.mark.parametrize("n,kappa", [(40, 1e-2), (120, 1e-3), (80, 0.5)])
def test_fast_path_matches_scipy_reference(n, kappa):
    rng = np.random.default_rng(1000 + n)
    x, y = related(rng, n, 2, 1)
    xt, yt = related(rng, 25, 2, 1)
    model = pi2kcca.Kcca(kappa=kappa, n_components=2).fit(x, y)
    rho, widths, transform = reference_kcca(x, y, kappa, 2)
    np.testing.assert_allclose(model.widths, widths, rtol=1e-12)
    assert model.ridge == pytest.approx(n * kappa)
    np.testing.assert_allclose(model.correlations, rho, atol=1e-9)
    same_up_to_sign(np.vstack(model.transform(xt, yt)), np.vstack(transform(xt, yt)), 1e-6)


def linear_cca_heldout(x, y, xt, yt):
    """First linear canonical pair by whitening (numpy), evaluated on test pairs."""
    x, y, xt, yt = (np.atleast_2d(a.T).T for a in (x, y, xt, yt))
    mx, my = x.mean(axis=0), y.mean(axis=0)
    cx, cy = np.cov(x, rowvar=False, ddof=1).reshape(x.shape[1], -1), np.cov(y, rowvar=False).reshape(y.shape[1], -1)
    cxy = (x - mx).T @ (y - my) / (len(x) - 1)
    wx, wy = (np.linalg.inv(np.linalg.cholesky(c)).T for c in (cx, cy))
    p, _, qt = np.linalg.svd(wx.T @ cxy @ wy)
    u, v = (xt - mx) @ wx @ p[:, 0], (yt - my) @ wy @ qt[0]
    return np.corrcoef(u, v)[0, 1]


def test_square_link_found_by_kcca_missed_by_linear_cca():
    rng = np.random.default_rng(7)
    x, y = square_link(rng, 200)
    xt, yt = square_link(rng, 2000)
    model = pi2kcca.Kcca().fit(x, y)
    assert model.heldout_correlation(xt, yt) > 0.9
    assert abs(linear_cca_heldout(x, y, xt, yt)) < 0.3
    assert model.loo_correlation() > 0.9


def test_independent_views_show_no_correlation():
    rng = np.random.default_rng(8)
    n_test = 3000
    model = pi2kcca.Kcca(n_components=2).fit(rng.standard_normal(200), rng.standard_normal(200))
    assert np.all(model.correlations < 1.0)
    # u depends on x_test only and v on y_test only: the true correlation is 0 and the
    # sample one has standard deviation ≈ 1/√n_test; 5 of those is a 6e-7 event.
    heldout = model.heldout_correlations(rng.standard_normal(n_test), rng.standard_normal(n_test))
    assert heldout.shape == (2,)
    assert np.all(np.abs(heldout) < 5 / np.sqrt(n_test))
    first = model.heldout_correlation(rng.standard_normal(n_test), rng.standard_normal(n_test))
    assert isinstance(first, float) and abs(first) < 5 / np.sqrt(n_test)


def test_loo_matches_explicit_refits():
    rng = np.random.default_rng(9)
    x, y = related(rng, 30, 1, 2)
    full = pi2kcca.Kcca(kappa=0.02, n_components=2).fit(x, y)
    wx, wy = full.widths
    fu, fv = full.transform(x, y)
    left_out = np.zeros((2, 30, 2))
    for i in range(30):
        keep = np.arange(30) != i
        refit = pi2kcca.Kcca(kappa=0.02, width_x=wx, width_y=wy, n_components=2).fit(x[keep], y[keep])
        ru, rv = refit.transform(x[keep], y[keep])
        sign = np.where((ru * fu[keep]).sum(axis=0) + (rv * fv[keep]).sum(axis=0) < 0, -1.0, 1.0)
        u, v = refit.transform(x[i : i + 1], y[i : i + 1])
        left_out[:, i] = sign * u[0], sign * v[0]
    expected = [np.corrcoef(left_out[0][:, k], left_out[1][:, k])[0, 1] for k in range(2)]
    np.testing.assert_allclose(full.loo_correlations(), expected, atol=1e-10)
    # The singular form is the first component as a plain number.
    assert isinstance(full.loo_correlation(), float)
    assert full.loo_correlation() == full.loo_correlations()[0]


def test_one_dimensional_arrays_are_columns():
    rng = np.random.default_rng(10)
    x, y = square_link(rng, 50)
    a = pi2kcca.Kcca().fit(x, y)
    b = pi2kcca.Kcca().fit(x[:, None], y[:, None])
    np.testing.assert_array_equal(a.correlations, b.correlations)
    assert a.alpha.shape == (50, 1) and a.beta.shape == (50, 1)


GOOD = np.random.default_rng(11).standard_normal((10, 2))


@pytest.mark.parametrize(
    "options",
    [dict(kappa=0.0), dict(kappa=-1.0), dict(kappa=float("nan")), dict(width_x=-1.0), dict(width_y=float("inf")),
     dict(n_components=0), dict(solver="svd")],
)
def test_bad_options_raise_invalid_argument(options):
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.Kcca(**options)


def test_kappa_message_explains_degeneracy():
    with pytest.raises(ValueError, match="correlation is 1 for any data"):
        pi2kcca.Kcca(kappa=0.0)


def with_nan():
    bad = GOOD.copy()
    bad[2, 1] = np.nan
    return bad


@pytest.mark.parametrize(
    "x,y,options",
    [
        (GOOD[:2], GOOD[:2], {}),  # n < 3
        (GOOD, GOOD[:9], {}),  # different n
        (with_nan(), GOOD, {}),
        (GOOD, np.where(with_nan() != with_nan(), np.inf, GOOD), {}),
        (GOOD, GOOD, dict(n_components=10)),  # m > n - 1
        (GOOD[None], GOOD, {}),  # 3-D
        (np.ones(10), GOOD, {}),  # median width 0
    ],
)
def test_bad_input_raises_invalid_argument(x, y, options):
    with pytest.raises(pi2kcca.InvalidArgument) as error:
        pi2kcca.Kcca(**options).fit(x, y)
    assert isinstance(error.value, ValueError)
    assert "\n" not in str(error.value)


def test_use_before_fit_and_wrong_test_columns():
    with pytest.raises(pi2kcca.Error):
        pi2kcca.Kcca().correlations
    model = pi2kcca.Kcca().fit(GOOD, GOOD[:, 0])
    with pytest.raises(pi2kcca.InvalidArgument):
        model.transform(GOOD[:, 0], GOOD[:, 0])
    with pytest.raises(pi2kcca.InvalidArgument):
        model.heldout_correlation(GOOD[:2], GOOD[:2, 0])


@pytest.mark.parametrize("solver", ["fast", "generalized_eigen"])
def test_constant_view_with_given_widths_has_zero_correlation(solver):
    """A constant view's centred kernel is zero: nothing correlates with it (and no crash)."""
    y = np.random.default_rng(0).uniform(size=(50, 1))
    model = pi2kcca.Kcca(width_x=1.0, width_y=1.0, solver=solver).fit(np.ones((50, 1)), y)
    np.testing.assert_allclose(model.correlations, 0.0, atol=1e-12)
