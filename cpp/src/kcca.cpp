// KCCA front door: input checks, kernels, the chosen solver, transform and correlations
// (paper §3.2, eqs. 10–14; docs/design.md §2 "KCCA").
#include "pi2kcca/kcca.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "kcca_solvers.hpp"
#include "pi2kcca/checks.hpp"

namespace pi2kcca {
namespace {

void check_width(double width, const char* name) {
  if (width != 0.0) check_kernel_width(width, std::string(name) + " (0 selects the median heuristic)");
}

void check_paired_views(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, Eigen::Index min_samples,
                        const std::string& what) {
  if (x.cols() < 1 || y.cols() < 1) throw InvalidArgument(what + ": each view needs at least one column");
  if (x.rows() != y.rows())
    throw InvalidArgument(what + ": x has " + std::to_string(x.rows()) + " samples but y has " +
                          std::to_string(y.rows()) + "; the views must be paired row by row");
  if (x.rows() < min_samples)
    throw InvalidArgument(what + ": " + std::to_string(x.rows()) + " samples given, at least " +
                          std::to_string(min_samples) + " needed");
  require_finite(x, what + ": x");
  require_finite(y, what + ": y");
}

void check_columns_match(const Eigen::MatrixXd& given, const Eigen::MatrixXd& train, const char* name) {
  if (given.cols() != train.cols())
    throw InvalidArgument(std::string(name) + " has " + std::to_string(given.cols()) +
                          " columns but the model was trained on " + std::to_string(train.cols()));
}

// The two n × n matrices of a fit (distances, then kernel, then centred kernel, in place)
// and the scratch of one-dimensional kernels.
struct KernelStorage {
  Eigen::MatrixXd x, y;
  Eigen::ArrayXd packed;
};

// This thread's storage up to detail::kKeptStorageSamples (2 × 8 MB and 4 MB at most),
// else the fit's own.
KernelStorage& kernel_storage(Eigen::Index n, KernelStorage& own) {
  thread_local KernelStorage kept;
  return n <= detail::kKeptStorageSamples ? kept : own;
}

// The training kernel of `samples` into `kernel`; returns its width, `given` or (0) the
// median heuristic. One distance matrix serves the median and the kernel; one-dimensional
// samples need none: the median comes from the sorted values (median_heuristic_width), the
// kernel from its upper triangle (gaussian_gram_of_values).
double training_kernel(const Eigen::MatrixXd& samples, double given, KernelStorage& storage, Eigen::MatrixXd& kernel) {
  if (samples.cols() == 1) {
    const double width = given > 0.0 ? given : median_heuristic_width(samples);
    gaussian_gram_of_values(samples.col(0), width, storage.packed, kernel);
    return width;
  }
  pairwise_squared_distances(samples, samples, kernel);
  const double width = given > 0.0 ? given : median_distance(kernel);
  kernel = gaussian_of_squared_distances(std::move(kernel), width);
  return width;
}

// Everything after the raw Gram matrices, so that leave-one-out refits reuse sub-matrices
// of the full kernels instead of recomputing them. The Gram matrices are centred in place
// (their storage stays the caller's).
KccaModel fit_from_grams(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, Eigen::MatrixXd& gram_x,
                         Eigen::MatrixXd& gram_y, double width_x, double width_y, const KccaOptions& options) {
  const Eigen::Index n = x.rows();
  if (options.n_components > n - 1)
    throw InvalidArgument("n_components must be <= n - 1 = " + std::to_string(n - 1) + " (got " +
                          std::to_string(options.n_components) + "): centred kernels have rank at most n - 1");
  KccaModel model;
  model.options = options;
  model.x_train = x;
  model.y_train = y;
  model.width_x = width_x;
  model.width_y = width_y;
  model.ridge = static_cast<double>(n) * options.kappa;
  model.centring_x = centring_of(gram_x);
  model.centring_y = centring_of(gram_y);
  gram_x = centre_train_gram(std::move(gram_x), model.centring_x);
  gram_y = centre_train_gram(std::move(gram_y), model.centring_y);
  const Eigen::MatrixXd& centred_x = gram_x;
  const Eigen::MatrixXd& centred_y = gram_y;

  const detail::KccaDual dual =
      options.solver == KccaSolver::fast
          ? detail::solve_kcca_fast(centred_x, centred_y, model.ridge, options.n_components)
          : detail::solve_kcca_generalized_eigen(centred_x, centred_y, model.ridge, options.n_components);
  model.alpha = dual.alpha;
  model.beta = dual.beta;
  model.correlations = dual.correlations;
  model.rank_x = dual.rank_x;
  model.rank_y = dual.rank_y;
  model.train_u.noalias() = centred_x * model.alpha;
  model.train_v.noalias() = centred_y * model.beta;
  if (!model.correlations.allFinite() || !model.train_u.allFinite() || !model.train_v.allFinite())
    throw NumericalError("KCCA gave NaN or inf (kappa = " + show(options.kappa) + ", widths " + show(width_x) +
                         " and " + show(width_y) + ")");
  return model;
}

// K̃(new, train) · coefficients, centred with the training statistics.
Eigen::MatrixXd variates_of(const Eigen::MatrixXd& samples, const Eigen::MatrixXd& train, double width,
                            const KernelCentring& centring, const Eigen::MatrixXd& coefficients) {
  Eigen::MatrixXd variates;
  variates.noalias() = centre_test_gram(gaussian_kernel(samples, train, width), centring) * coefficients;
  return variates;
}

Eigen::MatrixXd without_row(const Eigen::MatrixXd& m, Eigen::Index i) {
  Eigen::MatrixXd out(m.rows() - 1, m.cols());
  out << m.topRows(i), m.bottomRows(m.rows() - 1 - i);
  return out;
}

Eigen::MatrixXd without_row_and_column(const Eigen::MatrixXd& m, Eigen::Index i) {
  const Eigen::Index after = m.rows() - 1 - i;
  Eigen::MatrixXd out(m.rows() - 1, m.cols() - 1);
  out << m.topLeftCorner(i, i), m.topRightCorner(i, after), m.bottomLeftCorner(after, i),
      m.bottomRightCorner(after, after);
  return out;
}

}  // namespace

void validate(const KccaOptions& options) {
  if (!(options.kappa > 0.0) || !std::isfinite(options.kappa))
    throw InvalidArgument("kappa must be > 0 and finite, got " + show(options.kappa) +
                          ": without regularisation the Gaussian Gram matrices are invertible and the "
                          "canonical correlation is 1 for any data, even independent views");
  check_width(options.width_x, "width_x");
  check_width(options.width_y, "width_y");
  if (options.n_components < 1)
    throw InvalidArgument("n_components must be >= 1, got " + std::to_string(options.n_components));
}

KccaModel fit_kcca(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, const KccaOptions& options) {
  validate(options);
  check_paired_views(x, y, 3, "fit_kcca");
  KernelStorage own;
  KernelStorage& kernels = kernel_storage(x.rows(), own);
  const double width_x = training_kernel(x, options.width_x, kernels, kernels.x);
  const double width_y = training_kernel(y, options.width_y, kernels, kernels.y);
  return fit_from_grams(x, y, kernels.x, kernels.y, width_x, width_y, options);
}

CanonicalVariates transform(const KccaModel& model, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  check_paired_views(x, y, 1, "transform");
  check_columns_match(x, model.x_train, "x");
  check_columns_match(y, model.y_train, "y");
  CanonicalVariates variates;
  variates.u = variates_of(x, model.x_train, model.width_x, model.centring_x, model.alpha);
  variates.v = variates_of(y, model.y_train, model.width_y, model.centring_y, model.beta);
  return variates;
}

Eigen::MatrixXd transform_x(const KccaModel& model, const Eigen::MatrixXd& x) {
  if (x.rows() < 1) throw InvalidArgument("transform_x: at least one sample needed");
  require_finite(x, "transform_x: x");
  check_columns_match(x, model.x_train, "x");
  return variates_of(x, model.x_train, model.width_x, model.centring_x, model.alpha);
}

Eigen::VectorXd columnwise_pearson(const Eigen::MatrixXd& u, const Eigen::MatrixXd& v) {
  require_shape(v, u.rows(), u.cols(), "v");
  const Eigen::MatrixXd du = u.rowwise() - u.colwise().mean();
  const Eigen::MatrixXd dv = v.rowwise() - v.colwise().mean();
  Eigen::VectorXd r(u.cols());
  for (Eigen::Index k = 0; k < u.cols(); ++k) {
    const double scale = du.col(k).norm() * dv.col(k).norm();
    r(k) = scale > 0.0 ? du.col(k).dot(dv.col(k)) / scale : 0.0;
  }
  return r;
}

Eigen::VectorXd heldout_correlation(const KccaModel& model, const Eigen::MatrixXd& x_test,
                                    const Eigen::MatrixXd& y_test) {
  check_paired_views(x_test, y_test, 3, "heldout_correlation");
  const CanonicalVariates variates = transform(model, x_test, y_test);
  return columnwise_pearson(variates.u, variates.v);
}

Eigen::VectorXd loo_correlation(const KccaModel& model) {
  const Eigen::Index n = model.n_samples();
  const int m = model.options.n_components;
  if (n < 4 || m > n - 2)
    throw InvalidArgument("loo_correlation needs n >= 4 and n_components <= n - 2 (n = " + std::to_string(n) +
                          ", n_components = " + std::to_string(m) + ")");
  // Kernels once, with the full model's widths, so every refit differs only by sample i.
  const Eigen::MatrixXd gram_x = gaussian_kernel(model.x_train, model.x_train, model.width_x);
  const Eigen::MatrixXd gram_y = gaussian_kernel(model.y_train, model.y_train, model.width_y);
  Eigen::MatrixXd left_out_u(n, m), left_out_v(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::MatrixXd refit_gram_x = without_row_and_column(gram_x, i);
    Eigen::MatrixXd refit_gram_y = without_row_and_column(gram_y, i);
    const KccaModel refit = fit_from_grams(without_row(model.x_train, i), without_row(model.y_train, i),
                                           refit_gram_x, refit_gram_y, model.width_x, model.width_y, model.options);
    // K(i, others), centred with the refit's statistics: sample i as new data.
    const Eigen::RowVectorXd row_x = without_row(gram_x.col(i), i).transpose();
    const Eigen::RowVectorXd row_y = without_row(gram_y.col(i), i).transpose();
    const Eigen::RowVectorXd u = centre_test_gram(row_x, refit.centring_x) * refit.alpha;
    const Eigen::RowVectorXd v = centre_test_gram(row_y, refit.centring_y) * refit.beta;
    // A component's sign is arbitrary (flipping α and β together keeps ρ): align each
    // refit with the full model on the n − 1 samples they share.
    const Eigen::MatrixXd full_u = without_row(model.train_u, i);
    const Eigen::MatrixXd full_v = without_row(model.train_v, i);
    for (int k = 0; k < m; ++k) {
      const double agreement = refit.train_u.col(k).dot(full_u.col(k)) + refit.train_v.col(k).dot(full_v.col(k));
      const double sign = agreement < 0.0 ? -1.0 : 1.0;
      left_out_u(i, k) = sign * u(k);
      left_out_v(i, k) = sign * v(k);
    }
  }
  return columnwise_pearson(left_out_u, left_out_v);
}

}  // namespace pi2kcca
