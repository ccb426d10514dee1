// The coupled covariance's building blocks (submodule pi2kcca._core.coupled), exposed for
// tests against an independent numpy computation.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "pi2kcca/coupled_exploration.hpp"
#include "pi2kcca/errors.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

void bind_coupled(py::module_& m) {
  py::module_ c = m.def_submodule("coupled", "pi2-coupled / pi2-block covariance building blocks.");
  c.def(
      "coupling_mask",
      [](int dofs, int n_basis, int reference_joint, bool cross_blocks) {
        return from_matrix(coupling_mask(dofs, n_basis, reference_joint, cross_blocks));
      },
      py::arg("dofs"), py::arg("n_basis"), py::arg("reference_joint") = 0,
        py::arg("cross_blocks") = true,
        "(D*K, D*K) 0/1 pattern: diagonal blocks, and with cross_blocks the reference joint's row and\n"
        "column of blocks.");
  c.def(
      "covariance_step",
      [](const py::object& covariance, const py::object& estimate, const py::object& mask, double eta,
         double min_relative_eigenvalue, double min_eigenvalue, double max_eigenvalue,
         std::optional<double> path_learning_rate, const py::object& path) {
        const Eigen::MatrixXd old = to_matrix(covariance, "covariance");
        EigenvalueBounds bounds{min_relative_eigenvalue, min_eigenvalue, max_eigenvalue};
        bounds.validate();
        EvolutionPathOptions path_options;
        Eigen::VectorXd p = Eigen::VectorXd::Zero(old.rows());
        if (path_learning_rate) {
          path_options.enabled = true;
          path_options.learning_rate = *path_learning_rate;
          path_options.validate(eta);
          p = to_vector(path, "path");
          if (p.size() != old.rows()) throw InvalidArgument("path must have one entry per row of covariance");
        }
        return from_matrix(coupled_covariance_step(old, to_matrix(estimate, "estimate"), to_matrix(mask, "mask"),
                                                   eta, path_options, p, bounds));
      },
      py::arg("covariance"), py::arg("estimate"), py::arg("mask"), py::arg("eta"),
      py::arg("min_relative_eigenvalue") = 1e-3, py::arg("min_eigenvalue") = 1e-10,
      py::arg("max_eigenvalue") = 1e12, py::arg("path_learning_rate") = py::none(), py::arg("path") = py::none(),
      "clamp(mask * blend): blend (1-eta)C + eta E, or with path_learning_rate c1 and path p\n"
      "(1-eta-c1)C + eta E + c1 p p^T.");
}

}  // namespace pi2kcca::bindings
