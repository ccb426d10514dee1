// Python bindings of the DMP: numpy in (steps × DOFs), numpy out.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "choices.hpp"
#include "grid_cache.hpp"
#include "result_arrays.hpp"
#include "pi2kcca/dmp.hpp"
#include "pi2kcca/errors.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

namespace {

constexpr std::array<Choice<ForcingScaling>, 2> forcing_scalings{
    {{"goal_minus_start", ForcingScaling::goal_minus_start}, {"none", ForcingScaling::none}}};
constexpr std::array<Choice<FitMethod>, 2> fit_methods{
    {{"lwr", FitMethod::lwr}, {"least_squares", FitMethod::least_squares}}};

/// Weights of R rollouts given as an R × D × K array (checked, finite).
RealArray checked_weight_batch(const py::handle& obj, const Dmp& dmp) {
  RealArray a = to_real_array(obj, "weights");
  if (a.ndim() != 3 || a.shape(1) != dmp.n_dofs() || a.shape(2) != dmp.n_basis())
    throw InvalidArgument("weights must be an array of shape (rollouts, " +
                          std::to_string(dmp.n_dofs()) + ", " + std::to_string(dmp.n_basis()) +
                          ")");
  require_finite(a, "weights");
  return a;
}

/// A C-ordered R × D × K array is, in memory, the core's column-major K × (R·D) matrix.
Eigen::Map<const Eigen::MatrixXd> weight_batch_of(const RealArray& a) {
  return {a.data(), a.shape(2), a.shape(0) * a.shape(1)};
}

int steps_or_default(const Dmp& dmp, double dt, std::optional<int> n_steps) {
  return n_steps ? *n_steps : dmp.default_steps(dt);
}

/// A Python sequence of (steps, dofs) arrays as the core's D × steps demonstrations.
std::vector<Eigen::MatrixXd> to_demonstrations(const py::sequence& demos) {
  std::vector<Eigen::MatrixXd> out;
  for (size_t n = 0; n < demos.size(); ++n)
    out.push_back(to_trajectory(demos[n], "demonstrations[" + std::to_string(n) + "]"));
  return out;
}

py::dict trajectory_dict(const PhaseGrid& grid, const TrajectoryBatch& t) {
  py::dict out;
  out["time"] = from_vector(grid.time);
  out["position"] = from_trajectory(t.position);
  out["velocity"] = from_trajectory(t.velocity);
  out["acceleration"] = from_trajectory(t.acceleration);
  return out;
}

}  // namespace

