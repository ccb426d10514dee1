// Python bindings of learning in task space: ViaPose and TaskSpaceMovement (a pose DMP
// followed by IK, scored by a joint-space Task and via poses), which Learner accepts in
// place of a Dmp and a Task.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "result_arrays.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/task_space_movement.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

void bind_task_space(py::module_& m) {
  py::class_<ViaPose>(m, "ViaPose",
                      "Pass the tool pose at `time` s: cost weight*|p - position|^2 (per m^2) +\n"
                      "orientation_weight*angle^2 (per rad^2), angle of the relative rotation to\n"
                      "`orientation` (x, y, z, w).")
      .def(py::init([](double time, const py::object& position, const py::object& orientation, double weight,
                       double orientation_weight) {
             ViaPose v;
             v.time = time;
             v.position = to_vector(position, "via-pose position", 3);
             const Eigen::VectorXd q = to_vector(orientation, "via-pose orientation", 4);
             v.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
             v.weight = weight;
             v.orientation_weight = orientation_weight;
             return v;
           }),
           py::arg("time"), py::arg("position"), py::arg("orientation"), py::arg("weight") = 1.0,
           py::arg("orientation_weight") = 1.0)
      .def_readonly("time", &ViaPose::time)
      .def_property_readonly("position", [](const ViaPose& v) { return from_vector(v.position); })
      .def_property_readonly("orientation", [](const ViaPose& v) { return from_vector(v.orientation.coeffs()); })
      .def_readonly("weight", &ViaPose::weight)
      .def_readonly("orientation_weight", &ViaPose::orientation_weight);

  py::class_<TaskSpaceMovement>(
      m, "TaskSpaceMovement",
      "A pose DMP learned in task space: each rollout's tool poses become joints by IK per step\n"
      "(warm-started from the previous step), scored by `task`'s joint-space costs on those\n"
      "joints (terminal cost against joint_goal) plus the via poses on the tool frame by FK.\n"
      "Where a rollout leaves the robot's reach, the arm stops there and holds its last\n"
      "reachable joints to the end; the costs are those of that joint trajectory, and a line\n"
      "in History.log names the rollout and its first unreachable step. Pass it to Learner in\n"
      "place of a Dmp (task=None).")
      .def(py::init([](const PoseDmp& dmp, const Robot& robot, const Task& task, std::vector<ViaPose> via_poses,
                       const py::object& ik_seed, const py::object& joint_goal, std::optional<IkOptions> ik) {
             return TaskSpaceMovement(dmp, robot, task, std::move(via_poses),
                                      to_vector(ik_seed, "ik_seed", robot.n_joints()),
                                      to_vector(joint_goal, "joint_goal", robot.n_joints()),
                                      ik.value_or(TaskSpaceMovement::default_ik()));
           }),
           py::arg("dmp"), py::arg("robot"), py::arg("task"), py::arg("via_poses"), py::arg("ik_seed"),
           py::arg("joint_goal"), py::arg("ik_options") = py::none(),
           "ik_options: default IkOptions(random_restarts=0), the warm start alone.")
      .def_property_readonly("dmp", &TaskSpaceMovement::dmp)
      .def_property_readonly("via_poses", &TaskSpaceMovement::via_poses)
      .def(
          "costs",
          [](const TaskSpaceMovement& t, const py::handle& weights, double dt, std::optional<int> n_steps,
             const py::handle& out) {
            const RealArray a = to_real_array(weights, "weights");
            if (a.ndim() != 3 || a.shape(1) != PoseDmp::n_dofs || a.shape(2) != t.n_basis())
              throw InvalidArgument("weights must be an array of shape (rollouts, 6, " + std::to_string(t.n_basis()) +
                                    ")");
            require_finite(a, "weights");
            // A C-ordered R × 6 × K array is a column-major K × (6R) matrix.
            const Eigen::Map<const Eigen::MatrixXd> w(a.data(), t.n_basis(), a.shape(0) * PoseDmp::n_dofs);
            const PhaseGrid grid = t.grid(dt, n_steps.value_or(-1));
            t.check(grid);
            const py::ssize_t rollouts = a.shape(0), steps = grid.n_steps();
            const py::ssize_t terms = static_cast<py::ssize_t>(cost_term_names.size());
            ResultArrays results(out, {{"per_step", {steps, rollouts}}, {"terms", {rollouts, terms}}}, a, "weights",
                                 "costs");
            CostBatch costs;
            std::vector<std::string> notes;
            {
              py::gil_scoped_release release;
              t.evaluate(grid, w.transpose() * grid.basis_t, costs, notes);
              rows_view(results.data(0), steps, rollouts) = costs.per_step;
              rows_view(results.data(1), rollouts, terms) = costs.terms;
            }
            py::dict d = results.dict();
            d["notes"] = notes;
            return d;
          },
          py::arg("weights"), py::arg("dt"), py::arg("n_steps") = py::none(), py::kw_only(),
          py::arg("out") = py::none(),
          "State costs of R rollouts of weights (rollouts, 6, n_basis), as the learner forms\n"
          "them: per_step (steps, rollouts), terms (rollouts, len(Task.term_names); control 0)\n"
          "and notes (one line per rollout with unreachable steps). out: a dict whose per_step\n"
          "and terms arrays (float64, C-contiguous, writeable, of exactly those shapes) are\n"
          "written into instead of new ones, such as an earlier call's result; it is returned,\n"
          "with notes set.");
}

}  // namespace pi2kcca::bindings
