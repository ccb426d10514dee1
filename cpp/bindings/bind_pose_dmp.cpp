// Python bindings of the task-space DMPs (orientation, pose) and of the IK conversion
// to joints. Quaternions are (x, y, z, w) arrays; trajectories are steps × components.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "grid_cache.hpp"
#include "result_arrays.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/pose_dmp.hpp"
#include "pi2kcca/task_space.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

namespace {

Eigen::Quaterniond to_quaternion(const py::handle& obj, const std::string& name) {
  const Eigen::VectorXd q = to_vector(obj, name, 4);
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
}

py::array_t<double> from_quaternion(const Eigen::Quaterniond& q) { return from_vector(q.coeffs()); }

PhaseGrid grid_of(const PoseDmp& dmp, double dt, std::optional<int> n_steps) {
  return dmp.grid(dt, n_steps ? *n_steps : -1);
}

/// The weights of R rollouts, an R × 6 × K array (checked, finite, read in place).
RealArray checked_pose_weights(const py::handle& obj, const PoseDmp& dmp) {
  RealArray a = to_real_array(obj, "weights");
  if (a.ndim() != 3 || a.shape(1) != PoseDmp::n_dofs || a.shape(2) != dmp.n_basis())
    throw InvalidArgument("weights must be an array of shape (rollouts, 6, " + std::to_string(dmp.n_basis()) + ")");
  require_finite(a, "weights");
  return a;
}

/// A C-ordered R × 6 × K array is, in memory, the core's column-major K × (6R) matrix.
Eigen::Map<const Eigen::MatrixXd> pose_weight_batch_of(const RealArray& a) {
  return {a.data(), a.shape(2), a.shape(0) * PoseDmp::n_dofs};
}

/// The batch's six results in the order of pose_dict's keys, with their widths.
constexpr std::array<std::pair<const char*, int>, 6> pose_results{{{"position", 3},
                                                                    {"velocity", 3},
                                                                    {"acceleration", 3},
                                                                    {"quaternion", 4},
                                                                    {"angular_velocity", 3},
                                                                    {"angular_acceleration", 3}}};

std::array<const Eigen::MatrixXd*, 6> pose_parts(const PoseBatch& b) {
  return {&b.position.position,     &b.position.velocity,          &b.position.acceleration,
          &b.orientation.quaternion, &b.orientation.angular_velocity, &b.orientation.angular_acceleration};
}

py::dict pose_dict(const PhaseGrid& grid, const PoseBatch& b) {
  py::dict d;
  d["time"] = from_vector(grid.time);
  const auto parts = pose_parts(b);
  for (std::size_t i = 0; i < parts.size(); ++i) d[pose_results[i].first] = from_trajectory(*parts[i]);
  return d;
}

/// The core's scratch batch of this thread's last PoseDmp.rollout_batch: refilled in place,
/// so that a caller rolling out batch after batch into `out` allocates nothing.
PoseBatch& scratch_batch() {
  thread_local PoseBatch batch;
  return batch;
}

}  // namespace

