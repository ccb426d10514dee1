// Python bindings of Task, Learner and History: numpy in and out, the GIL released while
// a learning run executes.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "choices.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/learner.hpp"
#include "pi2kcca/robot.hpp"
#include "pi2kcca/task_space_movement.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

namespace {

constexpr std::array<Choice<ViaSpace>, 2> via_spaces{
    {{"cartesian", ViaSpace::cartesian}, {"joint", ViaSpace::joint}}};
constexpr std::array<Choice<NoiseMode>, 2> noise_modes{
    {{"per_rollout", NoiseMode::per_rollout}, {"per_step", NoiseMode::per_step}}};
constexpr std::array<Choice<CovarianceUpdate>, 3> covariance_updates{
    {{"default", CovarianceUpdate::method_default},
     {"decay", CovarianceUpdate::decay},
     {"adapt", CovarianceUpdate::adapt}}};

// Reads the documented keys of a dict of options; an unknown key is an error, never ignored.
class OptionDict {
 public:
  OptionDict(const py::object& obj, std::string name) : name_(std::move(name)) {
    if (obj.is_none()) return;
    if (!py::isinstance<py::dict>(obj))
      throw InvalidArgument(name_ + " must be a dict, got " + std::string(py::str(py::type::of(obj).attr("__name__"))));
    dict_ = obj.cast<py::dict>();
  }
  template <typename T>
  void read(const char* key, T& value) {
    if (!dict_.contains(key)) return;
    try {
      value = dict_[key].cast<T>();
    } catch (const py::cast_error&) {
      throw InvalidArgument(name_ + "." + key + " has the wrong type: " +
                            std::string(py::str(py::repr(dict_[key]))));
    }
    used_.push_back(key);
  }
  void finish() const {
    for (const auto& item : dict_) {
      const std::string key = py::str(item.first);
      if (std::find(used_.begin(), used_.end(), key) == used_.end())
        throw InvalidArgument(name_ + " has an unknown key '" + key + "'");
    }
  }

 private:
  std::string name_;
  py::dict dict_;
  std::vector<std::string> used_;
};

EvolutionPathOptions to_path(const py::object& obj) {
  EvolutionPathOptions path;
  OptionDict d(obj, "cma.evolution_path");
  d.read("enabled", path.enabled);
  d.read("learning_rate", path.learning_rate);
  d.read("decay", path.decay);
  d.finish();
  return path;
}

CmaOptions to_cma(const py::object& obj) {
  CmaOptions cma;
  OptionDict d(obj, "cma");
  d.read("learning_rate", cma.learning_rate);
  d.read("min_relative_eigenvalue", cma.bounds.relative_min);
  d.read("min_eigenvalue", cma.bounds.absolute_min);
  d.read("max_eigenvalue", cma.bounds.absolute_max);
  py::object path = py::none();
  d.read("evolution_path", path);
  cma.path = to_path(path);
  d.finish();
  return cma;
}

CouplingOptions to_coupling(const py::object& obj, Method method) {
  if (!obj.is_none() && method != Method::pi2_coupled)
    throw InvalidArgument("coupling options are for method pi2-coupled, not " + method_name(method));
  CouplingOptions c;
  OptionDict d(obj, "coupling");
  d.read("reference_joint", c.reference_joint);
  d.finish();
  return c;
}

KccaGuidanceOptions to_kcca(const py::object& obj, const LearnerOptions& o) {
  if (!obj.is_none() && o.effective_guidance() == Guidance::none)
    throw InvalidArgument("kcca options are for a learner with guidance (methods pi2-kcca, pi2-kcca-shuffled, or "
                          "guidance kcca / kcca-shuffled), not " + method_name(o.method) + " without guidance");
  KccaGuidanceOptions k;
  OptionDict d(obj, "kcca");
  d.read("trate_max", k.trate_max);
  d.read("trate_min", k.trate_min);
  d.read("n_max", k.n_max);
  d.read("reference_joint", k.reference_joint);
  d.read("kappa", k.kcca.kappa);
  d.read("reference_width", k.kcca.width_x);
  d.read("joint_width", k.kcca.width_y);
  d.read("significance", k.significance);
  d.read("recorded_steps", k.recorded_steps);
  d.read("diagnostic_permutations", k.diagnostic_permutations);
  d.finish();
  return k;
}

// A scalar (Python or 0-d numpy) applies to every DOF; otherwise one entry per DOF.
Eigen::VectorXd to_sigma(const py::object& obj) {
  const py::array a = py::array::ensure(obj);
  if (a && a.ndim() == 0) return to_vector(a.attr("reshape")(1), "sigma");
  return to_vector(obj, "sigma");
}

// The dependence diagnostic as arrays, one row per (PCM fit, joint).
py::dict dependence_arrays(const std::vector<DependenceCheck>& checks, int permutations) {
  const auto n = static_cast<py::ssize_t>(checks.size());
  py::array_t<int> update(n), joint(n);
  py::array_t<double> heldout(n), permuted({n, static_cast<py::ssize_t>(permutations)});
  py::array_t<bool> significant(n);
  auto u = update.mutable_unchecked<1>(), j = joint.mutable_unchecked<1>();
  auto r = heldout.mutable_unchecked<1>();
  auto p = permuted.mutable_unchecked<2>();
  auto s = significant.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    u(i) = checks[i].update;
    j(i) = checks[i].joint;
    r(i) = checks[i].heldout_correlation;
    s(i) = checks[i].significant;
    for (int k = 0; k < permutations; ++k) p(i, k) = checks[i].permuted[k];
  }
  py::dict out;
  out["update"] = update;
  out["joint"] = joint;
  out["heldout"] = heldout;
  out["significant"] = significant;
  out["permuted"] = permuted;
  return out;
}

