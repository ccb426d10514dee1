// The PI² update's building blocks, exposed for inspection and for tests against an
// independent numpy computation (submodule pi2kcca._core.pi2).
#include "arrays.hpp"
#include "bindings.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/exploration.hpp"
#include "pi2kcca/pi2.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

namespace {

// A grid from raw basis values: activations ψ (steps × K) and normalised basis (steps × K).
PhaseGrid grid_from(const py::object& activations, const py::object& basis) {
  Eigen::MatrixXd psi = to_matrix(activations, "activations");
  const Eigen::MatrixXd given = to_matrix(basis, "basis", psi.rows(), psi.cols());
  const Eigen::Index steps = psi.rows();
  PhaseGrid g = PhaseGrid::from_activations(1.0, 1.0, Eigen::VectorXd::LinSpaced(steps, 0.0, 1.0),
                                            Eigen::VectorXd::Ones(steps), std::move(psi));
  // The normalised basis is derived from the activations; a caller's must agree with it.
  if (!given.transpose().isApprox(g.basis_t, 1e-9))
    throw InvalidArgument("basis is not the activations normalised per step");
  return g;
}

}  // namespace

void bind_pi2(py::module_& m) {
  py::module_ pi2 = m.def_submodule("pi2", "PI2 update building blocks (paper eqs. 5-6).");
  pi2.def("cost_to_go", [](const py::object& c) { return from_matrix(cost_to_go(to_matrix(c, "costs"))); },
          py::arg("per_step_costs"), "S[i,k] = sum_{j>=i} cost[j,k] (steps, rollouts).");
  pi2.def("path_probabilities",
          [](const py::object& s, double h) { return from_matrix(path_probabilities(to_matrix(s, "cost_to_go"), h)); },
          py::arg("cost_to_go"), py::arg("h") = 10.0);
  pi2.def("episode_probabilities",
          [](const py::object& c, double h) { return from_vector(episode_probabilities(to_vector(c, "costs"), h)); },
          py::arg("costs"), py::arg("h") = 10.0);
  pi2.def(
      "parameter_update",
      [](const py::object& activations, const py::object& basis, const py::object& probabilities,
         const py::object& eps) {
        const PhaseGrid g = grid_from(activations, basis);
        const Eigen::MatrixXd p = to_matrix(probabilities, "probabilities", g.n_steps());
        const Eigen::MatrixXd e = to_matrix(eps, "eps", p.cols(), g.n_basis()).transpose();
        return from_vector(pi2_parameter_update(g, p, projection_coefficients(g, e)));
      },
      py::arg("activations"), py::arg("basis"), py::arg("probabilities"), py::arg("eps"),
      "delta theta of one DOF from activations and normalised basis (steps, K), probabilities\n"
      "(steps, R) and constant noise eps (R, K).");
  pi2.def(
      "time_averaged_probabilities",
      [](const py::object& p) { return from_vector(time_averaged_probabilities(to_matrix(p, "probabilities"))); },
      py::arg("probabilities"), "sum_i (N-i) P[i,k] / sum_i (N-i) for P (steps, R): PI2-CMA's weights.");
  pi2.def(
      "weighted_covariance",
      [](const py::object& eps, const py::object& w) {
        const Eigen::VectorXd weights = to_vector(w, "weights");
        return from_matrix(weighted_covariance(to_matrix(eps, "eps", weights.size()).transpose(), weights));
      },
      py::arg("eps"), py::arg("weights"), "sum_k w_k eps_k eps_k^T for eps (R, K).");
  pi2.def(
      "clamp_eigenvalues",
      [](const py::object& cov, double rel, double lo, double hi) {
        EigenvalueBounds b{rel, lo, hi};
        b.validate();
        return from_matrix(clamp_eigenvalues(to_matrix(cov, "covariance"), b));
      },
      py::arg("covariance"), py::arg("min_relative_eigenvalue") = 1e-3, py::arg("min_eigenvalue") = 1e-10,
      py::arg("max_eigenvalue") = 1e12);
}

}  // namespace pi2kcca::bindings
