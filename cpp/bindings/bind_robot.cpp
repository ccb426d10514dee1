// Robot, JointLimits and IkOptions for Python: numpy in and out, the GIL released
// in batch and IK calls.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "fast_method.hpp"
#include "pi2kcca/robot.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {
namespace {

// Accepts str and os.PathLike.
std::string as_path(const py::object& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

// The core's view of a checked vector argument's buffer.
Eigen::Map<const Eigen::VectorXd> values_of(const RealArray& a) { return {a.data(), a.shape(0)}; }

// A batch call: joints (steps, n) checked and read in place, the result written into `out`
// (the caller's array, checked, or a new one) of shape (steps, *result_shape), with the GIL
// released while the core computes.
template <typename Compute>
py::array_t<double> batch_into(const Robot& robot, const py::handle& joints, const py::handle& out,
                               const Shape& result_shape, Compute&& compute) {
  const RealArray q = checked_matrix(joints, "joints", -1, robot.n_joints());
  const py::ssize_t steps = q.shape(0);
  py::array_t<double> result = out_or_new(out, "out", result_shape.batch_of(steps), q, "joints");
  // (steps, ..., width) C-ordered is a (size / width) × width row-major matrix: the core's
  // stacked results.
  const py::ssize_t width = result_shape.back();
  const RowsView rows = rows_view(q.data(), steps, robot.n_joints());
  MutableRowsView results = rows_view(result.mutable_data(), result.size() / width, width);
  {
    py::gil_scoped_release release;
    compute(rows, results);
  }
  return result;
}

// IK takes milliseconds and touches no Python object: let other threads run meanwhile.
template <typename Target>
py::array_t<double> ik_without_gil(
    const Robot& robot,
    Eigen::VectorXd (Robot::*solve)(const Target&, const Eigen::VectorXd&, const IkOptions&) const,
    const Target& target, const py::object& seed, const IkOptions& options) {
  const Eigen::VectorXd start = to_vector(seed, "seed", robot.n_joints());
  Eigen::VectorXd q;
  {
    py::gil_scoped_release release;
    q = (robot.*solve)(target, start, options);
  }
  return from_vector(q);
}

void bind_ik_options(py::module_& m) {
  py::class_<IkOptions>(m, "IkOptions",
                        "Options of inverse kinematics (KDL Levenberg-Marquardt with random "
                        "restarts within the joint limits).")
      .def(py::init([](double position_tolerance, double orientation_tolerance, int max_iterations,
                       int random_restarts, std::uint64_t restart_seed) {
             return IkOptions{position_tolerance, orientation_tolerance, max_iterations,
                              random_restarts, restart_seed};
           }),
           py::arg("position_tolerance") = IkOptions{}.position_tolerance,
           py::arg("orientation_tolerance") = IkOptions{}.orientation_tolerance,
           py::arg("max_iterations") = IkOptions{}.max_iterations,
           py::arg("random_restarts") = IkOptions{}.random_restarts,
           py::arg("restart_seed") = IkOptions{}.restart_seed)
      .def_readwrite("position_tolerance", &IkOptions::position_tolerance,
                     "Largest accepted tool point distance (m).")
      .def_readwrite("orientation_tolerance", &IkOptions::orientation_tolerance,
                     "Largest accepted rotation angle (rad), full-pose IK only.")
      .def_readwrite("max_iterations", &IkOptions::max_iterations, "Iterations of one LMA solve.")
      .def_readwrite("random_restarts", &IkOptions::random_restarts,
                     "Further solves from random joint vectors after a failed one from the seed.")
      .def_readwrite("restart_seed", &IkOptions::restart_seed,
                     "Seed of the restart draws, so a call is deterministic.");
}

// The per-call kinematics (fast_method.hpp: no pybind11 dispatch, their work is that short).
py::object tool_point(const Robot& r, py::handle q) {
  const Eigen::Vector3d p = r.fk_position(values_of(checked_vector(q, "q", r.n_joints())));
  py::array_t<double> out = new_array({3});
  std::copy_n(p.data(), 3, out.mutable_data());
  return std::move(out);
}

py::object tip_frame(const Robot& r, py::handle q) {
  const Eigen::Matrix4d frame = r.fk_frame(values_of(checked_vector(q, "q", r.n_joints())));
  py::array_t<double> out = new_array({4, 4});
  rows_view(out.mutable_data(), 4, 4) = frame;
  return std::move(out);
}

py::object geometric_jacobian(const Robot& r, py::handle q) {
  const RealArray values = checked_vector(q, "q", r.n_joints());
  py::array_t<double> out = new_array({6, r.n_joints()});
  r.jacobian(values_of(values), rows_view(out.mutable_data(), 6, r.n_joints()));
  return std::move(out);
}

}  // namespace

void bind_robot(py::module_& m) {
  py::class_<JointLimits>(m, "JointLimits",
                          "Per joint, in chain order: lower, upper (rad or m; +-inf for "
                          "continuous joints) and velocity (rad/s or m/s).")
      .def_property_readonly("lower", [](const JointLimits& l) { return from_vector(l.lower); })
      .def_property_readonly("upper", [](const JointLimits& l) { return from_vector(l.upper); })
      .def_property_readonly("velocity", [](const JointLimits& l) { return from_vector(l.velocity); });

  bind_ik_options(m);

  using Path = std::optional<std::string>;
  py::class_<Robot> robot(m, "Robot",
                    "The kinematic chain from a base link to a tip link of a URDF model (FK and "
                    "Jacobian in one pass over the chain, IK by KDL). "
                    "Positions and frames are in the base link's frame; the tool point is the "
                    "tip frame's origin. Immutable; safe to share between threads.");
  robot
      .def_static(
          "from_urdf",
          [](const py::object& path, const Path& base, const Path& tip) {
            return Robot::from_urdf_file(as_path(path), base.value_or(""), tip.value_or(""));
          },
          py::arg("path"), py::arg("base") = py::none(), py::arg("tip") = py::none(),
          "Reads a URDF file. base defaults to the root link; tip to the single leaf below "
          "base reached through a moving joint. Raises UrdfError.")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const Path& base, const Path& tip) {
            return Robot::from_urdf_string(xml, base.value_or(""), tip.value_or(""));
          },
          py::arg("xml"), py::arg("base") = py::none(), py::arg("tip") = py::none(),
          "Same as from_urdf for URDF text.")
      .def_property_readonly("n_joints", &Robot::n_joints)
      .def_property_readonly("base_link", &Robot::base_link)
      .def_property_readonly("tip_link", &Robot::tip_link)
      .def_property_readonly("joint_names", &Robot::joint_names)
      .def_property_readonly(
          "joint_types",
          [](const Robot& robot) {
            std::vector<std::string> names;
            for (JointType type : robot.joint_types()) names.push_back(to_string(type));
            return names;
          },
          "'revolute', 'continuous' or 'prismatic' per joint.")
      .def_property_readonly("limits", &Robot::limits, py::return_value_policy::reference_internal)
      .def(
          "within_limits",
          [](const Robot& r, const py::object& q, double tolerance) {
            return r.within_limits(to_vector(q, "q", r.n_joints()), tolerance);
          },
          py::arg("q"), py::arg("tolerance") = 0.0,
          "True when every joint lies within its limits (widened by tolerance).")
      .def(
          "fk_batch",
          [](const Robot& r, const py::handle& joints, const py::handle& out) {
            return batch_into(r, joints, out, {3}, [&r](const RowsView& q, MutableRowsView p) { r.fk_positions(q, p); });
          },
          py::arg("joints"), py::kw_only(), py::arg("out") = py::none(),
          "Tool points (steps, 3) for joints (steps, n). out: an array to write them into\n"
          "(float64, C-contiguous, writeable, shape (steps, 3)), which is returned.")
      .def(
          "fk_frame_batch",
          [](const Robot& r, const py::handle& joints, const py::handle& out) {
            return batch_into(r, joints, out, {4, 4}, [&r](const RowsView& q, MutableRowsView f) { r.fk_frames(q, f); });
          },
          py::arg("joints"), py::kw_only(), py::arg("out") = py::none(),
          "Tip frames (steps, 4, 4) for joints (steps, n); out as for fk_batch, of shape\n"
          "(steps, 4, 4).")
      .def(
          "jacobian_batch",
          [](const Robot& r, const py::handle& joints, const py::handle& out) {
            return batch_into(r, joints, out, {6, r.n_joints()},
                              [&r](const RowsView& q, MutableRowsView j) { r.jacobians(q, j); });
          },
          py::arg("joints"), py::kw_only(), py::arg("out") = py::none(),
          "Jacobians (steps, 6, n) for joints (steps, n), each as jacobian gives it; out as\n"
          "for fk_batch, of shape (steps, 6, n).")
      .def(
          "ik",
          [](const Robot& r, const py::object& position, const py::object& seed, const IkOptions& options) {
            return ik_without_gil(r, &Robot::ik_position, Eigen::Vector3d(to_vector(position, "position", 3)),
                                  seed, options);
          },
          py::arg("position"), py::arg("seed"), py::arg("options") = IkOptions{},
          "Joint vector within limits whose tool point is position (3,), from seed (n,). "
          "Raises IkError when no solve reaches the tolerance.")
      .def(
          "ik_pose",
          [](const Robot& r, const py::object& pose, const py::object& seed, const IkOptions& options) {
            return ik_without_gil(r, &Robot::ik_pose, Eigen::Matrix4d(to_matrix(pose, "pose", 4, 4)), seed,
                                  options);
          },
          py::arg("pose"), py::arg("seed"), py::arg("options") = IkOptions{},
          "Joint vector within limits whose tip frame is pose (4, 4), from seed (n,).")
      .def("__repr__", [](const Robot& robot) {
        return "<pi2kcca.Robot " + robot.base_link() + " -> " + robot.tip_link() + ", " +
               std::to_string(robot.n_joints()) + " joints>";
      });
  def_fast_unary<Robot, tool_point>(robot, "fk", "q", "Tool point (3,) for joint vector q (n,).");
  def_fast_unary<Robot, tip_frame>(robot, "fk_frame", "q", "Tip frame (4, 4) for joint vector q (n,).");
  def_fast_unary<Robot, geometric_jacobian>(
      robot, "jacobian", "q",
      "Geometric Jacobian (6, n) at the tool point in the base frame: linear rows, then angular.");
}

}  // namespace pi2kcca::bindings
