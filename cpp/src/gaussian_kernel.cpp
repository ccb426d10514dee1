// Gaussian kernels and their centring (paper §3.2; docs/design.md §2 "KCCA").
#include "pi2kcca/gaussian_kernel.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "pi2kcca/checks.hpp"

namespace pi2kcca {

void pairwise_squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::MatrixXd& d) {
  // Column j of the result is vectorised over the rows of a (contiguous, column-major).
  d.resize(a.rows(), b.rows());
  for (Eigen::Index j = 0; j < b.rows(); ++j) {
    d.col(j).array() = (a.col(0).array() - b(j, 0)).square();
    for (Eigen::Index c = 1; c < a.cols(); ++c) d.col(j).array() += (a.col(c).array() - b(j, c)).square();
  }
}

Eigen::MatrixXd pairwise_squared_distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  Eigen::MatrixXd d;
  pairwise_squared_distances(a, b, d);
  return d;
}

namespace {

// The order statistics of ranks (N − 1)/2 and N/2 (0-based) of the N = n(n − 1)/2 entries
// above the diagonal: the two middle values, equal when N is odd.
struct MiddleValues {
  double lower = 0.0, upper = 0.0;
};

// Floyd–Rivest-style selection, instead of partially sorting a copy of all N entries: a
// random sample of the triangle brackets the middle ranks, a vectorised pass counts the
// entries below and inside the bracket, a second pass copies those inside (about 9 % of
// them), and only these are partially sorted. Exact whatever the sample: when the bracket
// misses a middle rank, the passes are repeated with an unbounded bracket.
MiddleValues middle_of_upper_triangle(const Eigen::MatrixXd& m) {
  const Eigen::Index n = m.rows();
  const std::size_t count = static_cast<std::size_t>(n * (n - 1) / 2);
  const std::size_t lower_rank = (count - 1) / 2, upper_rank = count / 2;
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  // Below a few sample sizes, bracketing costs more than it saves: copy every entry.
  constexpr int kSample = 2048;
  if (count > 4 * static_cast<std::size_t>(kSample)) {
    // Pairs drawn uniformly (with replacement, from a fixed seed): then a sample rank's
    // population rank is binomial whatever the data. A strided sample is not: it holds
    // the later samples' pairs more often, and in 10-D data a few samples far from the
    // rest shift every one of their distances.
    std::mt19937 rng(20240607);
    std::uniform_int_distribution<Eigen::Index> pick(0, n - 1);
    std::vector<double> sample;
    sample.reserve(kSample);
    while (static_cast<int>(sample.size()) < kSample) {
      const Eigen::Index i = pick(rng), j = pick(rng);
      if (i != j) sample.push_back(m(std::min(i, j), std::max(i, j)));
    }
    // A sample rank's population rank is binomial with sd ≤ √s/2: ±2√s sample ranks is
    // ±4 sd.
    const double s = kSample;
    const double margin = 2.0 * std::sqrt(s);
    const auto sample_value = [&](std::size_t rank, double shift) {
      const double at = static_cast<double>(rank) / static_cast<double>(count) * s + shift;
      const auto position = sample.begin() + static_cast<std::ptrdiff_t>(std::clamp(at, 0.0, s - 1.0));
      std::nth_element(sample.begin(), position, sample.end());
      return *position;
    };
    low = sample_value(lower_rank, -margin);
    high = sample_value(upper_rank, margin);
  }
  std::vector<double> inside;
  for (;;) {
    // Count first (branch-free, so it vectorises), then copy only if the bracket holds
    // both middle ranks; the copy is branch-free too, into a buffer of the counted size
    // plus one slot that absorbs the writes of entries outside.
    std::size_t below = 0, within = 0;
    for (Eigen::Index j = 1; j < n; ++j) {
      const double* column = m.col(j).data();
      for (Eigen::Index i = 0; i < j; ++i) {
        below += column[i] < low;
        within += (column[i] >= low) & (column[i] <= high);
      }
    }
    if (below > lower_rank || below + within <= upper_rank) {
      low = -std::numeric_limits<double>::infinity();
      high = std::numeric_limits<double>::infinity();
      continue;
    }
    inside.resize(within + 1);
    double* out = inside.data();
    std::size_t kept = 0;
    for (Eigen::Index j = 1; j < n; ++j) {
      const double* column = m.col(j).data();
      for (Eigen::Index i = 0; i < j; ++i) {
        out[kept] = column[i];
        kept += (column[i] >= low) & (column[i] <= high);
      }
    }
    inside.pop_back();
    const auto upper = inside.begin() + static_cast<std::ptrdiff_t>(upper_rank - below);
    std::nth_element(inside.begin(), upper, inside.end());
    // Partitioned: the entries before `upper` are the smaller ones, so for an even count
    // the lower middle value is their maximum.
    return {lower_rank == upper_rank ? *upper : *std::max_element(inside.begin(), upper), *upper};
  }
}

// Pairs (i < j) of the ascending values s whose difference fl(s_j − s_i) is at most t.
// fl(s_j − s_i) grows with j and falls with i (rounding is monotone), so for each j the
// pairs form a run i ∈ [first, j) whose start only moves forward: two pointers, O(n).
std::size_t pairs_at_most(const std::vector<double>& s, double t) {
  std::size_t count = 0, first = 0;
  for (std::size_t j = 1; j < s.size(); ++j) {
    while (s[j] - s[first] > t) ++first;
    count += j - first;
  }
  return count;
}

// The bit patterns of non-negative doubles are ordered as the values: bisecting them
// finds any value in at most 64 steps, whatever the data's scale.
std::uint64_t bits_of(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}
double value_of(std::uint64_t bits) {
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

// MiddleValues of one-dimensional samples without the n × n matrix: sorted, the n(n − 1)/2
// distances |x_i − x_j| are the differences fl(s_j − s_i) of the sorted values s, the same
// doubles as the matrix's (fl(a − b) = −fl(b − a)), and their squares are its entries. The
// middle ranks are bracketed by bisection on the difference, counting pairs in O(n) per
// step, until at most a few n differences remain inside; those are copied and partially
// sorted, as middle_of_upper_triangle does with its bracket. Squaring is monotone, so the
// middle squared distances are the squares of the middle differences, bit for bit.
MiddleValues middle_of_sorted_differences(std::vector<double> s) {
  std::sort(s.begin(), s.end());
  const std::size_t n = s.size(), count = n * (n - 1) / 2;
  const std::size_t lower_rank = (count - 1) / 2, upper_rank = count / 2;
  // Invariant: at most lower_rank differences are ≤ low (low = none: −1 as a pattern,
  // below +0) and more than upper_rank are ≤ high.
  std::int64_t low = -1;
  std::uint64_t high = bits_of(std::numeric_limits<double>::infinity());
  std::size_t below = 0, up_to_high = count;
  const std::size_t few = std::max<std::size_t>(4 * n, 256);
  while (up_to_high - below > few && static_cast<std::int64_t>(high) - low > 1) {
    const std::uint64_t middle = static_cast<std::uint64_t>(low + (static_cast<std::int64_t>(high) - low) / 2);
    const std::size_t at_most = pairs_at_most(s, value_of(middle));
    if (at_most > upper_rank) {
      high = middle;
      up_to_high = at_most;
    } else if (at_most <= lower_rank) {
      low = static_cast<std::int64_t>(middle);
      below = at_most;
    } else {
      break;  // middle splits the two middle ranks: the bracket already holds few enough
    }
  }
  // Copy the differences in (low, high]: per j the run of i between the two bounds.
  const double low_value = low < 0 ? -1.0 : value_of(static_cast<std::uint64_t>(low));
  const double high_value = value_of(high);
  std::vector<double> inside;
  inside.reserve(up_to_high - below);
  std::size_t after_high = 0, after_low = 0;  // first i with s_j − s_i ≤ high, resp. ≤ low
  for (std::size_t j = 1; j < n; ++j) {
    while (s[j] - s[after_high] > high_value) ++after_high;
    while (after_low < j && s[j] - s[after_low] > low_value) ++after_low;
    for (std::size_t i = after_high; i < after_low; ++i) inside.push_back(s[j] - s[i]);
  }
  const auto upper = inside.begin() + static_cast<std::ptrdiff_t>(upper_rank - below);
  std::nth_element(inside.begin(), upper, inside.end());
  const double lower_difference = lower_rank == upper_rank ? *upper : *std::max_element(inside.begin(), upper);
  return {lower_difference * lower_difference, *upper * *upper};
}

// The median distance from the one or two middle squared distances: the mean of their
// square roots (for an odd count the two are one).
double median_of_middle(const MiddleValues& middle) {
  const double median = 0.5 * (std::sqrt(middle.lower) + std::sqrt(middle.upper));
  if (!(median > 0.0))
    throw InvalidArgument(
        "the median pairwise distance of the samples is 0 (most pairs coincide); give the "
        "kernel width explicitly");
  return median;
}

void require_two_samples(Eigen::Index n) {
  if (n < 2) throw InvalidArgument("the median heuristic needs at least 2 samples, got " + std::to_string(n));
}

}  // namespace

double median_distance(const Eigen::MatrixXd& squared_distances) {
  // The median of squared distances is the square of the median distance (monotone map),
  // so select on squared values and take square roots of the one or two middle ones (for
  // an even count their mean, as numpy.median).
  require_two_samples(squared_distances.rows());
  return median_of_middle(middle_of_upper_triangle(squared_distances));
}

double median_heuristic_width(const Eigen::MatrixXd& x) {
  require_two_samples(x.rows());
  require_finite(x, "the median heuristic's samples");  // NaN has no place in a sort
  if (x.cols() == 1)
    return median_of_middle(middle_of_sorted_differences(std::vector<double>(x.data(), x.data() + x.rows())));
  return median_distance(pairwise_squared_distances(x, x));
}

void check_kernel_width(double width, const std::string& what) {
  if (!(width >= min_kernel_width && width <= max_kernel_width))
    throw InvalidArgument(what + " must be within [" + show(min_kernel_width) + ", " + show(max_kernel_width) +
                          "], got " + show(width));
}

namespace {

// −1/(2 width²), the factor of the squared distance in the kernel's exponent.
double exponent_scale(double width) {
  check_kernel_width(width, "kernel width (the samples' values are too small or too large)");
  return -0.5 / (width * width);
}

}  // namespace

Eigen::MatrixXd gaussian_of_squared_distances(Eigen::MatrixXd squared_distances, double width) {
  const double scale = exponent_scale(width);
  // In place: n × n temporaries cost page faults.
  squared_distances.array() = (scale * squared_distances.array()).exp();
  return squared_distances;
}

void gaussian_gram_of_values(const Eigen::Ref<const Eigen::VectorXd>& x, double width, Eigen::ArrayXd& packed,
                             Eigen::MatrixXd& gram) {
  const double scale = exponent_scale(width);
  const Eigen::Index n = x.size();
  // The upper triangle, column by column, in one contiguous run that starts at a 64-byte
  // boundary and is padded to whole 64-byte blocks: Eigen's vectorised exponential then
  // serves every entry. (Eigen rounds an unaligned head or a tail with the scalar exp,
  // which differs in the last bit; the library's Eigen alignment is 16 bytes.)
  constexpr Eigen::Index kBlockDoubles = 64 / sizeof(double);
  const Eigen::Index upper = n * (n + 1) / 2;
  const Eigen::Index padded = (upper + kBlockDoubles - 1) / kBlockDoubles * kBlockDoubles;
  packed.resize(padded + kBlockDoubles);
  const auto address = reinterpret_cast<std::uintptr_t>(packed.data());
  const auto skip = static_cast<Eigen::Index>((64 - address % 64) % 64 / sizeof(double));
  Eigen::Map<Eigen::ArrayXd> run(packed.data() + skip, padded);
  for (Eigen::Index j = 0, at = 0; j < n; at += ++j)
    run.segment(at, j + 1) = scale * (x.head(j + 1).array() - x(j)).square();
  run.tail(padded - upper).setZero();
  run = run.exp();
  gram.resize(n, n);
  for (Eigen::Index j = 0, at = 0; j < n; at += ++j) gram.col(j).head(j + 1) = run.segment(at, j + 1).matrix();
  // The lower triangle by blocks, so that the transposed reads stay in cache.
  constexpr Eigen::Index kBlock = 16;
  for (Eigen::Index jb = 0; jb < n; jb += kBlock)
    for (Eigen::Index ib = jb; ib < n; ib += kBlock)
      for (Eigen::Index j = jb; j < std::min(n, jb + kBlock); ++j)
        for (Eigen::Index i = std::max(ib, j + 1); i < std::min(n, ib + kBlock); ++i) gram(i, j) = gram(j, i);
}

Eigen::MatrixXd gaussian_kernel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double width) {
  return gaussian_of_squared_distances(pairwise_squared_distances(a, b), width);
}

KernelCentring centring_of(const Eigen::MatrixXd& train_gram) {
  KernelCentring c;
  c.column_means = train_gram.colwise().mean();
  c.grand_mean = c.column_means.mean();
  return c;
}

Eigen::MatrixXd centre_train_gram(Eigen::MatrixXd train_gram, const KernelCentring& c) {
  // HKH = K − 1mᵀ − m1ᵀ + ḡ11ᵀ with m the column means (K symmetric: rows have the same);
  // coefficient-wise, so safe in place.
  train_gram.array() = (train_gram.array().rowwise() - (c.column_means.array() - c.grand_mean)).colwise() -
                       c.column_means.transpose().array();
  return train_gram;
}

Eigen::MatrixXd centre_test_gram(const Eigen::MatrixXd& test_gram, const KernelCentring& c) {
  const Eigen::VectorXd row_means = test_gram.rowwise().mean();
  return ((test_gram.array().rowwise() - (c.column_means.array() - c.grand_mean)).colwise() -
          row_means.array())
      .matrix();
}

}  // namespace pi2kcca
