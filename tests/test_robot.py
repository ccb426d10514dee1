"""Robot through Python and the robot CLI command, each property against an independent
numpy computation (closed-form SCARA, DH product for the UR5, finite differences); the
batch calls row by row against the single calls, and their out= arrays."""
import subprocess
import sys
import threading

import numpy as np
import pytest

import pi2kcca
from pi2kcca import cli

RNG = np.random.default_rng(7)


@pytest.fixture(scope="module")
def scara():
    return pi2kcca.Robot.from_urdf(pi2kcca.robot_path("scara"))


@pytest.fixture(scope="module")
def ur5():
    return pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"))


def scara_tool_point(q):
    l1 = l2 = 0.10
    return np.array([l1 * np.cos(q[0]) + l2 * np.cos(q[0] + q[1]),
                     l1 * np.sin(q[0]) + l2 * np.sin(q[0] + q[1]), -q[3]])


def ur5_dh_frame(q):
    d = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823]
    a = [0, -0.425, -0.39225, 0, 0, 0]
    alpha = [np.pi / 2, 0, 0, np.pi / 2, -np.pi / 2, 0]
    frame = np.eye(4)
    for theta, d_i, a_i, al in zip(q, d, a, alpha):
        ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(al), np.sin(al)
        frame = frame @ np.array([[ct, -st * ca, st * sa, a_i * ct],
                                  [st, ct * ca, -ct * sa, a_i * st],
                                  [0, sa, ca, d_i],
                                  [0, 0, 0, 1]])
    return frame


def random_joints(robot, count):
    limits = robot.limits
    return RNG.uniform(limits.lower, limits.upper, size=(count, robot.n_joints))


# --- SCARA ---------------------------------------------------------------------------

def test_scara_paper_points(scara):
    np.testing.assert_allclose(scara.fk([0, 0, 0, 0]), [0.20, 0, 0], atol=1e-15)
    np.testing.assert_allclose(scara.fk([0.7068, 1.1796, 0, 0]), [0.045, 0.160, 0], atol=1e-4)
    np.testing.assert_allclose(scara.fk([0.4, 0.2, 0, 0]), [0.17464, 0.09541, 0], atol=5e-6)
    np.testing.assert_allclose(scara.fk([0.4, 0.8, 0, 0]), [0.12834, 0.13215, 0], atol=5e-6)


def test_scara_matches_closed_form_and_roll_and_lift(scara):
    joints = random_joints(scara, 100)
    expected = np.array([scara_tool_point(q) for q in joints])
    np.testing.assert_allclose(scara.fk_batch(joints), expected, atol=1e-14)
    rolled = joints.copy()
    rolled[:, 2] = RNG.uniform(-3, 3, size=len(joints))
    np.testing.assert_allclose(scara.fk_batch(rolled), scara.fk_batch(joints), atol=1e-15)
    lifted = joints.copy()
    lifted[:, 3] += 0.01
    lifted = lifted[lifted[:, 3] <= 0.10]
    lowered = scara.fk_batch(lifted) - scara.fk_batch(lifted - [0, 0, 0, 0.01])
    np.testing.assert_allclose(lowered, np.tile([0, 0, -0.01], (len(lifted), 1)), atol=1e-15)


def test_scara_ik_recovers_paper_start_joints(scara):
    # The paper's start joints (0.7068, 1.1796) put the tool at (0.045, 0.160, 0); the
    # elbow-up solution near them is unique, so IK seeded nearby must find them.
    q = scara.ik([0.045, 0.160, 0.0], [0.6, 1.0, 0.0, 0.0])
    np.testing.assert_allclose(q, [0.7068, 1.1796, 0.0, 0.0], atol=1e-4)


def test_scara_describes_joints(scara):
    assert scara.n_joints == 4
    assert scara.joint_names == ["q1", "q2", "q3", "q4"]
    assert scara.joint_types == ["revolute", "revolute", "revolute", "prismatic"]
    assert (scara.base_link, scara.tip_link) == ("base_link", "tool0")
    assert scara.limits.lower[3] == 0.0 and scara.limits.upper[3] == 0.10
    assert scara.within_limits([0, 0, 0, 0.05])
    assert not scara.within_limits([0, 0, 0, 0.2])


# --- UR5 -----------------------------------------------------------------------------

