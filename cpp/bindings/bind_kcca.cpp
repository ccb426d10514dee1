// Python class pi2kcca.Kcca over the C++ KCCA (pi2kcca/kcca.hpp): options at
// construction, fit releases the GIL, numpy in and out (1-D arrays are n × 1 samples).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>

#include "arrays.hpp"
#include "bindings.hpp"
#include "choices.hpp"
#include "pi2kcca/errors.hpp"
#include "pi2kcca/kcca.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {
namespace {

constexpr std::array<Choice<KccaSolver>, 2> solvers{
    {{"fast", KccaSolver::fast}, {"generalized_eigen", KccaSolver::generalized_eigen}}};

// The Python object: options plus the model once fitted.
class Kcca {
 public:
  Kcca(double kappa, std::optional<double> width_x, std::optional<double> width_y, int n_components,
       const std::string& solver) {
    options_.kappa = kappa;
    options_.width_x = width_x.value_or(0.0);
    options_.width_y = width_y.value_or(0.0);
    options_.n_components = n_components;
    options_.solver = parse_choice(solvers, "solver", solver);
    validate(options_);
  }

  void fit(const py::object& x, const py::object& y) {
    const Eigen::MatrixXd xs = to_matrix(x, "x"), ys = to_matrix(y, "y");
    py::gil_scoped_release release;
    model_ = fit_kcca(xs, ys, options_);
  }

  const KccaModel& model() const {
    if (!model_) throw Error("Kcca is not fitted; call fit(x, y) first");
    return *model_;
  }
  const KccaOptions& options() const { return options_; }

 private:
  KccaOptions options_;
  std::optional<KccaModel> model_;
};

// Leave-one-out correlations with the GIL released (n refits).
Eigen::VectorXd leave_one_out(const Kcca& self) {
  const KccaModel& model = self.model();
  py::gil_scoped_release release;
  return loo_correlation(model);
}

}  // namespace

void bind_kcca(py::module_& m) {
  py::class_<Kcca>(m, "Kcca", R"doc(
Regularised kernel canonical correlation analysis (paper §3.2, eq. 14 with D_κ).

Gaussian kernel per view, width by the median heuristic (median of the pairwise
Euclidean distances) unless given; kernels centred. The ridge added to each centred
kernel is ``n * kappa`` (n samples): maximise αᵀK̃xK̃yβ subject to
‖(K̃x + n·kappa·I)α‖ = ‖(K̃y + n·kappa·I)β‖ = 1. ``kappa`` must be > 0: unregularised,
Gaussian Gram matrices are invertible and the correlation is 1 for any data.

Parameters
----------
kappa : float, default 0.01
width_x, width_y : float or None, default None (median heuristic); must be > 0 if given
    (0 also selects the median heuristic).
n_components : int, default 1 (1 ≤ m ≤ n − 1 at fit time)
solver : "fast" (default; the leading components only: a low-rank core or Lanczos, ρ
    within 1e-8 of the reference) or
    "generalized_eigen" (the 2n × 2n generalised eigenproblem; reference, O(n³)).
)doc")
      .def(py::init<double, std::optional<double>, std::optional<double>, int, const std::string&>(),
           py::arg("kappa") = KccaOptions{}.kappa, py::arg("width_x") = py::none(),
           py::arg("width_y") = py::none(), py::arg("n_components") = KccaOptions{}.n_components,
           py::arg("solver") = "fast")
      .def(
          "fit",
          [](Kcca& self, const py::object& x, const py::object& y) -> Kcca& {
            self.fit(x, y);
            return self;
          },
          py::arg("x"), py::arg("y"), py::return_value_policy::reference_internal,
          "Fit on paired samples x (n × p) and y (n × q); 1-D arrays are n × 1. Returns self.")
      .def(
          "transform",
          [](const Kcca& self, const py::object& x, const py::object& y) {
            const Eigen::MatrixXd xs = to_matrix(x, "x"), ys = to_matrix(y, "y");
            const CanonicalVariates variates = transform(self.model(), xs, ys);
            return py::make_tuple(from_matrix(variates.u), from_matrix(variates.v));
          },
          py::arg("x"), py::arg("y"),
          "Canonical variates (u, v), each (t, m), of new paired samples, centred with the "
          "training statistics.")
      // The singular names give the first (leading) component as a number, the plural
      // names every component as an array, like `correlations`.
      .def(
          "heldout_correlations",
          [](const Kcca& self, const py::object& x, const py::object& y) {
            return from_vector(heldout_correlation(self.model(), to_matrix(x, "x_test"), to_matrix(y, "y_test")));
          },
          py::arg("x_test"), py::arg("y_test"),
          "Pearson correlation per component of the transformed test pairs (at least 3), shape (m,).")
      .def(
          "heldout_correlation",
          [](const Kcca& self, const py::object& x, const py::object& y) {
            return heldout_correlation(self.model(), to_matrix(x, "x_test"), to_matrix(y, "y_test"))[0];
          },
          py::arg("x_test"), py::arg("y_test"),
          "Held-out correlation of the first component (a float); heldout_correlations gives all.")
      .def(
          "loo_correlations", [](const Kcca& self) { return from_vector(leave_one_out(self)); },
          "Leave-one-out correlation per component, shape (m,): n refits without sample i (same "
          "widths), signs aligned with the full model, left-out variates correlated. Cost: n fits.")
      .def(
          "loo_correlation", [](const Kcca& self) { return leave_one_out(self)[0]; },
          "Leave-one-out correlation of the first component (a float); loo_correlations gives all.")
      .def_property_readonly(
          "correlations", [](const Kcca& self) { return from_vector(self.model().correlations); },
          "Training (regularised) canonical correlations ρ, descending, shape (m,).")
      .def_property_readonly(
          "alpha", [](const Kcca& self) { return from_matrix(self.model().alpha); }, "Dual coefficients of x, (n, m).")
      .def_property_readonly(
          "beta", [](const Kcca& self) { return from_matrix(self.model().beta); }, "Dual coefficients of y, (n, m).")
      .def_property_readonly(
          "widths", [](const Kcca& self) { return std::make_pair(self.model().width_x, self.model().width_y); },
          "Kernel widths (σx, σy) used by the fit.")
      .def_property_readonly(
          "ridge", [](const Kcca& self) { return self.model().ridge; }, "Ridge n · kappa used by the fit.")
      .def_property_readonly("kappa", [](const Kcca& self) { return self.options().kappa; })
      .def_property_readonly("n_components", [](const Kcca& self) { return self.options().n_components; })
      .def_property_readonly("solver", [](const Kcca& self) {
        return choice_name(solvers, self.options().solver);
      });
}

}  // namespace pi2kcca::bindings
