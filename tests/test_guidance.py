"""PI2-KCCA through Python: options, the recorded History fields, determinism, equality
with PI2-CMA when guidance never triggers."""
import numpy as np
import pytest

import pi2kcca


# One threshold for both (no dead band): on this fixture the paper's 0.4/0.2 never form a
# PCM (PI2-CMA's Trate exceeds 0.4 at most once per run); see cpp/tests/test_guidance.cpp.
BAND = dict(trate_max=0.1, trate_min=0.1)


@pytest.fixture(scope="module")
def scara(scara_experiment):
    _, dmp, task = scara_experiment
    return dmp, task


def run(scara, seed, updates=100, **kcca):
    dmp, task = scara
    return pi2kcca.Learner(dmp, task, method="pi2-kcca", sigma=20.0, updates=updates,
                           kcca=kcca or None).run(seed)


def test_history_records_modes_pcm_and_correlations(scara):
    h = run(scara, 0, **BAND)
    assert h.method == "pi2-kcca"
    assert len(h.mode) == 100 and set(h.mode) <= {"random", "record", "guided"}
    assert "record" in h.mode
    assert h.pcm.shape == (100, 4, 4)
    assert h.correlations.shape == (100, 4)
    assert np.isnan(h.correlations[:, 0]).all()  # the reference joint
    first = h.mode.index("record")
    assert np.isnan(h.pcm[:first]).all()  # no PCM before the first record
    fitted = [u for u in range(100) if not np.isnan(h.pcm[u, 0, 0])]
    for u in fitted:
        m = h.pcm[u]
        np.testing.assert_array_equal(np.isnan(m), np.isnan(m.T))
        np.testing.assert_array_equal(m[~np.isnan(m)], m.T[~np.isnan(m)])
        assert ((np.diag(m) >= 0) & (np.diag(m) < 1)).all()
        assert ((m[0, 1:] >= 0) & (m[0, 1:] < 1)).all()
        assert np.isnan(m[1:, 1:][~np.eye(3, dtype=bool)]).all()
    for u, mode in enumerate(h.mode):
        if mode == "record":
            assert h.trate[u] > BAND["trate_max"]
        if mode == "guided":
            assert h.trate[u - 1] < BAND["trate_min"] and u - 1 >= first


def test_same_seed_same_history(scara):
    a, b = run(scara, 1, updates=40, **BAND), run(scara, 1, updates=40, **BAND)
    np.testing.assert_array_equal(a.cost, b.cost)
    np.testing.assert_array_equal(a.pcm, b.pcm)
    np.testing.assert_array_equal(a.correlations, b.correlations)
    assert a.mode == b.mode and a.log == b.log


def test_without_guidance_equals_pi2_cma(scara):
    dmp, task = scara
    h = run(scara, 2, updates=50, trate_max=0.1, trate_min=-np.inf)
    cma = pi2kcca.Learner(dmp, task, method="pi2-cma", sigma=20.0, updates=50).run(2)
    assert "record" in h.mode and "guided" not in h.mode
    np.testing.assert_array_equal(h.cost, cma.cost)
    np.testing.assert_array_equal(h.weights, cma.weights)


def test_other_methods_have_no_pcm(scara):
    dmp, task = scara
    h = pi2kcca.Learner(dmp, task, method="pi2-cma", sigma=20.0, updates=3).run(0)
    assert h.pcm.shape == (0, 4, 4) and h.mode == ["random"] * 3


@pytest.mark.parametrize(
    "kwargs",
    [dict(kcca=dict(trate_maximum=0.4)), dict(kcca=dict(trate_min=0.5, trate_max=0.4)),
     dict(kcca=dict(n_max=3)), dict(kcca=dict(reference_joint=4)), dict(kcca=dict(kappa=0.0)),
     dict(kcca=dict(significance=0.0)), dict(kcca=dict(joint_width=-1.0)),
     dict(kcca=dict(recorded_steps=0)), dict(kcca=dict(diagnostic_permutations=-1)),
     dict(method="pi2-cma", kcca=dict(trate_max=0.4))],
)
def test_bad_kcca_options_raise(scara, kwargs):
    dmp, task = scara
    kwargs.setdefault("method", "pi2-kcca")
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.Learner(dmp, task, **kwargs)


def test_per_step_guided_methods_store_the_dependence_diagnostic(scara):
    dmp, task = scara
    band = dict(trate_max=0.01, trate_min=0.01)  # per-step Trate stays near 0.01 here
    for method in ("pi2-kcca", "pi2-kcca-shuffled"):
        h = pi2kcca.Learner(dmp, task, method=method, sigma=20.0, updates=30, noise="per_step",
                            kcca=band).run(0)
        assert h.method == method and "record" in h.mode
        d = h.dependence
        n = len(d["update"])
        assert n > 0 and d["permuted"].shape == (n, 10) and d["heldout"].shape == (n,)
        assert set(d["joint"].tolist()) <= {1, 2, 3}
        assert all(h.mode[u - 1] == "record" for u in d["update"])
        assert ((np.abs(d["permuted"]) <= 1) & (np.abs(d["heldout"][:, None]) <= 1)).all()
    cma = pi2kcca.Learner(dmp, task, method="pi2-cma", sigma=20.0, updates=2).run(0)
    assert len(cma.dependence["update"]) == 0
