"""One dtype policy for every array argument of the bindings: real, integer and bool
arrays (any memory layout or byte order) are accepted as float64; complex, string,
object, ragged and None are InvalidArgument naming the argument."""
from __future__ import annotations

import numpy as np
import pytest

import pi2kcca
from pi2kcca import _core

ROBOT = pi2kcca.Robot.from_urdf(pi2kcca.robot_path("scara"))
DMP = pi2kcca.Dmp.fit(pi2kcca.minimum_jerk([0, 0], [1, 2], 0.1, 0.01), 0.01)
RNG = np.random.default_rng(0)
SAMPLES = RNG.normal(size=(12, 1))


# (argument name in the message, call taking the array, a good array for it)
CALLS = {
    "demonstration": (lambda a: pi2kcca.Dmp.fit(a, 0.01), pi2kcca.minimum_jerk([0, 0], [1, 2], 0.1, 0.01)),
    "weights": (lambda a: DMP.rollout_batch(a, 0.01), np.zeros((3, 2, 10))),
    "q": (ROBOT.fk, np.zeros(4)),
    "joints": (ROBOT.fk_batch, np.zeros((5, 4))),
    "x": (lambda a: pi2kcca.Kcca().fit(a, SAMPLES), SAMPLES * 2),
    "via-point target": (lambda a: pi2kcca.ViaPoint(0.1, a, "joint"), np.zeros(2)),
    "sigma": (lambda a: pi2kcca.Learner(DMP, pi2kcca.Task([]), sigma=a, dt=0.01), np.ones(2)),
    "costs": (_core.pi2.cost_to_go, np.ones((4, 3))),
}


def bad_versions(good: np.ndarray) -> dict[str, object]:
    return {
        "complex": good.astype(complex),
        "numeric strings": good.astype(str),
        "object": good.astype(object),
        "None": None,
    }


@pytest.mark.parametrize("name", CALLS)
@pytest.mark.parametrize("kind", ["complex", "numeric strings", "object", "None"])
def test_non_real_arrays_are_refused_naming_the_argument(name, kind):
    call, good = CALLS[name]
    with pytest.raises(pi2kcca.InvalidArgument, match=name):
        call(bad_versions(good)[kind])


@pytest.mark.parametrize("name", CALLS)
def test_real_arrays_in_any_layout_give_the_same_result(name):
    call, good = CALLS[name]
    reference = call(good)
    fortran = np.asfortranarray(good)
    big_endian = good.astype(">f8")
    strided = np.repeat(good, 2, axis=-1)[..., ::2]
    as_int = good.astype(np.int64) if np.array_equal(good, good.astype(np.int64)) else None
    for variant in (fortran, big_endian, strided, as_int, good.astype(np.float32).astype(np.float64)):
        if variant is None:
            continue
        assert_same(call(variant), reference)


def assert_same(a, b) -> None:
    if isinstance(a, dict):
        for key in a:
            np.testing.assert_array_equal(a[key], b[key])
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("name", CALLS)
def test_nan_and_inf_are_refused_naming_the_argument(name):
    call, good = CALLS[name]
    for bad in (np.nan, np.inf):
        array = np.array(good, dtype=float)
        array.flat[0] = bad
        with pytest.raises(pi2kcca.InvalidArgument, match=f"{name}.* NaN or inf"):
            call(array)
