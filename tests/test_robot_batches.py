"""Robot batch calls (fk_batch, fk_frame_batch, jacobian_batch): each row is the single
call's result, the SCARA's Jacobian (prismatic lift included) is its closed-form
derivative, and `out=` fills the caller's array or refuses it with one line naming it."""
import numpy as np
import pytest

import pi2kcca

RNG = np.random.default_rng(13)
L1 = L2 = 0.10


@pytest.fixture(scope="module")
def scara():
    return pi2kcca.Robot.from_urdf(pi2kcca.robot_path("scara"))


@pytest.fixture(scope="module")
def ur5():
    return pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))


def random_joints(robot, count):
    return RNG.uniform(robot.limits.lower, robot.limits.upper, size=(count, robot.n_joints))


def scara_jacobian(q):
    """d(tool point)/dq of (l1 c1 + l2 c12, l1 s1 + l2 s12, -q4), and the angular rows:
    q1, q2 and the roll q3 turn about +z, the lift q4 does not turn."""
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s12, c12 = np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
    return np.array([[-L1 * s1 - L2 * s12, -L2 * s12, 0, 0],
                     [L1 * c1 + L2 * c12, L2 * c12, 0, 0],
                     [0, 0, 0, -1],
                     [0, 0, 0, 0],
                     [0, 0, 0, 0],
                     [1, 1, 1, 0]])


@pytest.mark.parametrize("name", ["ur5", "scara"])
def test_batch_rows_are_the_single_calls(name, request):
    robot = request.getfixturevalue(name)
    joints = random_joints(robot, 25)
    np.testing.assert_array_equal(robot.fk_batch(joints), [robot.fk(q) for q in joints])
    np.testing.assert_array_equal(robot.fk_frame_batch(joints), [robot.fk_frame(q) for q in joints])
    np.testing.assert_array_equal(robot.jacobian_batch(joints), [robot.jacobian(q) for q in joints])
    # A strided, Fortran-ordered or integer input is converted, with the same results.
    wide = np.zeros((25, 2 * robot.n_joints))
    wide[:, ::2] = joints
    np.testing.assert_array_equal(robot.jacobian_batch(wide[:, ::2]), robot.jacobian_batch(joints))
    np.testing.assert_array_equal(robot.fk_batch(np.asfortranarray(joints)), robot.fk_batch(joints))
    assert robot.jacobian_batch(np.zeros((0, robot.n_joints))).shape == (0, 6, robot.n_joints)


def test_scara_jacobian_is_the_closed_form_derivative(scara):
    joints = random_joints(scara, 50)
    expected = np.array([scara_jacobian(q) for q in joints])
    np.testing.assert_allclose(scara.jacobian_batch(joints), expected, atol=1e-15)


def test_out_is_filled_and_returned(ur5):
    joints = random_joints(ur5, 10)
    for call, shape in ((ur5.fk_batch, (10, 3)), (ur5.fk_frame_batch, (10, 4, 4)),
                        (ur5.jacobian_batch, (10, 6, 6))):
        out = np.full(shape, np.nan)
        assert call(joints, out=out) is out
        np.testing.assert_array_equal(out, call(joints))


def one_line_error(call, needle):
    with pytest.raises(pi2kcca.InvalidArgument, match=needle) as error:
        call()
    assert "\n" not in str(error.value)


@pytest.mark.parametrize("out, needle", [
    (np.zeros((4, 6, 6), dtype=np.float32), "out has dtype float32, expected float64"),
    (np.zeros((4, 6, 6), dtype=">f8"), "out has dtype >f8, expected float64"),
    (np.zeros((4, 6, 6), order="F"), "out is not C-contiguous"),
    (np.zeros((4, 6, 12))[:, :, ::2], "out is not C-contiguous"),
    (np.zeros((4, 6, 5)), r"out has shape \(4, 6, 5\), expected \(4, 6, 6\)"),
    (np.zeros((5, 6, 6)), r"out has shape \(5, 6, 6\), expected \(4, 6, 6\)"),
    (np.zeros((4, 36)), r"out has shape \(4, 36\), expected \(4, 6, 6\)"),
    ([[0.0] * 6] * 24, "out must be a numpy array, got list"),
])
def test_bad_out_is_a_one_line_invalid_argument(ur5, out, needle):
    one_line_error(lambda: ur5.jacobian_batch(np.zeros((4, 6)), out=out), needle)


def test_read_only_or_overlapping_out_is_refused(ur5):
    out = np.zeros((4, 3))
    out.flags.writeable = False
    one_line_error(lambda: ur5.fk_batch(np.zeros((4, 6)), out=out), "out is read-only")
    buffer = np.zeros((2, 6, 6))
    joints = buffer.reshape(-1)[:12].reshape(2, 6)  # the same memory, read while written
    one_line_error(lambda: ur5.jacobian_batch(joints, out=buffer), "out shares memory with joints")
    np.testing.assert_array_equal(buffer, 0.0)


def test_out_is_keyword_only(ur5):
    with pytest.raises(TypeError):
        ur5.fk_batch(np.zeros((2, 6)), np.zeros((2, 3)))