void bind_dmp(py::module_& m) {
  py::class_<DmpOptions>(m, "DmpOptions", "Parameters of a DMP (paper eq. 1).")
      .def(py::init([](int n_basis, double alpha_z, std::optional<double> beta_z,
                       double phase_end, const std::string& forcing_scaling,
                       const std::string& fit_method) {
             DmpOptions o;
             o.n_basis = n_basis;
             o.alpha_z = alpha_z;
             o.beta_z = beta_z ? *beta_z : alpha_z / 4.0;
             o.phase_end = phase_end;
             o.forcing_scaling = parse_choice(forcing_scalings, "forcing_scaling", forcing_scaling);
             o.fit_method = parse_choice(fit_methods, "fit_method", fit_method);
             o.validate();
             return o;
           }),
           py::arg("n_basis") = 10, py::arg("alpha_z") = 25.0, py::arg("beta_z") = py::none(),
           py::arg("phase_end") = 0.01, py::arg("forcing_scaling") = "goal_minus_start",
           py::arg("fit_method") = "lwr",
           "n_basis: basis functions per DOF (centres evenly spaced in time); alpha_z, beta_z:\n"
           "spring–damper gains (beta_z defaults to alpha_z/4, critically damped); phase_end:\n"
           "phase at t = tau; forcing_scaling: 'goal_minus_start' or 'none'; fit_method:\n"
           "'lwr' (paper eqs. 2–3) or 'least_squares'.")
      .def_readonly("n_basis", &DmpOptions::n_basis)
      .def_readonly("alpha_z", &DmpOptions::alpha_z)
      .def_readonly("beta_z", &DmpOptions::beta_z)
      .def_readonly("phase_end", &DmpOptions::phase_end)
      .def_property_readonly("alpha_s", &DmpOptions::alpha_s)
      .def_property_readonly("forcing_scaling",
                             [](const DmpOptions& o) { return choice_name(forcing_scalings, o.forcing_scaling); })
      .def_property_readonly("fit_method",
                             [](const DmpOptions& o) { return choice_name(fit_methods, o.fit_method); })
      .def("__repr__", [](const DmpOptions& o) {
        return "DmpOptions(n_basis=" + std::to_string(o.n_basis) +
               ", alpha_z=" + std::to_string(o.alpha_z) + ", beta_z=" + std::to_string(o.beta_z) +
               ", phase_end=" + std::to_string(o.phase_end) + ", forcing_scaling='" +
               choice_name(forcing_scalings, o.forcing_scaling) + "', fit_method='" +
               choice_name(fit_methods, o.fit_method) + "')";
      });

  py::class_<Dmp>(m, "Dmp",
                  "Multi-DOF discrete Dynamical Movement Primitive (paper eq. 1) with one shared\n"
                  "phase. Trajectories are numpy arrays of shape (steps, dofs).")
      .def(py::init([](const py::object& start, const py::object& goal, double tau,
                       std::optional<DmpOptions> options) {
             const Eigen::VectorXd y0 = to_vector(start, "start");
             return Dmp(y0, to_vector(goal, "goal", y0.size()), tau, options.value_or(DmpOptions{}));
           }),
           py::arg("start"), py::arg("goal"), py::arg("tau"), py::arg("options") = py::none(),
           "A DMP with zero weights from start to goal over duration tau (seconds).")
      .def_static(
          "fit",
          [](const py::object& demo, double dt, std::optional<DmpOptions> options,
             const py::object& velocities, const py::object& accelerations) {
            const Eigen::MatrixXd y = to_trajectory(demo, "demonstration");
            const Eigen::MatrixXd yd =
                velocities.is_none() ? Eigen::MatrixXd() : to_trajectory(velocities, "velocities");
            const Eigen::MatrixXd ydd = accelerations.is_none()
                                            ? Eigen::MatrixXd()
                                            : to_trajectory(accelerations, "accelerations");
            return Dmp::fit(y, dt, options.value_or(DmpOptions{}), yd, ydd);
          },
          py::arg("demonstration"), py::arg("dt"), py::arg("options") = py::none(),
          py::arg("velocities") = py::none(), py::arg("accelerations") = py::none(),
          "Fits a DMP to a demonstration (steps, dofs) sampled every dt seconds by LWR\n"
          "(paper eqs. 2–3). Start, goal and tau come from the demonstration; velocities and\n"
          "accelerations are finite differences unless given.")
      .def_static(
          "fit_demonstrations",
          [](const py::sequence& demos, double dt, std::optional<DmpOptions> options) {
            return Dmp::fit_demonstrations(to_demonstrations(demos), dt, options.value_or(DmpOptions{}));
          },
          py::arg("demonstrations"), py::arg("dt"), py::arg("options") = py::none(),
          "Fits one DMP to several demonstrations of a skill (a list of (steps_n, dofs) arrays\n"
          "sampled every dt; lengths may differ): each is time-normalised onto the mean number\n"
          "of steps, start and goal are the mean ones, and the weights are LWR on the stacked\n"
          "forcing targets. N copies of one demonstration give the fit to it.")
      .def_property_readonly("n_dofs", &Dmp::n_dofs)
      .def_property_readonly("n_basis", &Dmp::n_basis)
      .def_property_readonly("options", &Dmp::options)
      .def_property_readonly("start", [](const Dmp& d) { return from_vector(d.start()); })
      .def_property(
          "goal", [](const Dmp& d) { return from_vector(d.goal()); },
          [](Dmp& d, const py::object& g) { d.set_goal(to_vector(g, "goal", d.n_dofs())); },
          "Goal g (dofs,); may be changed after fitting.")
      .def_property("tau", &Dmp::tau, &Dmp::set_tau, "Duration tau in seconds; may be changed.")
      .def_property(
          "weights", [](const Dmp& d) { return from_matrix(d.weights()); },
          [](Dmp& d, const py::object& w) {
            d.set_weights(to_matrix(w, "weights", d.n_dofs(), d.n_basis()));
          },
          "Weights (dofs, n_basis).")
      .def_property_readonly("centers", [](const Dmp& d) { return from_vector(d.basis().centers); })
      .def_property_readonly("widths", [](const Dmp& d) { return from_vector(d.basis().widths); })
      .def(
          "phase",
          [](const Dmp& d, double dt, std::optional<int> n_steps) {
            return from_vector(d.grid(dt, steps_or_default(d, dt, n_steps)).phase);
          },
          py::arg("dt"), py::arg("n_steps") = py::none(), "Phase s(t) on the grid (steps,).")
      .def(
          "basis",
          [](const Dmp& d, double dt, std::optional<int> n_steps) {
            return from_matrix(d.grid(dt, steps_or_default(d, dt, n_steps)).basis_t.transpose());
          },
          py::arg("dt"), py::arg("n_steps") = py::none(),
          "Normalised basis psi_i/sum(psi) on the grid (steps, n_basis).")
      .def(
          "rollout",
          [](const Dmp& d, double dt, std::optional<int> n_steps) {
            const PhaseGrid grid = d.grid(dt, steps_or_default(d, dt, n_steps));
            TrajectoryBatch t;
            {
              py::gil_scoped_release release;
              t = d.rollout(grid);
            }
            return trajectory_dict(grid, t);
          },
          py::arg("dt"), py::arg("n_steps") = py::none(),
          "Integrates the DMP with its weights (semi-implicit Euler). Returns a dict with\n"
          "time (steps,), position, velocity, acceleration (steps, dofs).")
      .def(
          "rollout_batch",
          [](const Dmp& d, const py::handle& weights, double dt, std::optional<int> n_steps,
             const py::handle& out) {
            const RealArray w = checked_weight_batch(weights, d);
            const PhaseGrid& grid = cached_grid(d, dt, steps_or_default(d, dt, n_steps));
            const py::ssize_t rollouts = w.shape(0), steps = grid.n_steps(), dofs = d.n_dofs();
            const Shape shape{rollouts, steps, dofs};
            ResultArrays results(out, {{"position", shape}, {"velocity", shape}, {"acceleration", shape}}, w,
                                 "weights", "rollout_batch");
            const std::array<double*, 3> data{results.data(0), results.data(1), results.data(2)};
            {
              py::gil_scoped_release release;
              // Streamed straight into the results: step n's channel r·D + d is [r, n, d].
              d.stream_batch(grid, weight_batch_of(w), [&](int n, const double* position,
                                                           const double* velocity, const double* acceleration) {
                const std::array<const double*, 3> step{position, velocity, acceleration};
                for (std::size_t i = 0; i < step.size(); ++i) write_step(step[i], rollouts, steps, dofs, n, data[i]);
              });
            }
            py::dict result = results.dict();
            result["time"] = from_vector(grid.time);
            return result;
          },
          py::arg("weights"), py::arg("dt"), py::arg("n_steps") = py::none(), py::kw_only(),
          py::arg("out") = py::none(),
          "Rolls out R weight sets (rollouts, dofs, n_basis) in one call. Returns a dict with\n"
          "time (steps,) and position, velocity, acceleration (rollouts, steps, dofs). out: a\n"
          "dict whose position, velocity and acceleration arrays (float64, C-contiguous,\n"
          "writeable, of exactly that shape) are written into instead of new ones, such as\n"
          "an earlier call's result; it is returned, with time set.");

  m.def(
      "time_normalised",
      [](const py::sequence& demos, double dt, std::optional<DmpOptions> options) {
        py::list out;
        for (const Eigen::MatrixXd& d : time_normalised(to_demonstrations(demos), dt, options.value_or(DmpOptions{})))
          out.append(from_trajectory(d));
        return out;
      },
      py::arg("demonstrations"), py::arg("dt"), py::arg("options") = py::none(),
      "The demonstrations (list of (steps_n, dofs) arrays) on the common grid that\n"
      "Dmp.fit_demonstrations fits on: round(mean(steps_n - 1)) + 1 steps each.");

  m.def(
      "minimum_jerk",
      [](const py::object& start, const py::object& goal, double duration, double dt) {
        const Eigen::VectorXd y0 = to_vector(start, "start");
        return from_trajectory(minimum_jerk(y0, to_vector(goal, "goal", y0.size()), duration, dt));
      },
      py::arg("start"), py::arg("goal"), py::arg("duration"), py::arg("dt"),
      "Minimum-jerk joint trajectory (steps, dofs) from start to goal, sampled every dt.");
}

}  // namespace pi2kcca::bindings
