"""Learners through Python: determinism, threads, the via-point task, bad input."""
import threading

import numpy as np
import pytest

import pi2kcca
from conftest import DT, VIA


@pytest.fixture(scope="module")
def scara(scara_experiment):
    return scara_experiment


def test_pi2_cma_passes_the_via_point_closer_than_the_demo(scara):
    robot, dmp, task = scara
    h = pi2kcca.Learner(dmp, task, method="pi2-cma", sigma=20.0, updates=60).run(seed=2)
    demo_error = np.linalg.norm(robot.fk(dmp.rollout(DT)["position"][300]) - VIA)
    learned_error = np.linalg.norm(robot.fk(h.final["position"][300]) - VIA)
    assert learned_error < 0.5 * demo_error
    assert h.cost[-1] < 0.2 * h.cost[0]
    assert h.weights.shape == (61, 4, 10)
    assert h.term_names == ["acceleration", "via", "goal", "control", "limits"]
    np.testing.assert_allclose(h.cost_terms.sum(axis=1), h.cost, rtol=1e-12)
    # the recorded final trajectory is the noise-free rollout of the final weights
    dmp_final = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk([0, 0, 0, 0], [0.7068, 1.1796, 0, 0], 0.5, DT), DT)
    dmp_final.weights = h.weights[-1]
    np.testing.assert_array_equal(dmp_final.rollout(DT)["position"], h.final["position"])


def test_same_seed_same_history_in_threads(scara):
    _, dmp, task = scara
    learner = pi2kcca.Learner(dmp, task, method="pi2-cma", sigma=20.0, updates=10, reuse=2)
    reference = learner.run(5).cost
    results = [None] * 4

    def work(i):
        results[i] = learner.run(5).cost

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, reference)
    assert not np.array_equal(learner.run(6).cost, reference)


@pytest.mark.parametrize(
    "kwargs",
    [dict(method="pi4"), dict(rollouts=1), dict(sigma=[1.0, 2.0]), dict(noise="sometimes"),
     dict(cma=dict(learning_rat=0.5)), dict(covariance="grow"), dict(decay=1.5), dict(h=-1.0)],
)
def test_bad_learner_options_raise(scara, kwargs):
    _, dmp, task = scara
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.Learner(dmp, task, **kwargs)


def test_bad_task_input_raises(scara):
    robot, _, _ = scara
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.Task([pi2kcca.ViaPoint(0.3, VIA)])  # Cartesian without a robot
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.Task([pi2kcca.ViaPoint(0.3, [1.0, 2.0])], robot)  # Cartesian target not 3-D
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.Task([pi2kcca.ViaPoint(-1.0, VIA)], robot)
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.ViaPoint(0.3, VIA, space="polar")


@pytest.mark.parametrize("time", [3e6, 1e300])
def test_via_time_far_beyond_the_movement_is_rejected(scara, time):
    _, dmp, _ = scara
    task = pi2kcca.Task([pi2kcca.ViaPoint(time, [0.0] * 4, "joint")])
    with pytest.raises(pi2kcca.InvalidArgument, match="after the end of the movement"):
        pi2kcca.Learner(dmp, task, updates=1).run(0)


def test_short_grid_leaves_inactive_basis_functions_alone(scara):
    """n_steps covering only part of the movement: basis functions never active on the grid
    get no update instead of 0/0."""
    _, dmp, task_full = scara
    task = pi2kcca.Task([pi2kcca.ViaPoint(0.1, [0.1, 0.1, 0.0, 0.0], "joint", 1e4)])
    h = pi2kcca.Learner(dmp, task, method="pi2", updates=3, n_steps=200, sigma=20.0).run(0)
    assert np.isfinite(h.weights).all()
    np.testing.assert_array_equal(h.weights[-1][:, -1], h.weights[0][:, -1])


@pytest.mark.parametrize(
    "kwargs, message",
    [(dict(cma={"learning_rate": "x"}), "cma.learning_rate"), (dict(cma=[1]), "cma must be a dict"),
     (dict(updates=20_000_000), "updates"), (dict(n_steps=-5), "n_steps")],
)
def test_option_errors_name_the_option(scara, kwargs, message):
    _, dmp, task = scara
    with pytest.raises(pi2kcca.InvalidArgument, match=message):
        pi2kcca.Learner(dmp, task, **kwargs).run(0)


def test_numpy_scalar_sigma_applies_to_every_dof(scara):
    _, dmp, task = scara
    h = pi2kcca.Learner(dmp, task, sigma=np.float64(3.0), updates=0).run(0)
    np.testing.assert_allclose(h.exploration[0], 3.0)
