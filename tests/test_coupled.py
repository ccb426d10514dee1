"""pi2-coupled's covariance step against an explicit numpy computation on a small case
(the PI2-CMA weights of the rollouts, the PCM's mask, the eta blend and the evolution
path's rank-one term, the eigenvalue clamp of the whole matrix), and the learner options
from Python and from a config."""
from __future__ import annotations

import numpy as np
import pytest

import pi2kcca
from pi2kcca import coupled, pi2

DOFS, K, ROLLOUTS, STEPS, REF = 3, 2, 5, 7, 1


def numpy_mask(cross: bool) -> np.ndarray:
    blocks = np.eye(DOFS)
    if cross:
        blocks[REF, :] = blocks[:, REF] = 1.0
    return np.kron(blocks, np.ones((K, K)))


def numpy_clamp(c: np.ndarray, relative: float, absolute: float, ceiling: float) -> np.ndarray:
    lam, v = np.linalg.eigh(0.5 * (c + c.T))
    floor = max(relative * max(lam.max(), 0.0), absolute)
    return (v * np.clip(lam, floor, max(ceiling, floor))) @ v.T


@pytest.fixture
def small_case():
    rng = np.random.default_rng(11)
    probabilities = rng.uniform(0.1, 1.0, size=(STEPS, ROLLOUTS))
    probabilities /= probabilities.sum(axis=1, keepdims=True)
    # Stacked noise of each rollout [eps_0; eps_1; eps_2]: joint 2 follows joint 0, so the
    # estimate has a strong (0, 2) block that the mask must remove.
    eps = rng.normal(size=(ROLLOUTS, DOFS * K)) * [1.0, 2.0, 0.5, 0.5, 3.0, 1.0]
    eps[:, 4:] = 2.0 * eps[:, :2] + 0.1 * eps[:, 4:]
    old = np.diag(rng.uniform(1.0, 4.0, size=DOFS * K))
    return probabilities, eps, old


def test_weights_are_the_time_averaged_probabilities(small_case):
    probabilities, _, _ = small_case
    remaining = STEPS - np.arange(STEPS)  # N - i
    expected = (remaining[:, None] * probabilities).sum(axis=0) / remaining.sum()
    np.testing.assert_allclose(pi2.time_averaged_probabilities(probabilities), expected, rtol=1e-14)


@pytest.mark.parametrize("cross", [True, False])
@pytest.mark.parametrize("path_rate", [None, 0.2])
def test_covariance_step_matches_numpy(small_case, cross, path_rate):
    probabilities, eps, old = small_case
    eta, relative = 0.4, 0.25  # a floor that bites: the clamp is part of what is checked
    remaining = STEPS - np.arange(STEPS)
    weights = (remaining[:, None] * probabilities).sum(axis=0) / remaining.sum()
    estimate = sum(w * np.outer(e, e) for w, e in zip(weights, eps))
    np.testing.assert_allclose(pi2.weighted_covariance(eps, weights), estimate, rtol=1e-12)
    mask = numpy_mask(cross)
    np.testing.assert_array_equal(coupled.coupling_mask(DOFS, K, REF, cross), mask)
    path = np.linspace(-3.0, 2.0, DOFS * K)
    if path_rate is None:
        blended = (1 - eta) * old + eta * estimate
        got = coupled.covariance_step(old, estimate, mask, eta, min_relative_eigenvalue=relative)
    else:
        blended = (1 - eta - path_rate) * old + eta * estimate + path_rate * np.outer(path, path)
        got = coupled.covariance_step(old, estimate, mask, eta, min_relative_eigenvalue=relative,
                                      path_learning_rate=path_rate, path=path)
    expected = numpy_clamp(mask * blended, relative, 1e-10, 1e12)
    np.testing.assert_allclose(got, expected, rtol=1e-10, atol=1e-12 * np.abs(expected).max())
    lam = np.linalg.eigvalsh(got)
    assert lam.min() >= relative * lam.max() * (1 - 1e-9)
    # The clamp's eigenvalue floor really acted on this case, so it was tested too.
    assert np.linalg.eigvalsh(mask * blended).min() < relative * lam.max()


def test_covariance_step_rejects_bad_input(small_case):
    _, _, old = small_case
    with pytest.raises(pi2kcca.InvalidArgument, match="mask"):
        coupled.covariance_step(old, old, np.ones((2, 2)), 0.5)
    with pytest.raises(pi2kcca.InvalidArgument, match="learning_rate"):
        coupled.covariance_step(old, old, numpy_mask(True), 0.9, path_learning_rate=0.2, path=np.zeros(6))