def test_ur5_fk_matches_dh_on_thousand_random_joint_vectors(ur5):
    joints = random_joints(ur5, 1000)
    dh = np.array([ur5_dh_frame(q) for q in joints])
    np.testing.assert_allclose(ur5.fk_batch(joints), dh[:, :3, 3], atol=1e-12)
    np.testing.assert_allclose(ur5.fk_frame_batch(joints), dh, atol=1e-12)
    np.testing.assert_allclose(ur5.fk(joints[0]), dh[0, :3, 3], atol=1e-12)
    np.testing.assert_allclose(ur5.fk_frame(joints[0]), dh[0], atol=1e-12)


def test_ur5_fk_at_zero_in_dh_base_frame(ur5):
    np.testing.assert_allclose(ur5.fk(np.zeros(6)), [-0.81725, -0.19145, -0.005491], atol=1e-12)


def test_ur5_jacobian_matches_central_differences(ur5):
    h = 1e-6
    for q in random_joints(ur5, 10):
        jacobian = ur5.jacobian(q)
        assert jacobian.shape == (6, 6)
        rotation = ur5.fk_frame(q)[:3, :3]
        for j in range(6):
            step = np.zeros(6)
            step[j] = h
            d_frame = (ur5_dh_frame(q + step) - ur5_dh_frame(q - step)) / (2 * h)
            omega_hat = d_frame[:3, :3] @ rotation.T
            np.testing.assert_allclose(jacobian[:3, j], d_frame[:3, 3], atol=1e-8)
            np.testing.assert_allclose(jacobian[3:, j], [omega_hat[2, 1], omega_hat[0, 2], omega_hat[1, 0]],
                                       atol=1e-8)


@pytest.mark.parametrize("point_mm", [(83.88, -175.09, 601.31),      # start
                                      (91.23, -630.98, -296.22),     # terminal
                                      (-325.92, -552.71, 231.54)])   # via
def test_ur5_ik_round_trips_paper_points(ur5, point_mm):
    target = np.array(point_mm) / 1000.0
    q = ur5.ik(target, np.zeros(6))
    assert ur5.within_limits(q)
    np.testing.assert_allclose(ur5_dh_frame(q)[:3, 3], target, atol=1e-6)


def test_ur5_ik_round_trips_random_reachable_points_and_poses(ur5):
    for q_true, seed in zip(random_joints(ur5, 20), random_joints(ur5, 20)):
        target = ur5_dh_frame(q_true)
        q = ur5.ik(target[:3, 3], seed)
        np.testing.assert_allclose(ur5_dh_frame(q)[:3, 3], target[:3, 3], atol=1e-6)
        q = ur5.ik_pose(target, q_true + RNG.uniform(-0.3, 0.3, 6))
        assert ur5.within_limits(q)
        np.testing.assert_allclose(ur5_dh_frame(q), target, atol=1e-6)


def test_ur5_unreachable_point_raises_ik_error(ur5):
    with pytest.raises(pi2kcca.IkError):
        ur5.ik([2.0, 0.0, 0.0], np.zeros(6), pi2kcca.IkOptions(random_restarts=5))


def test_concurrent_batches_give_single_threaded_results(ur5):
    joints = random_joints(ur5, 2000)
    expected = ur5.fk_batch(joints)
    results = [None] * 4

    def work(i):
        results[i] = ur5.fk_batch(joints)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for result in results:
        np.testing.assert_array_equal(result, expected)


# --- bad input -----------------------------------------------------------------------

def _robot_xml(joint_type):
    return (f"<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='{joint_type}'>"
            "<parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint></robot>")


