"""Property cases over the Python API's inputs (run by test_hypothesis_api.py, each in a
subprocess so that a crash fails a test instead of killing pytest). The promise under
test: every call returns finite numbers or raises one of the documented exception types
(pi2kcca.Error and its subclasses, InvalidArgument among them)."""
from __future__ import annotations

import os

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import pi2kcca

# Generated cases per property in CI (PI2KCCA_HYPOTHESIS_EXAMPLES overrides, e.g. for a
# longer local search); derandomized, so CI runs the same cases every time.
EXAMPLES = int(os.environ.get("PI2KCCA_HYPOTHESIS_EXAMPLES", "100"))
# No "explain" phase: it traces every line executed, which multiplies the run time.
SETTINGS = settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None,
                    suppress_health_check=list(HealthCheck),
                    phases=[Phase.explicit, Phase.generate, Phase.shrink])

# pi2kcca.Error (IkError, NumericalError) and InvalidArgument (UrdfError), a ValueError.
DOCUMENTED = (pi2kcca.Error, pi2kcca.InvalidArgument)

# Floats from ordinary to hostile: NaN, ±inf, subnormal, ±1e308.
numbers = st.one_of(
    st.floats(-10, 10),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 5e-324, 1e300, -1e308, 1e-9, 1e9]),
)
dtypes = st.sampled_from([np.float64, np.float32, np.int64, np.uint8, np.bool_, np.complex128, ">f8", "U8"])


@st.composite
def arrays(draw, max_dims=3, max_side=8):
    """Arrays of any dtype, shape and memory layout (C, Fortran, strided, byte-swapped)."""
    dtype = np.dtype(draw(dtypes))
    shape = draw(hnp.array_shapes(min_dims=0, max_dims=max_dims, min_side=0, max_side=max_side))
    if dtype.kind == "U":
        values = draw(hnp.arrays(np.float64, shape, elements=numbers))
        return values.astype(dtype)
    with np.errstate(all="ignore"):
        values = draw(hnp.arrays(np.float64, shape, elements=numbers)).astype(dtype)
    layout = draw(st.sampled_from(["c", "fortran", "strided", "list"]))
    if layout == "fortran":
        return np.asfortranarray(values)
    if layout == "strided" and values.ndim >= 1:
        return np.repeat(values, 2, axis=-1)[..., ::2]
    if layout == "list":
        return values.tolist()
    return values


def finite(*values) -> None:
    for value in values:
        if isinstance(value, dict):
            finite(*value.values())
        else:
            assert np.all(np.isfinite(np.asarray(value, dtype=float))), value


def promise(call) -> None:
    """A finite result or a documented exception; anything else fails the property."""
    try:
        result = call()
    except DOCUMENTED:
        return
    finite(result)


SCARA = pi2kcca.Robot.from_urdf(pi2kcca.robot_path("scara"))
UR5 = pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))


@SETTINGS
@given(demo=arrays(max_dims=2, max_side=40), dt=numbers, n_basis=st.integers(-1, 50),
       alpha_z=numbers, phase_end=numbers)
def dmp_fit_and_rollout(demo, dt, n_basis, alpha_z, phase_end):
    def fit_and_roll():
        options = pi2kcca.DmpOptions(n_basis=n_basis, alpha_z=alpha_z, phase_end=phase_end)
        dmp = pi2kcca.Dmp.fit(demo, dt, options=options)
        finite(dmp.weights, dmp.start, dmp.goal, dmp.tau)
        return dmp.rollout(dt)

    promise(fit_and_roll)


DMP = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk([0, 0], [1, 2], 0.5, 0.01), 0.01)


@SETTINGS
@given(weights=arrays(max_dims=4), dt=numbers, n_steps=st.one_of(st.none(), st.integers(-5, 300)))
def dmp_rollout_batch(weights, dt, n_steps):
    promise(lambda: DMP.rollout_batch(weights, dt, n_steps=n_steps))


@SETTINGS
@given(q=arrays(max_dims=2, max_side=7), robot=st.sampled_from([SCARA, UR5]),
       call=st.sampled_from(["fk", "fk_frame", "jacobian", "fk_batch", "fk_frame_batch", "within_limits"]))
def robot_kinematics(q, robot, call):
    promise(lambda: getattr(robot, call)(q))


@SETTINGS
@given(position=arrays(max_dims=1, max_side=4), seed=arrays(max_dims=1, max_side=7),
       tolerance=numbers, restarts=st.integers(-2, 2), iterations=st.integers(-2, 50))
def robot_ik(position, seed, tolerance, restarts, iterations):
    options = pi2kcca.IkOptions(position_tolerance=tolerance, max_iterations=iterations, random_restarts=restarts)
    promise(lambda: SCARA.ik(position, seed, options))


@SETTINGS
@given(x=arrays(max_dims=2, max_side=25), y=arrays(max_dims=2, max_side=25), kappa=numbers,
       width=st.one_of(st.none(), numbers), components=st.integers(-1, 4),
       solver=st.sampled_from(["fast", "generalized_eigen"]))
def kcca_fit(x, y, kappa, width, components, solver):
    def fit():
        model = pi2kcca.Kcca(kappa=kappa, width_x=width, width_y=width, n_components=components,
                             solver=solver).fit(x, y)
        assert np.all(np.abs(model.correlations) <= 1 + 1e-9), model.correlations
        return model.correlations, model.alpha, model.beta, model.transform(x, y)

    promise(fit)


@SETTINGS
@given(costs=arrays(max_dims=2, max_side=12), h=numbers)
def pi2_probabilities(costs, h):
    def probabilities():
        s = pi2kcca._core.pi2.cost_to_go(costs)
        p = pi2kcca._core.pi2.path_probabilities(s, h)
        assert np.allclose(p.sum(axis=1), 1.0), p
        return s, p

    promise(probabilities)


@SETTINGS
@given(method=st.sampled_from(["pi2", "pi2-cma", "pi2bb", "pi2-kcca"]), rollouts=st.integers(1, 6),
       sigma=st.one_of(numbers, arrays(max_dims=1, max_side=3)), h=numbers,
       noise=st.sampled_from(["per_rollout", "per_step"]), target=arrays(max_dims=1, max_side=3),
       weight=numbers, via_time=numbers, seed=st.integers(0, 2**64 - 1))
def learner_run(method, rollouts, sigma, h, noise, target, weight, via_time, seed):
    def run():
        task = pi2kcca.Task([pi2kcca.ViaPoint(via_time, target, "joint", weight)], acceleration_weight=1.0)
        learner = pi2kcca.Learner(DMP, task, method=method, rollouts=rollouts, updates=3, dt=0.01,
                                  sigma=sigma, h=h, noise=noise)
        history = learner.run(seed)
        return history.cost, history.weights, history.final

    promise(run)


PROPERTIES = [dmp_fit_and_rollout, dmp_rollout_batch, robot_kinematics, robot_ik, kcca_fit,
              pi2_probabilities, learner_run]