def test_coupled_learners_run_and_block_matches_cma_without_relative_floor(scara_experiment):
    _, dmp, task = scara_experiment
    cma = {"min_relative_eigenvalue": 0.0}
    a = pi2kcca.Learner(dmp, task, method="pi2-cma", updates=6, sigma=20.0, cma=cma).run(seed=3)
    b = pi2kcca.Learner(dmp, task, method="pi2-block", updates=6, sigma=20.0, cma=cma).run(seed=3)
    np.testing.assert_allclose(b.weights, a.weights, rtol=1e-9, atol=1e-9 * np.abs(a.weights).max())
    c = pi2kcca.Learner(dmp, task, method="pi2-coupled", updates=6, sigma=20.0, coupling={"reference_joint": 1},
                        cma={"evolution_path": {"enabled": True, "learning_rate": 0.1, "decay": 0.5}}).run(seed=3)
    assert c.method == "pi2-coupled" and c.cost[-1] < c.cost[0]


@pytest.mark.parametrize("kwargs, message", [
    ({"method": "pi2-cma", "coupling": {"reference_joint": 0}}, "coupling options are for method pi2-coupled"),
    ({"method": "pi2-coupled", "coupling": {"reference_joint": 4}}, "coupling.reference_joint must be in"),
    ({"method": "pi2-coupled", "coupling": {"joint": 0}}, "coupling has an unknown key 'joint'"),
    ({"cma": {"evolution_path": {"enabled": True, "decay": 1.0}}}, "cma.evolution_path.decay must be in"),
    ({"cma": {"evolution_path": {"rate": 0.1}}}, "cma.evolution_path has an unknown key 'rate'"),
])
def test_bad_learner_options_name_the_key(scara_experiment, kwargs, message):
    _, dmp, task = scara_experiment
    with pytest.raises(pi2kcca.InvalidArgument, match=message):
        pi2kcca.Learner(dmp, task, **kwargs)


def test_guidance_plugin_from_a_config_equals_pi2_kcca(tmp_path):
    """pi2-cma with learner.guidance kcca is pi2-kcca, run for run (same seed)."""
    from conftest import CONFIGS
    from pi2kcca.config import load_config
    from pi2kcca.experiment import build

    base = load_config(CONFIGS / "scara_via_one.yaml")
    data = base.model_dump()
    data["learner"].update(updates=15, kcca={**data["learner"]["kcca"], "trate_max": 0.05, "trate_min": 0.05})
    named = build(type(base).model_validate({**data, "learner": {**data["learner"], "methods": ["pi2-kcca"]}}))
    plugin = build(type(base).model_validate(
        {**data, "learner": {**data["learner"], "methods": ["pi2-cma"], "guidance": "kcca"}}))
    a, b = named.learner("pi2-kcca").run(seed=1), plugin.learner("pi2-cma").run(seed=1)
    assert "guided" in a.mode or "record" in a.mode
    np.testing.assert_array_equal(a.cost, b.cost)
    np.testing.assert_array_equal(a.weights, b.weights)
    assert a.mode == b.mode


def test_covariance_step_matches_numpy_at_the_ur5_size():
    """6 joints × 10 basis functions, as pi2-coupled on the UR5, eight updates in a row:
    each masked blend is indefinite, so the floor moves some eigenvalues; the step's own
    60 × 60 eigensolver must agree with numpy's to rounding."""
    dofs, k, rollouts = 6, 10, 10
    rng = np.random.default_rng(23)
    blocks = np.eye(dofs)
    blocks[0, :] = blocks[:, 0] = 1.0
    mask = np.kron(blocks, np.ones((k, k)))
    np.testing.assert_array_equal(coupled.coupling_mask(dofs, k, 0, True), mask)
    old = np.diag(rng.uniform(50.0, 200.0, size=dofs * k))
    for _ in range(8):
        eps = 10.0 * rng.normal(size=(rollouts, dofs * k))
        weights = rng.dirichlet(np.ones(rollouts))
        estimate = (eps.T * weights) @ eps
        got = coupled.covariance_step(old, estimate, mask, 0.5)
        expected = numpy_clamp(mask * (0.5 * old + 0.5 * estimate), 1e-3, 1e-10, 1e12)
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12 * np.abs(expected).max())
        lam = np.linalg.eigvalsh(mask * (0.5 * old + 0.5 * estimate))
        assert lam.min() < 0.0  # the floor moved eigenvalues
        old = got