@pytest.mark.parametrize("make, needle", [
    (lambda: pi2kcca.Robot.from_urdf("/nonexistent/robot.urdf"), "cannot open"),
    (lambda: pi2kcca.Robot.from_urdf_string("<robot name='r'><link"), "not a valid URDF"),
    (lambda: pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"), base="nope"), "unknown base link"),
    (lambda: pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"), tip="nope"), "unknown tip link"),
    (lambda: pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5"), base="tool0", tip="base_link"),
     "not below base"),
    (lambda: pi2kcca.Robot.from_urdf_string(_robot_xml("floating")), "floating"),
    (lambda: pi2kcca.Robot.from_urdf_string(_robot_xml("planar")), "planar"),
])
def test_bad_urdf_raises_urdf_error(make, needle):
    with pytest.raises(pi2kcca.UrdfError, match=needle):
        make()


def test_bad_arrays_raise_invalid_argument(ur5):
    with pytest.raises(pi2kcca.InvalidArgument, match="expected"):
        ur5.fk(np.zeros(5))
    with pytest.raises(pi2kcca.InvalidArgument, match="NaN"):
        ur5.fk([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(pi2kcca.InvalidArgument):
        ur5.fk_batch(np.zeros((3, 4)))
    with pytest.raises(pi2kcca.InvalidArgument):
        pi2kcca.robot_path("no_such_robot")


@pytest.mark.parametrize("name", ["fk", "fk_frame", "jacobian"])
def test_per_call_methods_take_q_by_position_or_keyword_and_nothing_else(ur5, name):
    # These three bypass pybind11's dispatcher (fast_method.hpp): its argument checks are
    # theirs to make, and the module's own exceptions must still come out.
    import inspect
    method, q = getattr(ur5, name), RNG.uniform(-1, 1, 6)
    assert list(inspect.signature(method).parameters) == ["q"]
    assert np.array_equal(method(q), method(q=q))
    assert np.array_equal(method(list(q)), method(q))
    for bad_call in (lambda: method(), lambda: method(q, q), lambda: method(joints=q), lambda: method(q, q=q)):
        with pytest.raises(TypeError, match=name):
            bad_call()
    with pytest.raises(pi2kcca.InvalidArgument, match="q has shape"):
        method(np.zeros(5))
    with pytest.raises(pi2kcca.InvalidArgument, match="q contains NaN"):
        method(q=[0, 0, np.inf, 0, 0, 0])
    with pytest.raises(TypeError):
        getattr(pi2kcca.Robot, name)(3, q)  # not a Robot


def test_robot_path_accepts_pathlib(ur5):
    assert pi2kcca.Robot.from_urdf(pi2kcca.robot_path("ur5")).joint_names == ur5.joint_names
    assert set(pi2kcca.packaged_robots()) >= {"scara", "ur5"}


# --- CLI -----------------------------------------------------------------------------

def test_cli_prints_chain_and_tool_pose(capsys):
    assert cli.main(["robot", str(pi2kcca.robot_path("scara")), "--joints", "0.4,0.2,0,0"]) == 0
    out = capsys.readouterr().out
    assert "chain base_link -> tool0: 4 joints" in out
    assert "prismatic" in out
    expected = scara_tool_point([0.4, 0.2, 0, 0])
    assert "tool point (m): " + " ".join(f"{v:.6f}" for v in expected) in out


def test_cli_accepts_packaged_name_and_defaults_to_zero_joints(capsys):
    assert cli.main(["robot", "ur5"]) == 0
    assert "tool point (m): -0.817250 -0.191450 -0.005491" in capsys.readouterr().out


@pytest.mark.parametrize("argv", [
    ["robot", "/nonexistent/robot.urdf"],
    ["robot", "ur5", "--joints", "0,0,0"],
    ["robot", "ur5", "--joints", "0,zero,0,0,0,0"],
    ["robot", "ur5", "--tip", "nowhere"],
])
def test_cli_bad_input_exits_2_with_one_line(capsys, argv):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("pi2kcca-cli: error: ") and err.count("\n") == 1


def test_cli_bad_urdf_file_exits_2_as_a_process(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='r'><link name='a'>")
    done = subprocess.run([sys.executable, "-m", "pi2kcca.cli", "robot", str(bad)],
                          capture_output=True, text=True)
    assert done.returncode == 2
    assert str(bad) in done.stderr and "Traceback" not in done.stderr


# --- batch calls and out= ----------------------------------------------------------

def scara_jacobian(q):
    """d(tool point)/dq of (l1 c1 + l2 c12, l1 s1 + l2 s12, -q4), and the angular rows:
    q1, q2 and the roll q3 turn about +z, the lift q4 does not turn."""
    s1, c1 = np.sin(q[0]), np.cos(q[0])
    s12, c12 = np.sin(q[0] + q[1]), np.cos(q[0] + q[1])
    l1 = l2 = 0.10
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12, 0, 0],
                     [l1 * c1 + l2 * c12, l2 * c12, 0, 0],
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