py::array_t<double> stack(const std::vector<Eigen::MatrixXd>& mats, Eigen::Index rows, Eigen::Index cols) {
  py::array_t<double> out({static_cast<py::ssize_t>(mats.size()), static_cast<py::ssize_t>(rows),
                           static_cast<py::ssize_t>(cols)});
  auto v = out.mutable_unchecked<3>();
  for (size_t u = 0; u < mats.size(); ++u)
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j)
        v(u, i, j) = mats[u].size() ? mats[u](i, j) : std::nan("");
  return out;
}

// The learner's movement: a joint-space Dmp with its Task, or a TaskSpaceMovement alone.
std::shared_ptr<const Movement> to_movement(const py::object& dmp, const py::object& task) {
  if (py::isinstance<TaskSpaceMovement>(dmp)) {
    if (!task.is_none()) throw InvalidArgument("task must be None for a TaskSpaceMovement (it holds its task)");
    return std::make_shared<const TaskSpaceMovement>(dmp.cast<const TaskSpaceMovement&>());
  }
  if (!py::isinstance<Dmp>(dmp)) throw InvalidArgument("dmp must be a Dmp or a TaskSpaceMovement");
  if (!py::isinstance<Task>(task)) throw InvalidArgument("task must be a Task for a joint-space Dmp");
  return std::make_shared<const JointMovement>(dmp.cast<const Dmp&>(), task.cast<const Task&>());
}

}  // namespace