void bind_pose_dmp(py::module_& m) {
  py::class_<PoseDmp>(m, "PoseDmp",
                      "Cartesian pose DMP of the tool: a 3-DOF position DMP and a unit-quaternion\n"
                      "orientation DMP (Ude et al. 2014) on one phase. Weights (6, n_basis): rows\n"
                      "0-2 position x, y, z, rows 3-5 the rotation-vector axes. Quaternions are\n"
                      "(x, y, z, w).")
      .def_static(
          "fit",
          [](const py::object& positions, const py::object& quaternions, double dt,
             std::optional<DmpOptions> options) {
            const Eigen::MatrixXd p = to_trajectory(positions, "positions", 3);
            const Eigen::MatrixXd q = to_trajectory(quaternions, "quaternions", 4);
            return PoseDmp::fit(p, q, dt, options.value_or(DmpOptions{}));
          },
          py::arg("positions"), py::arg("quaternions"), py::arg("dt"), py::arg("options") = py::none(),
          "Fits to a demonstrated pose trajectory: positions (steps, 3) and quaternions\n"
          "(steps, 4) every dt; quaternion signs are made continuous (q and -q are one\n"
          "orientation). Start, goal and tau come from the demonstration.")
      .def_property_readonly("n_basis", &PoseDmp::n_basis)
      .def_property("tau", &PoseDmp::tau, &PoseDmp::set_tau, "Duration tau in seconds; may be changed.")
      .def_property_readonly("start_position", [](const PoseDmp& d) { return from_vector(d.position().start()); })
      .def_property_readonly("goal_position", [](const PoseDmp& d) { return from_vector(d.position().goal()); })
      .def_property_readonly("start_quaternion", [](const PoseDmp& d) { return from_quaternion(d.orientation().start()); })
      .def_property_readonly("goal_quaternion", [](const PoseDmp& d) { return from_quaternion(d.orientation().goal()); })
      .def(
          "set_goal",
          [](PoseDmp& d, const py::object& position, const py::object& quaternion) {
            d.set_goal(to_vector(position, "position", 3), to_quaternion(quaternion, "quaternion"));
          },
          py::arg("position"), py::arg("quaternion"), "A new goal pose (position (3,), quaternion (4,)).")
      .def_property(
          "weights", [](const PoseDmp& d) { return from_matrix(d.weights()); },
          [](PoseDmp& d, const py::object& w) { d.set_weights(to_matrix(w, "weights", 6, d.n_basis())); },
          "Weights (6, n_basis).")
      .def(
          "rollout",
          [](const PoseDmp& d, double dt, std::optional<int> n_steps) {
            const PhaseGrid grid = grid_of(d, dt, n_steps);
            PoseBatch b;
            {
              py::gil_scoped_release release;
              b = d.rollout(grid);
            }
            return pose_dict(grid, b);
          },
          py::arg("dt"), py::arg("n_steps") = py::none(),
          "Integrates the pose DMP. Returns a dict: time (steps,), position, velocity,\n"
          "acceleration (steps, 3), quaternion (steps, 4), angular_velocity and\n"
          "angular_acceleration (steps, 3; rad/s, rad/s^2 in the base frame).")
      .def(
          "rollout_batch",
          [](const PoseDmp& d, const py::handle& weights, double dt, std::optional<int> n_steps,
             const py::handle& out) {
            const RealArray w = checked_pose_weights(weights, d);
            const PhaseGrid& grid = cached_grid(d.position(), dt, n_steps ? *n_steps : d.position().default_steps(dt));
            const py::ssize_t rollouts = w.shape(0), steps = grid.n_steps();
            const auto shape = [&](int width) { return Shape{rollouts, steps, width}; };
            ResultArrays results(out,
                                 {{pose_results[0].first, shape(pose_results[0].second)},
                                  {pose_results[1].first, shape(pose_results[1].second)},
                                  {pose_results[2].first, shape(pose_results[2].second)},
                                  {pose_results[3].first, shape(pose_results[3].second)},
                                  {pose_results[4].first, shape(pose_results[4].second)},
                                  {pose_results[5].first, shape(pose_results[5].second)}},
                                 w, "weights", "rollout_batch");
            std::array<double*, pose_results.size()> data{};
            for (std::size_t i = 0; i < data.size(); ++i) data[i] = results.data(i);
            {
              py::gil_scoped_release release;
              PoseBatch& b = scratch_batch();
              d.rollout_batch(grid, pose_weight_batch_of(w), b);
              const auto parts = pose_parts(b);
              for (std::size_t i = 0; i < parts.size(); ++i) write_batch(*parts[i], pose_results[i].second, data[i]);
            }
            py::dict result = results.dict();
            result["time"] = from_vector(grid.time);
            return result;
          },
          py::arg("weights"), py::arg("dt"), py::arg("n_steps") = py::none(), py::kw_only(),
          py::arg("out") = py::none(),
          "Rolls out R weight sets (rollouts, 6, n_basis) in one call; the same keys as\n"
          "rollout with arrays of shape (rollouts, steps, ...). out: a dict whose six arrays\n"
          "(float64, C-contiguous, writeable, of exactly those shapes) are written into\n"
          "instead of new ones, such as an earlier call's result; it is returned, with time set.");

  m.def(
      "joints_along_poses",
      [](const Robot& robot, const py::object& positions, const py::object& quaternions, double dt,
         const py::object& seed, std::optional<IkOptions> options) {
        const Eigen::MatrixXd p = to_trajectory(positions, "positions", 3);
        const Eigen::MatrixXd q = to_trajectory(quaternions, "quaternions", 4);
        const Eigen::VectorXd s = to_vector(seed, "seed", robot.n_joints());
        TrajectoryBatch t;
        {
          py::gil_scoped_release release;
          t = joints_along_poses(robot, p, q, dt, s, options.value_or(IkOptions{}));
        }
        py::dict d;
        d["position"] = from_trajectory(t.position);
        d["velocity"] = from_trajectory(t.velocity);
        d["acceleration"] = from_trajectory(t.acceleration);
        return d;
      },
      py::arg("robot"), py::arg("positions"), py::arg("quaternions"), py::arg("dt"), py::arg("seed"),
      py::arg("ik_options") = py::none(),
      "Joint trajectory whose tool frame follows the poses (positions (steps, 3),\n"
      "quaternions (steps, 4) every dt): IK per step, step 0 from seed, each later step\n"
      "from the previous one. Returns a dict: position, velocity, acceleration (steps,\n"
      "joints). Raises IkError naming the first unreachable step.");
}

}  // namespace pi2kcca::bindings
