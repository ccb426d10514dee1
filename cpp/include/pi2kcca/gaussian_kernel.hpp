#pragma once
// Gaussian kernel matrices for KCCA (paper §3.2): k(a, b) = exp(−‖a − b‖² / (2σ²)),
// the median-heuristic width, and centring in feature space (K̃ = HKH, H = I − 11ᵀ/n)
// for training and for new samples. Samples are rows.
#include <Eigen/Core>
#include <string>

namespace pi2kcca {

/// Widths a kernel may have: within these, width² and 1/width² are normal doubles, so
/// the kernel is 1 on the diagonal and in [0, 1] elsewhere (a width of 1e-300 squares to
/// 0 and gives 0/0 = NaN on the diagonal).
inline constexpr double min_kernel_width = 1e-150;
inline constexpr double max_kernel_width = 1e150;

/// Throws InvalidArgument naming `what` unless width is in [min_kernel_width, max_kernel_width].
void check_kernel_width(double width, const std::string& what);

/// Squared Euclidean distances between the rows of `a` (na × p) and of `b` (nb × p),
/// from coordinate differences (no cancellation for nearby samples).
Eigen::MatrixXd pairwise_squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
/// The same into `out`, resized to na × nb (its storage reused when it has that size).
void pairwise_squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& out);

/// Median heuristic: σ = the median of the n(n−1)/2 pairwise Euclidean distances between
/// distinct rows of `x` (for an even count, the mean of the two middle values, as
/// numpy.median). Throws InvalidArgument when that median is 0 (most pairs coincide) or x
/// holds NaN or inf. One-dimensional samples (one column) are sorted and their pairwise
/// differences selected from without the n × n matrix, with the same result bit for bit.
double median_heuristic_width(const Eigen::MatrixXd& x);

/// The same from the symmetric matrix of squared distances within one set of samples.
double median_distance(const Eigen::MatrixXd& squared_distances);

/// Gram matrix K(a, b) with entries exp(−‖a_i − b_j‖² / (2 width²)); width within
/// [min_kernel_width, max_kernel_width] (a median width outside: the samples' values are
/// too small or too large).
Eigen::MatrixXd gaussian_kernel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double width);

/// The same from precomputed squared distances (pass an rvalue to reuse its storage).
Eigen::MatrixXd gaussian_of_squared_distances(Eigen::MatrixXd squared_distances, double width);

/// K(x, x) for one-dimensional samples x (n values) into `gram`: gaussian_kernel(x, x, width)
/// with each exponential evaluated once for the pairs (i, j) and (j, i), every one by
/// Eigen's vectorised exp, so that gram is exactly symmetric and costs half the
/// exponentials (gaussian_kernel's entries may differ in the last bit, where its one pass
/// meets an unaligned start or a tail). `packed` is scratch of about n(n + 1)/2 values
/// (its storage reused when it has that size).
void gaussian_gram_of_values(const Eigen::Ref<const Eigen::VectorXd>& x, double width, Eigen::ArrayXd& packed,
                             Eigen::MatrixXd& gram);

/// What centring needs from the training Gram matrix K (n × n, symmetric).
struct KernelCentring {
  Eigen::RowVectorXd column_means;  ///< 1ᵀK / n
  double grand_mean = 0.0;          ///< 1ᵀK1 / n²
};

/// Column means and grand mean of a symmetric training Gram matrix.
KernelCentring centring_of(const Eigen::MatrixXd& train_gram);

/// K̃ = HKH for the training Gram matrix itself (pass an rvalue to reuse its storage).
Eigen::MatrixXd centre_train_gram(Eigen::MatrixXd train_gram, const KernelCentring& c);

/// Centres K(new, train) (t × n) with the training statistics, so that its rows are the
/// feature-space inner products of the new samples with the training samples after both
/// are centred on the training mean:
/// K̃_ij = K_ij − (row mean of K(new, train))_i − (training column mean)_j + grand mean.
Eigen::MatrixXd centre_test_gram(const Eigen::MatrixXd& test_gram, const KernelCentring& c);

}  // namespace pi2kcca