void bind_learner(py::module_& m) {
  py::class_<ViaPoint>(m, "ViaPoint", "Pass `target` at `time` seconds (joint or Cartesian).")
      .def(py::init([](double time, const py::object& target, const std::string& space, double weight) {
             ViaPoint v;
             v.time = time;
             v.target = to_vector(target, "via-point target");
             v.space = parse_choice(via_spaces, "via-point space", space);
             v.weight = weight;
             return v;
           }),
           py::arg("time"), py::arg("target"), py::arg("space") = "cartesian", py::arg("weight") = 1.0)
      .def_readonly("time", &ViaPoint::time)
      .def_property_readonly("target", [](const ViaPoint& v) { return from_vector(v.target); })
      .def_property_readonly("space", [](const ViaPoint& v) { return choice_name(via_spaces, v.space); })
      .def_readonly("weight", &ViaPoint::weight);

  py::class_<Task>(m, "Task",
                   "Via-point task (paper eq. 4): acceleration, via-point, terminal, control and\n"
                   "joint-limit costs. `robot` is needed for Cartesian via-points and gives the\n"
                   "joint limits used by joint_limit_weight.")
      .def(py::init([](std::vector<ViaPoint> via_points, std::optional<Robot> robot,
                       double acceleration_weight, double goal_weight, double goal_velocity_weight,
                       double control_weight, double joint_limit_weight) {
             CostWeights w;
             w.acceleration = acceleration_weight;
             w.goal = goal_weight;
             w.goal_velocity = goal_velocity_weight;
             w.control = control_weight;
             w.joint_limits = joint_limit_weight;
             if (!robot) return Task(std::move(via_points), w);
             return Task(std::move(via_points), w, tool_position(*robot), robot->limits().lower,
                         robot->limits().upper);
           }),
           py::arg("via_points"), py::arg("robot") = py::none(), py::arg("acceleration_weight") = 1.0,
           py::arg("goal_weight") = 1.0, py::arg("goal_velocity_weight") = 0.0,
           py::arg("control_weight") = 0.0, py::arg("joint_limit_weight") = 0.0)
      .def_property_readonly("via_points", &Task::via_points)
      .def_property_readonly_static("term_names", [](const py::object&) {
        return std::vector<std::string>(cost_term_names.begin(), cost_term_names.end());
      });

  py::class_<History>(m, "History", "Record of one learning run (index 0: before learning).")
      .def_property_readonly("method", [](const History& h) { return method_name(h.method); })
      .def_readonly("seed", &History::seed)
      .def_readonly("rollouts_per_update", &History::rollouts_per_update)
      .def_property_readonly("term_names", [](const History&) {
        return std::vector<std::string>(cost_term_names.begin(), cost_term_names.end());
      })
      .def_property_readonly("cost", [](const History& h) { return from_vector(h.cost); })
      .def_property_readonly("cost_terms", [](const History& h) { return from_matrix(h.cost_terms); })
      .def_property_readonly("rollout_mean_cost", [](const History& h) { return from_vector(h.rollout_mean_cost); })
      .def_property_readonly("rollout_min_cost", [](const History& h) { return from_vector(h.rollout_min_cost); })
      .def_property_readonly("exploration", [](const History& h) { return from_matrix(h.exploration); })
      .def_property_readonly("weights", [](const History& h) {
        return stack(h.weights, h.weights.front().rows(), h.weights.front().cols());
      })
      .def_property_readonly("trate", [](const History& h) { return from_vector(h.trate); })
      .def_property_readonly("mode", [](const History& h) {
        std::vector<std::string> names;
        for (ExplorationMode mode : h.mode) names.push_back(mode_name(mode));
        return names;
      })
      .def_property_readonly("correlations", [](const History& h) { return from_matrix(h.correlations); })
      .def_property_readonly("pcm", [](const History& h) {
        const Eigen::Index d = h.exploration.cols();
        return stack(h.pcm, d, d);
      })
      .def_property_readonly("dependence", [](const History& h) {
        const int permutations = h.dependence.empty() ? 0 : static_cast<int>(h.dependence.front().permuted.size());
        return dependence_arrays(h.dependence, permutations);
      }, "Dependence diagnostic per (PCM fit, joint): update, joint (0-based), heldout (the real\n"
         "held-out correlation), significant, permuted (fits × permutations).")
      .def_readonly("log", &History::log)
      .def_property_readonly("final", [](const History& h) {
        py::dict out;
        out["time"] = from_vector(h.grid.time);
        out["position"] = from_trajectory(h.final_trajectory.position);
        out["velocity"] = from_trajectory(h.final_trajectory.velocity);
        out["acceleration"] = from_trajectory(h.final_trajectory.acceleration);
        return out;
      });

  py::class_<Learner>(m, "Learner",
                      "PI2 / PI2-CMA / PI^BB / PI2-KCCA / pi2-coupled / pi2-block learner of a DMP's weights\n"
                      "for a task. run(seed)\n"
                      "executes a whole run in C++ with the GIL released.")
      .def(py::init([](const py::object& dmp, const py::object& task, const std::string& method, int rollouts,
                       int updates, double dt, std::optional<int> n_steps, const py::object& sigma,
                       const std::string& noise, double h, const std::string& covariance,
                       double decay, int reuse, const py::object& cma, const py::object& kcca,
                       const py::object& coupling, const std::string& guidance) {
             LearnerOptions o;
             o.method = parse_method(method);
             o.rollouts = rollouts;
             o.updates = updates;
             o.dt = dt;
             o.n_steps = n_steps.value_or(-1);
             o.sigma = to_sigma(sigma);
             o.noise = parse_choice(noise_modes, "noise", noise);
             o.h = h;
             o.covariance = parse_choice(covariance_updates, "covariance", covariance);
             o.decay = decay;
             o.reuse = reuse;
             o.cma = to_cma(cma);
             o.guidance = parse_guidance(guidance);
             o.kcca = to_kcca(kcca, o);
             o.coupling = to_coupling(coupling, o.method);
             return Learner(to_movement(dmp, task), o);
           }),
           py::arg("dmp"), py::arg("task") = py::none(), py::arg("method") = "pi2-cma", py::arg("rollouts") = 10,
           py::arg("updates") = 100, py::arg("dt") = 0.001, py::arg("n_steps") = py::none(),
           py::arg("sigma") = 10.0, py::arg("noise") = "per_rollout", py::arg("h") = 10.0,
           py::arg("covariance") = "default", py::arg("decay") = 0.99, py::arg("reuse") = 0,
           py::arg("cma") = py::none(), py::arg("kcca") = py::none(), py::arg("coupling") = py::none(),
           py::arg("guidance") = "none",
           "dmp: a Dmp with its Task, or a TaskSpaceMovement (task None: it has its own);\n"
           "method: pi2 | pi2-cma | pi2bb | pi2-kcca | pi2-kcca-shuffled | pi2-coupled | pi2-block;\n"
           "sigma: initial exploration std (scalar or per DOF); noise: per_rollout | per_step;\n"
           "covariance: default | decay | adapt; cma: dict with learning_rate, min_relative_eigenvalue,\n"
           "min_eigenvalue, max_eigenvalue, evolution_path (dict: enabled (False), learning_rate (0.1),\n"
           "decay (0.7)); coupling (pi2-coupled only): dict with reference_joint (0); guidance: none |\n"
           "kcca | kcca-shuffled, KCCA guidance of a base method (pi2-kcca is pi2-cma with kcca); kcca\n"
           "(with guidance only): dict with trate_max (0.4), trate_min (0.2), n_max (100),\n"
           "reference_joint (0), kappa (0.01), reference_width and joint_width (0: median\n"
           "heuristic), significance (0.05), recorded_steps (10; per-step noise), diagnostic_permutations (10).")
      .def_property_readonly("method", [](const Learner& l) { return method_name(l.options().method); })
      .def(
          "run",
          [](const Learner& l, std::uint64_t seed) {
            py::gil_scoped_release release;
            return l.run(seed);
          },
          py::arg("seed"), "One learning run; the same seed gives an identical History.");
}

}  // namespace pi2kcca::bindings
