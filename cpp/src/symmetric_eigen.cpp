#include "pi2kcca/symmetric_eigen.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#ifdef __AVX__
#include <immintrin.h>
#endif

#include "fixed_dofs.hpp"
#include "packets.hpp"
#include "qr_chains.hpp"
#include "pi2kcca/errors.hpp"
#include "tridiagonal_eigenvectors.hpp"
#include "wide_vector_clones.hpp"

namespace pi2kcca {
namespace detail {
namespace {
std::atomic<bool> one_by_one_asked{false};
}  // namespace

bool chains_one_by_one() { return one_by_one_asked.load(std::memory_order_relaxed); }
void rotate_chains_one_by_one(bool one_by_one) { one_by_one_asked.store(one_by_one, std::memory_order_relaxed); }
}  // namespace detail

namespace {

// Up to this size T's eigenvectors are rotated along the QR chain, where the rotations of
// columns this short hide in the chain's latency, and vectors() only turns them back by the
// reflectors; above it only the asked-for ones come, by inverse iteration, which needs no
// rotations of all n columns. Measured (docs/design.md §6): rotated, PI²-CMA's 10 × 10
// clamps take about 0.45 µs less each (a 100-update UR5 run 6 % faster), and pi2-coupled's
// 60 × 60 ones more (its run 13 % slower), so those keep inverse iteration.
constexpr Eigen::Index rotated_up_to = 16;

// A vector of m doubles in place.
Eigen::Map<const Eigen::VectorXd> column(const double* data, Eigen::Index m) { return {data, m}; }

// The column loops below start at a row index divisible by 4 (the first row the step
// needs, rounded down) and run to the end of columns padded with zero rows to a multiple
// of 4, with the vectors zero in the rows added: every loop's length is then a multiple
// of 4, without the scalar remainder loops that at these lengths cost about as much as
// the arithmetic.
Eigen::Index aligned_start(Eigen::Index first) { return first & ~Eigen::Index(3); }

// Step k's Householder reflector H = I − β v vᵀ, which maps A(k+1:, k) onto α e₁
// (sub[k] = α): v is kept in A(k+1:, k) and copied into `v` (zero from aligned_start(k + 1)
// to row k). Returns β, 0 for a zero column (H = I, v = 0).
// (Inlined into each step as it was into the one reduction loop before the steps were taken
// one at a time: out of line, GCC compiled its norm of 2 or 3 entries (a 3 × 3 or 4 × 4)
// with another fusion of its multiply-adds, and changed those eigenvalues' last bits.)
[[gnu::always_inline]] inline double reflector(Eigen::MatrixXd& a, Eigen::Index k, Eigen::VectorXd& sub, double* __restrict v) {
  const Eigen::Index n = a.cols(), m = n - k - 1;
  double* x = a.col(k).data() + k + 1;
  for (Eigen::Index i = aligned_start(k + 1); i <= k; ++i) v[i] = 0.0;
  const double norm = std::sqrt(column(x, m).squaredNorm());
  if (norm == 0.0) {
    sub[k] = 0.0;
    for (Eigen::Index i = k + 1; i < n; ++i) v[i] = 0.0;
    return 0.0;
  }
  const double alpha = x[0] > 0.0 ? -norm : norm;
  // vᵀv = 2‖x‖(‖x‖ + |x₀|) for v = x − α e₁.
  const double b = 1.0 / (norm * (norm + std::abs(x[0])));
  x[0] -= alpha;
  sub[k] = alpha;
  for (Eigen::Index i = k + 1; i < n; ++i) v[i] = a(i, k);
  return b;
}

using packets::load;
using packets::Packet;
using packets::store;
using packets::WidePacket;

// Rows [i0, i0 + 4P) of columns [first, end): A ← A − v wᵀ − w vᵀ (this step's update), and
// of the updated entries p = Σ_j A(:, j) s_j (s = β v of the next step), with those rows
// of v, w and p in registers: each entry is loaded and stored once for both (two sums of
// alternate columns, so that the additions into p do not wait on each other).
template <typename V, int P>
void update_and_multiply(Eigen::MatrixXd& a, Eigen::Index i0, Eigen::Index first, Eigen::Index end,
                         const double* __restrict v, const double* __restrict w, const double* __restrict s,
                         double* __restrict p) {
  constexpr int lanes = sizeof(V) / sizeof(double);
  V vr[P], wr[P], sum0[P], sum1[P];
  for (int q = 0; q < P; ++q) {
    vr[q] = load<V>(v + i0 + lanes * q);
    wr[q] = load<V>(w + i0 + lanes * q);
    sum0[q] = sum1[q] = V{};
  }
  Eigen::Index j = first;
  for (; j + 1 < end; j += 2) {
    double* c0 = a.col(j).data() + i0;
    double* c1 = a.col(j + 1).data() + i0;
    const double w0 = w[j], v0 = v[j], s0 = s[j], w1 = w[j + 1], v1 = v[j + 1], s1 = s[j + 1];
    for (int q = 0; q < P; ++q) {
      const V x0 = load<V>(c0 + lanes * q) - (w0 * vr[q] + v0 * wr[q]);
      const V x1 = load<V>(c1 + lanes * q) - (w1 * vr[q] + v1 * wr[q]);
      store(c0 + lanes * q, x0);
      store(c1 + lanes * q, x1);
      sum0[q] += x0 * s0;
      sum1[q] += x1 * s1;
    }
  }
  if (j < end) {
    double* c0 = a.col(j).data() + i0;
    const double w0 = w[j], v0 = v[j], s0 = s[j];
    for (int q = 0; q < P; ++q) {
      const V x0 = load<V>(c0 + lanes * q) - (w0 * vr[q] + v0 * wr[q]);
      store(c0 + lanes * q, x0);
      sum0[q] += x0 * s0;
    }
  }
  for (int q = 0; q < P; ++q) store(p + i0 + lanes * q, sum0[q] + sum1[q]);
}

// update_and_multiply over rows [start, rows) (a multiple of 4 long) in blocks of 8: two
// packets of 4, or where Wide (AVX-512) one of 8, whose lanes compute the same (each row's
// entries and sums are its own).
template <bool Wide>
void update_and_multiply(Eigen::MatrixXd& a, Eigen::Index start, Eigen::Index first, Eigen::Index end,
                         const double* v, const double* w, const double* s, double* p) {
  Eigen::Index i0 = start;
  for (; i0 + 8 <= a.rows(); i0 += 8) {
    if constexpr (Wide)
      update_and_multiply<WidePacket, 1>(a, i0, first, end, v, w, s, p);
    else
      update_and_multiply<Packet, 2>(a, i0, first, end, v, w, s, p);
  }
  if (i0 < a.rows()) update_and_multiply<Packet, 1>(a, i0, first, end, v, w, s, p);
}

// Householder reduction A = Q T Qᵀ (GVL 8.3.1). Step k reflects A(k+1:, k) onto α e₁ with
// H = I − β v vᵀ and updates the trailing block as A ← A − v wᵀ − w vᵀ with p = β A v,
// w = p − (β pᵀv / 2) v, on both triangles (the rows added above the block are entries
// above the diagonal that no later step reads). v is kept in A(k+1:, k), β in `beta`. The
// update of step k and the product p of step k + 1 are one pass over the trailing columns:
// column k + 1 is updated first and gives step k + 1's reflector, the others are updated
// and multiplied by it while in registers. The steps are taken one at a time (step()), so
// that several matrices' reductions can take theirs in turn (tridiagonalize_each).
template <bool Wide>
class Reduction {
 public:
  // `work`: 5 · a.rows() zeros, the reduction's own until it is done.
  Reduction(Eigen::MatrixXd& a, Eigen::VectorXd& diag, Eigen::VectorXd& sub, Eigen::VectorXd& beta, double* work)
      : a_(a), diag_(diag), sub_(sub), beta_(beta), n_(a.cols()), rows_(a.rows()), v_(work), next_(work + rows_),
        w_(work + 2 * rows_), s_(work + 3 * rows_), p_(work + 4 * rows_) {
    if (n_ < 3) {
      diag_ = a_.diagonal();
      if (n_ == 2) sub_[0] = a_(1, 0);
      return;
    }
    // Step 0's product alone (v = w = 0: the update changes nothing).
    b_ = reflector(a_, 0, sub_, next_);
    for (Eigen::Index j = 1; j < n_; ++j) s_[j] = b_ * next_[j];
    update_and_multiply<Wide>(a_, 0, 1, n_, v_, w_, s_, p_);
  }

  // Step k (the next); false once T is complete.
  bool step() {
    const Eigen::Index k = k_, n = n_, rows = rows_;
    if (n < 3 || done_) return false;
    if (k + 2 >= n) {
      diag_ = a_.diagonal();
      sub_[n - 2] = a_(n - 1, n - 2);
      done_ = true;
      return false;
    }
    std::swap(v_, next_);
    const double* v = v_;
    beta_[k] = b_;
    const Eigen::Index start = aligned_start(k + 1);
    // The restrict pointers' blocks end before p and column k + 1 are accessed otherwise.
    {
      double* __restrict wp = w_;
      const double* __restrict pp = p_;
      for (Eigen::Index i = start; i <= k; ++i) wp[i] = 0.0;
      const double half = 0.5 * b_ * column(pp + k + 1, n - k - 1).dot(column(v + k + 1, n - k - 1));
      for (Eigen::Index i = k + 1; i < n; ++i) wp[i] = pp[i] - half * v[i];
    }
    // Column k + 1 first: it gives the next step's reflector.
    {
      double* __restrict col = a_.col(k + 1).data();
      const double* __restrict wp = w_;
      const double wj = wp[k + 1], vj = v[k + 1];
      for (Eigen::Index i = start; i < rows; i += 4)
        for (int l = 0; l < 4; ++l) col[i + l] -= wj * v[i + l] + vj * wp[i + l];
    }
    if (k + 3 < n) {
      b_ = reflector(a_, k + 1, sub_, next_);
      for (Eigen::Index j = k + 2; j < n; ++j) s_[j] = b_ * next_[j];
    } else {
      for (Eigen::Index j = k + 2; j < n; ++j) s_[j] = 0.0;
    }
    update_and_multiply<Wide>(a_, start, k + 2, n, v, w_, s_, p_);
    ++k_;
    return true;
  }

 private:
  Eigen::MatrixXd& a_;
  Eigen::VectorXd &diag_, &sub_, &beta_;
  Eigen::Index n_, rows_, k_ = 0;
  bool done_ = false;
  double* v_;
  double* next_;
  double *w_, *s_, *p_;
  double b_ = 0.0;
};

// What one reduction works on: A (reduced in place) and T's diagonal, off-diagonal and β.
struct ReductionOf {
  Eigen::MatrixXd* a;
  Eigen::VectorXd *diag, *sub, *beta;
};

// The reductions of several matrices, one step of each in turn: each step is a chain of a
// square root and divisions (the reflector) and of sums (pᵀv), which for a 10 × 10 leaves
// the CPU waiting; the matrices' chains are independent, so the CPU overlaps them.
template <bool Wide>
void tridiagonalize_each(const std::vector<ReductionOf>& matrices) {
  std::size_t size = 0;
  for (const ReductionOf& m : matrices) size += 5 * static_cast<std::size_t>(m.a->rows());
  std::vector<double> work(size, 0.0);  // every reduction's work vectors, one allocation
  std::vector<Reduction<Wide>> reductions;
  reductions.reserve(matrices.size());
  double* next_work = work.data();
  for (const ReductionOf& m : matrices) {
    reductions.emplace_back(*m.a, *m.diag, *m.sub, *m.beta, next_work);
    next_work += 5 * m.a->rows();
  }
  for (bool busy = true; busy;) {
    busy = false;
    for (Reduction<Wide>& r : reductions) busy = r.step() || busy;
  }
}

#ifdef PI2KCCA_HAS_WIDE_VECTORS
// The reductions in AVX-512's 8 lanes: their loops are element by element, the same
// operations whichever lanes hold them (docs/design.md §6).
PI2KCCA_WIDE_VECTOR_TARGET [[gnu::flatten]] void tridiagonalize_each_wide(const std::vector<ReductionOf>& matrices) {
  tridiagonalize_each<true>(matrices);
}
#endif

// tridiagonalize_each in the widest vectors the CPU has.
void tridiagonalize_each_widest(const std::vector<ReductionOf>& matrices) {
#ifdef PI2KCCA_HAS_WIDE_VECTORS
  if (detail::wide_vectors()) return tridiagonalize_each_wide(matrices);
#endif
  tridiagonalize_each<false>(matrices);
}

double horizontal_sum(Packet x) { return (x[0] + x[1]) + (x[2] + x[3]); }

// c ← c − β (vᵀc) v for C columns c at once (v loaded once for them), over a length
// divisible by 4; two partial sums per column, so that the additions do not wait on each
// other.
template <int C>
void reflect(const double* v, double beta, double* const (&c)[C], Eigen::Index length) {
  Packet sum0[C], sum1[C];
  for (int q = 0; q < C; ++q) sum0[q] = sum1[q] = Packet{};
  Eigen::Index i = 0;
  for (; i + 8 <= length; i += 8) {
    const Packet v0 = load(v + i), v1 = load(v + i + 4);
    for (int q = 0; q < C; ++q) {
      sum0[q] += v0 * load(c[q] + i);
      sum1[q] += v1 * load(c[q] + i + 4);
    }
  }
  if (i < length) {
    const Packet v0 = load(v + i);
    for (int q = 0; q < C; ++q) sum0[q] += v0 * load(c[q] + i);
  }
  double y[C];
  for (int q = 0; q < C; ++q) y[q] = beta * horizontal_sum(sum0[q] + sum1[q]);
  for (i = 0; i < length; i += 4) {
    const Packet v0 = load(v + i);
    for (int q = 0; q < C; ++q) store(c[q] + i, load(c[q] + i) - y[q] * v0);
  }
}

// X ← Q X = H₀ H₁ … H_{n−3} X (the last reflector first), four columns at a time: each
// column gets −β (vᵀx) v from each reflector. X has the padded rows, zero.
void apply_reflectors(const Eigen::MatrixXd& a, const Eigen::VectorXd& beta, Eigen::Map<Eigen::MatrixXd>& x) {
  const Eigen::Index n = a.cols(), rows = a.rows(), k_cols = x.cols();
  thread_local std::vector<double> vbuf;  // (kept for the next call: one allocation fewer a clamp)
  vbuf.assign(static_cast<std::size_t>(rows), 0.0);
  for (Eigen::Index k = n - 3; k >= 0; --k) {
    if (beta[k] == 0.0) continue;
    const Eigen::Index start = aligned_start(k + 1), length = rows - start;
    double* __restrict vp = vbuf.data();
    for (Eigen::Index i = start; i <= k; ++i) vp[i] = 0.0;
    for (Eigen::Index i = k + 1; i < n; ++i) vp[i] = a(i, k);
    Eigen::Index j = 0;
    for (; j + 3 < k_cols; j += 4) {
      double* const four[4] = {x.col(j).data() + start, x.col(j + 1).data() + start, x.col(j + 2).data() + start,
                               x.col(j + 3).data() + start};
      reflect<4>(vp + start, beta[k], four, length);
    }
    if (j + 1 < k_cols) {
      double* const pair[2] = {x.col(j).data() + start, x.col(j + 1).data() + start};
      reflect<2>(vp + start, beta[k], pair, length);
      j += 2;
    }
    if (j < k_cols) {
      double* const one[1] = {x.col(j).data() + start};
      reflect<1>(vp + start, beta[k], one, length);
    }
  }
}

// A QR step's bulge being chased down the unreduced block [lo, hi] of T (GVL 8.3.2; T's
// eigenvectors too where `chase` is given them): the next rotation, on (k, k+1), turns the bulge z against x. It also
// carries d[k] and e[k], which the rotation before wrote, so that its chain of dependent
// operations never waits for a store to be read back.
struct Bulge {
  Eigen::Index k;
  double x, z, z2, dk, ek;
};

Bulge start_bulge(const double* d, const double* e, Eigen::Index lo, double shift) {
  return {lo, d[lo] - shift, e[lo], e[lo] * e[lo], d[lo], e[lo]};
}

// One rotation G on (k, k+1) with c = x/r, s = −z/r (r = √(x² + z²)): T ← Gᵀ T G moves the
// bulge one row down. The rotations form a chain, so T's entries are updated from x², xz,
// z² and q = 1/r² (c² = x²q, cs = −xzq, s² = z²q) and the next bulge's square from z²
// too: along the chain one division per rotation, the square root (for the next bulge and
// the new off-diagonal entry) beside it. False once the step is done. Inlined, so that two
// steps' chains interleave (run_step, iterate_together).
//
// `vectors`, if not null, holds T's eigenvectors so far as columns of `stride` rows (a multiple of
// 4), which the rotation turns too: Z ← Z G, G = [c s; −s c] on columns (k, k+1). Those
// loops do not feed the chain, so they run in its latency.
[[gnu::always_inline]] inline bool chase(double* __restrict d, double* __restrict e, Eigen::Index lo, Eigen::Index hi,
                                         Bulge& b, double* __restrict vectors, Eigen::Index stride) {
  const Eigen::Index k = b.k;
  if (k >= hi || b.z == 0.0) return false;
  double x = b.x, z = b.z, z2 = b.z2;
  // x, z scaled by a power of two where their squares would underflow (c, s, c², cs and
  // s² do not change; r does, hence `unscale`).
  double unscale = 1.0;
  if (std::abs(x) + std::abs(z) < 1e-140) {
    x *= 0x1p500;
    z *= 0x1p500;
    z2 = z * z;
    unscale = 0x1p-500;
  }
  const double x2 = x * x, xz = x * z, r2 = x2 + z2;
  const double inv_r2 = 1.0 / r2, r = std::sqrt(r2), inv_r = r * inv_r2;
  const double dk = b.dk, dk1 = d[k + 1], ek = b.ek;
  // Which multiply-adds are fused (where the CPU has FMA) is pinned, here and in the
  // vectors' rotation below, as GCC had chosen them: left to the compiler, the choice
  // depended on the loop the chain was inlined into (in one, the two rotated diagonal
  // entries were vectorised together, unfused), and so did the eigenvalues' last bits.
  const double t = 2.0 * xz * ek;
  const double new_dk1 = inv_r2 * detail::multiply_add(x2, dk1, detail::multiply_add(z2, dk, -t));
  const double new_ek = inv_r2 * detail::multiply_add(x2 - z2, ek, -(xz * (dk - dk1)));
  d[k] = inv_r2 * detail::multiply_add(z2, dk1, detail::multiply_add(x2, dk, t));
  d[k + 1] = new_dk1;
  e[k] = new_ek;
  if (k > lo) e[k - 1] = r * unscale;
  if (k + 1 < hi) {
    const double ek1 = e[k + 1];
    b.z = z * inv_r * ek1;
    b.z2 = (z2 * inv_r2) * (ek1 * ek1);
    b.ek = x * inv_r * ek1;
    e[k + 1] = b.ek;
  }
  if (vectors != nullptr) {
    // c and s of the scaled x, z are those of the unscaled ones.
    const double c = x * inv_r, s = -z * inv_r;
    double* __restrict zk = vectors + k * stride;
    double* __restrict zk1 = zk + stride;
    for (Eigen::Index i = 0; i < stride; ++i) {
      const double left = zk[i], right = zk1[i];
      zk[i] = detail::multiply_add(c, left, -(s * right));
      zk1[i] = detail::multiply_add(s, left, c * right);
    }
  }
  b.x = new_ek;
  b.dk = new_dk1;
  b.k = k + 1;
  return true;
}

// The four chains of a step without eigenvectors, three rows apart (chain q at row
// k − 3q), one rotation of each at once in the 4 lanes of a vector register: the same
// operations as chase's, lane by lane, so the same bits as the chains' rotations one by one
// in order (each touches rows k − 1 … k + 2 only, and reads none that the chains ahead of
// it write in the same round), but one division and one square root for all four. One by
// one, the divisions and square roots were the bound (about 14 cycles a rotation for two
// chains, against 23 for a chain alone: docs/design.md §6). (A pair's two chains in two
// lanes measured no faster: the pairs run on blocks below quad_rows only.)
#ifdef __AVX__
// Four doubles in one register, one a chain, and what chase_four_lanes does with them.
struct FourLanes {
  using V = __m256d;
  // Each lane's entry loaded alone: a 16-byte load across an entry just stored waits for
  // the store to retire (no store forwarding), on the chain.
  static V gather(double* const (&p)[4]) {
    return _mm256_set_m128d(_mm_loadh_pd(_mm_load_sd(p[2]), p[3]), _mm_loadh_pd(_mm_load_sd(p[0]), p[1]));
  }
  static void scatter(double* const (&p)[4], V v) {
    const __m128d low = _mm256_castpd256_pd128(v), high = _mm256_extractf128_pd(v, 1);
    _mm_storel_pd(p[0], low);
    _mm_storeh_pd(p[1], low);
    _mm_storel_pd(p[2], high);
    _mm_storeh_pd(p[3], high);
  }
  static V broadcast(double x) { return _mm256_set1_pd(x); }
  static V sqrt(V x) { return _mm256_sqrt_pd(x); }
  static V abs(V x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
  static V multiply_add(V a, V b, V c) {
#ifdef FP_FAST_FMA
    return _mm256_fmadd_pd(a, b, c);
#else
    return a * b + c;
#endif
  }
  // Every lane's z non-zero and |x| + |z| not so small that the squares underflow (chase
  // scales those).
  static bool ordinary(V x, V z) {
    const V fine = _mm256_and_pd(_mm256_cmp_pd(z, _mm256_setzero_pd(), _CMP_NEQ_OQ),
                                 _mm256_cmp_pd(abs(x) + abs(z), broadcast(1e-140), _CMP_GE_OQ));
    return _mm256_movemask_pd(fine) == 15;
  }
};

// Runs while every chain is inside the block with a rotation ahead of it (chain 0's
// k + 1 < hi, the last chain past the block's first row) and nothing to scale; the rest of
// the step is chase's. bulge[q] is chain q's.
[[gnu::always_inline]] inline void chase_four_lanes(double* __restrict d, double* __restrict e, Eigen::Index lo,
                                                    Eigen::Index hi, Bulge* bulge) {
  constexpr int M = 4;
  using L = FourLanes;
  using V = L::V;
  alignas(32) double lanes[5][M];
  for (int q = 0; q < M; ++q) {
    lanes[0][q] = bulge[q].x;
    lanes[1][q] = bulge[q].z;
    lanes[2][q] = bulge[q].z2;
    lanes[3][q] = bulge[q].dk;
    lanes[4][q] = bulge[q].ek;
  }
  V x, z, z2, dk, ek;
  std::memcpy(&x, lanes[0], sizeof x);
  std::memcpy(&z, lanes[1], sizeof z);
  std::memcpy(&z2, lanes[2], sizeof z2);
  std::memcpy(&dk, lanes[3], sizeof dk);
  std::memcpy(&ek, lanes[4], sizeof ek);
  Eigen::Index k = bulge[0].k;
  while (k + 1 < hi && k - 3 * (M - 1) > lo && L::ordinary(x, z)) {
    double* next_d[M];
    double* next_e[M];
    double* at_d[M];
    double* at_e[M];
    double* above_e[M];
    for (int q = 0; q < M; ++q) {
      const Eigen::Index row = k - 3 * q;
      next_d[q] = d + row + 1;
      next_e[q] = e + row + 1;
      at_d[q] = d + row;
      at_e[q] = e + row;
      above_e[q] = e + row - 1;
    }
    // (No chain writes these entries before it reads them in this round.)
    const V dk1 = L::gather(next_d), ek1 = L::gather(next_e);
    const V x2 = x * x, xz = x * z, r2 = x2 + z2;
    const V inv_r2 = L::broadcast(1.0) / r2, r = L::sqrt(r2), inv_r = r * inv_r2;
    const V t = L::broadcast(2.0) * xz * ek;
    const V new_dk1 = inv_r2 * L::multiply_add(x2, dk1, L::multiply_add(z2, dk, -t));
    const V new_ek = inv_r2 * L::multiply_add(x2 - z2, ek, -(xz * (dk - dk1)));
    const V new_dk = inv_r2 * L::multiply_add(z2, dk1, L::multiply_add(x2, dk, t));
    L::scatter(at_d, new_dk);
    L::scatter(next_d, new_dk1);
    L::scatter(at_e, new_ek);
    L::scatter(above_e, r);
    z = z * inv_r * ek1;
    z2 = (z2 * inv_r2) * (ek1 * ek1);
    ek = x * inv_r * ek1;
    L::scatter(next_e, ek);
    x = new_ek;
    dk = new_dk1;
    ++k;
  }
  std::memcpy(lanes[0], &x, sizeof x);
  std::memcpy(lanes[1], &z, sizeof z);
  std::memcpy(lanes[2], &z2, sizeof z2);
  std::memcpy(lanes[3], &dk, sizeof dk);
  std::memcpy(lanes[4], &ek, sizeof ek);
  // (A chain that has ended before the others, or is not three rows behind the one ahead
  // of it, is where it was: the loop above then ran no round.)
  const Eigen::Index rounds = k - bulge[0].k;
  for (int q = 0; q < M; ++q)
    bulge[q] = {bulge[q].k + rounds, lanes[0][q], lanes[1][q], lanes[2][q], lanes[3][q], lanes[4][q]};
}
#endif

// The Wilkinson shift of the unreduced block ending at hi (the eigenvalue of T's trailing
// 2 × 2 nearer d[hi]) and that 2 × 2's other eigenvalue. `plain_root`: √(g² + off²) from
// the squares where neither can over- or underflow, in place of the C library's hypot,
// which took about 0.6 µs of a 60 × 60 clamp's QR iteration (for the matrices without
// eigenvectors; the smaller ones keep hypot, and their bits).
std::pair<double, double> trailing_shifts(const Eigen::VectorXd& d, const Eigen::VectorXd& e, Eigen::Index hi,
                                          bool plain_root) {
  const double half_gap = 0.5 * (d[hi - 1] - d[hi]);
  const double off = e[hi - 1];
  double near = d[hi], far = d[hi - 1];
  if (half_gap == 0.0) {
    near -= std::abs(off);
    far += std::abs(off);
  } else {
    const double larger = std::max(std::abs(half_gap), std::abs(off));
    const double root = plain_root && larger > 0x1p-500 && larger < 0x1p500 ? std::sqrt(half_gap * half_gap + off * off)
                                                                          : std::hypot(half_gap, off);
    const double denominator = half_gap + (half_gap > 0.0 ? root : -root);
    // off² / denominator without underflowing off², subtracted and added fused (pinned, as
    // in the chain).
    const double ratio = off / denominator;
    near = detail::multiply_add(-off, ratio, near);
    far = detail::multiply_add(off, ratio, far);
  }
  return {near, far};
}

// A QR step in flight on the unreduced block [lo, hi] of T (d, e; T's eigenvectors too
// where `vectors` is given): its chains' bulges and where they run. The loops that drive
// steps keep it in local variables, so that a chain's values stay in registers from one
// rotation to the next.
struct QrStep {
  bool started = false;  // false: T was diagonal, there is no step
  // 1; 2, the second with the trailing 2 × 2's other eigenvalue; or 4, the third and fourth
  // with the first two's shifts again (QrIteration).
  int chains = 1;
  int lead = 0;  // rotations of the first chain before the second starts (3), in a pair's rotate()
  Eigen::Index lo = 0, hi = 0, stride = 0;
  // The shifts: near for chains 0 and 2 (0's bulge is started with the step), far for 1 and 3.
  double near = 0.0, far = 0.0;
  double* d = nullptr;
  double* e = nullptr;
  double* vectors = nullptr;
  Bulge first{}, second{};
};

// The M chains of a step as it runs: chain q's bulge and the rounds of rotations so far.
template <int M>
struct Chains {
  Bulge bulge[M] = {};
  int round = 0;
};

// One round of an M-chain step: chain q's bulge starts at round 3q (the chains ahead of it
// have left the block's first rows by then), then every started chain rotates once, in
// order. False once the step is done.
template <int M>
[[gnu::always_inline]] inline bool rotate_round(const QrStep& s, Chains<M>& c) {
  bool busy = c.round < 3 * (M - 1);
#pragma GCC unroll 4
  for (int q = 0; q < M; ++q) {
    if (q > 0 && c.round == 3 * q) c.bulge[q] = start_bulge(s.d, s.e, s.lo, q % 2 == 1 ? s.far : s.near);
    if (c.round >= 3 * q) busy = chase(s.d, s.e, s.lo, s.hi, c.bulge[q], s.vectors, s.stride) || busy;
  }
  ++c.round;
  return busy;
}

// An M-chain step from where c is to its end: and with four chains without eigenvectors,
// once every chain is under way, their rotations side by side in vector lanes
// (chase_four_lanes) for as long as all are inside the block.
template <int M>
[[gnu::always_inline]] inline void run_chains(const QrStep& s, Chains<M>& c) {
#ifdef __AVX__
  if constexpr (M == 4) {
    if (s.vectors == nullptr && !detail::chains_one_by_one()) {
      while (c.round <= 3 * (M - 1)) rotate_round(s, c);
      chase_four_lanes(s.d, s.e, s.lo, s.hi, c.bulge);
    }
  }
#endif
  while (rotate_round(s, c)) {
  }
}

// A four-chain step, all of it, out of line: of_each's rotate() takes it at once (the same
// rotations in the same order; beside other matrices' steps only the 16 × 16 and smaller
// ones, which take none, are interleaved rotation by rotation), and so the QrStep that the
// small ones' loops carry stays as small as a pair's (a QrStep of four chains' bulges made
// PI²-CMA's clamped update step 1–2 % slower).
[[gnu::noinline]] void run_four_chains(const QrStep& s) {
  Chains<4> c;
  c.bulge[0] = s.first;
  run_chains(s, c);
}

// One rotation of each of the step's chains (of a pair's first alone for its first three
// rotations, after which the second starts; of four chains, the whole step); false once the
// step is done.
[[gnu::always_inline]] inline bool rotate(QrStep& s) {
  if (s.chains == 1) return chase(s.d, s.e, s.lo, s.hi, s.first, s.vectors, s.stride);
  if (s.chains == 4) {
    run_four_chains(s);
    return false;
  }
  if (s.lead < 3) {
    chase(s.d, s.e, s.lo, s.hi, s.first, s.vectors, s.stride);
    if (++s.lead == 3) s.second = start_bulge(s.d, s.e, s.lo, s.far);
    return true;
  }
  const bool ahead = chase(s.d, s.e, s.lo, s.hi, s.first, s.vectors, s.stride);
  return chase(s.d, s.e, s.lo, s.hi, s.second, s.vectors, s.stride) || ahead;
}

}  // namespace

// The implicit QR iteration on T, deflating from the bottom: negligible off-diagonal
// entries are dropped, then QR steps run on the last unreduced block [lo, hi] until it is
// diagonal. One step has the Wilkinson shift. On blocks of four or more rows, a second step
// with the trailing 2 × 2's other eigenvalue follows three rows behind the first: the two
// chains of dependent divisions are independent there (each rotation touches rows k − 1 …
// k + 2 only, and the second step finds the rows it turns final), so they run side by
// side, at about the time of one. Both eigenvalues of the 2 × 2 deflate the block's last
// two rows together, as a Francis double step does. Without eigenvectors (above
// rotated_up_to) and on blocks of at least quad_rows rows, the pair of steps is taken twice
// in one sweep, the four chains three rows apart, the second pair with the same two shifts
// (so that the last two rows converge as after two double steps, without the sweep
// between): the four chains' rotations run in the lanes of one vector register
// (chase_four_lanes), where two chains alone waited on the divider. (With the 2 × 2 above
// the trailing one's eigenvalues for the second pair instead, 164 steps on the bench's
// 60 × 60 clamp inputs against 150, and 4 % more time; docs/design.md §6.) The steps
// themselves are run by the caller (`rotate`), alone or beside other matrices' steps
// (of_each): every matrix gets the same rotations in the same order either way.
class SymmetricEigen::QrIteration {
 public:
  // Blocks from this many rows on take four-chain steps (without eigenvectors).
  static constexpr Eigen::Index quad_rows = 12;

  explicit QrIteration(SymmetricEigen& eig)
      : d_(eig.tridiagonal_values_), n_(eig.n_), hi_(eig.n_ - 1), max_steps_(30L * eig.n_) {
    // T's off-diagonal with the 0 after it: taken over where T itself is not kept (up to
    // rotated_up_to, where vectors() does not need it), else copied.
    if (n_ <= rotated_up_to)
      sub_.swap(eig.off_diagonal_);
    else
      sub_ = eig.off_diagonal_;
    stride_ = eig.reduced_.rows();
    if (n_ <= rotated_up_to) {
      eig.tridiagonal_vectors_ = Eigen::MatrixXd::Identity(stride_, n_);
      vectors_ = eig.tridiagonal_vectors_.data();
    }
  }

  // Deflates and starts the next QR step (not started once T is diagonal). Throws
  // NumericalError after 30 steps per eigenvalue. Inlined into the loop of a matrix alone
  // (its 60 × 60 decomposition then takes 5 % less time); out of line beside others
  // (next_step_of), where it comes between their rotations.
  [[gnu::always_inline]] QrStep next_step() {
    constexpr double eps = std::numeric_limits<double>::epsilon();
    constexpr double tiny = std::numeric_limits<double>::min();
    // The first pass looks at every off-diagonal entry; after that only the block the last
    // step changed can have new negligible ones.
    for (Eigen::Index i = changed_lo_; i < hi_; ++i)
      if (std::abs(sub_[i]) <= eps * (std::abs(d_[i]) + std::abs(d_[i + 1])) || std::abs(sub_[i]) < tiny)
        sub_[i] = 0.0;
    while (hi_ > 0 && sub_[hi_ - 1] == 0.0) --hi_;
    QrStep step;
    if (hi_ == 0) return step;
    if (steps_ > max_steps_)
      throw NumericalError("symmetric eigendecomposition did not converge (" + std::to_string(n_) + " x " +
                           std::to_string(n_) + ")");
    Eigen::Index lo = hi_ - 1;
    while (lo > 0 && sub_[lo - 1] != 0.0) --lo;
    changed_lo_ = lo;
    const auto [near, far] = trailing_shifts(d_, sub_, hi_, vectors_ == nullptr);
    step.started = true;
    step.chains = hi_ - lo >= 3 ? 2 : 1;
    if (vectors_ == nullptr && hi_ - lo + 1 >= quad_rows) step.chains = 4;
    step.lo = lo;
    step.hi = hi_;
    step.stride = stride_;
    step.near = near;
    step.far = far;
    step.d = d_.data();
    step.e = sub_.data();
    step.vectors = vectors_;
    step.first = start_bulge(step.d, step.e, lo, near);
    steps_ += step.chains;
    return step;
  }

 private:
  Eigen::VectorXd& d_;   // T's diagonal, becoming the eigenvalues
  Eigen::VectorXd sub_;  // T's off-diagonal, and the 0 after it
  Eigen::Index n_, hi_, changed_lo_ = 0, stride_ = 0;
  double* vectors_ = nullptr;  // T's eigenvectors, rotated along (up to rotated_up_to)
  long steps_ = 0, max_steps_;
};

namespace {

// A step alone, as its chains go.
[[gnu::always_inline]] inline void run_step(QrStep s) {
  if (s.chains == 1) {
    while (chase(s.d, s.e, s.lo, s.hi, s.first, s.vectors, s.stride)) {
    }
  } else if (s.chains == 2) {
    Chains<2> c;
    c.bulge[0] = s.first;
    run_chains(s, c);
  } else {
    run_four_chains(s);
  }
}

// An iteration's next step, out of line: called inside iterate_together's loop, the
// inlined set-up kept the rotations' values from staying in registers (no vector register
// survives a call).
template <typename Iteration>
[[gnu::noinline]] QrStep next_step_of(Iteration& iteration) {
  return iteration.next_step();
}

// The QR iterations of M matrices side by side, one rotation of each matrix's step in
// turn: their chains are independent, so the CPU overlaps them. The rotations run until
// one of the steps ends, and only then is the next step set up.
template <int M, typename Iteration>
void iterate_together(Iteration* iterations) {
  QrStep step[M];
  for (int m = 0; m < M; ++m) step[m] = next_step_of(iterations[m]);
  for (;;) {
    bool ended[M] = {};
    bool any_live = false;
    for (int m = 0; m < M; ++m) any_live = any_live || step[m].started;
    if (!any_live) return;
    for (bool rotating = true; rotating;) {
#pragma GCC unroll 4
      for (int m = 0; m < M; ++m)
        if (step[m].started && !rotate(step[m])) {
          ended[m] = true;
          rotating = false;
        }
    }
    for (int m = 0; m < M; ++m)
      if (ended[m]) step[m] = next_step_of(iterations[m]);
  }
}

}  // namespace

SymmetricEigen::SymmetricEigen(const Eigen::MatrixXd& symmetric, Unreduced) : n_(symmetric.rows()) {
  if (n_ == 0 || symmetric.cols() != n_)
    throw InvalidArgument("SymmetricEigen needs a non-empty square matrix, got (" +
                          std::to_string(symmetric.rows()) + ", " + std::to_string(symmetric.cols()) + ")");
  const Eigen::Index n = n_;
  reduced_ = Eigen::MatrixXd::Zero(aligned_start(n + 3), n);
  reduced_.topRows(n).triangularView<Eigen::Lower>() = symmetric;
  beta_ = Eigen::VectorXd::Zero(n);
  const double largest = reduced_.cwiseAbs().maxCoeff();
  if (!std::isfinite(largest)) throw InvalidArgument("SymmetricEigen needs a finite matrix (an entry is NaN or inf)");
  if (largest == 0.0) {
    scale_ = 0.0;
    values_.setZero(n);
    return;
  }
  // Scaled to entries of at most 1, so that no square below over- or underflows, by the
  // power of two at or above the largest entry, so that scaling is exact (a product, where
  // dividing 3 600 entries by the entry itself took 2 µs of a 60 × 60 clamp); capped at
  // 2¹⁰²³ (2¹⁰²⁴ overflows), where entries stay below 2.
  int exponent = 0;
  std::frexp(largest, &exponent);  // largest = m·2^exponent, m in [0.5, 1)
  exponent = std::min(exponent, std::numeric_limits<double>::max_exponent - 1);
  scale_ = std::ldexp(1.0, exponent);
  reduced_ *= std::ldexp(1.0, -exponent);
  for (Eigen::Index j = 1; j < n; ++j)
    for (Eigen::Index i = 0; i < j; ++i) reduced_(i, j) = reduced_(j, i);
  off_diagonal_.setZero(n);
}

void SymmetricEigen::reduce_each(const std::vector<SymmetricEigen*>& eigs) {
  std::vector<ReductionOf> matrices;
  matrices.reserve(eigs.size());
  for (SymmetricEigen* eig : eigs)
    if (eig->scale_ != 0.0) matrices.push_back({&eig->reduced_, &eig->diagonal_, &eig->off_diagonal_, &eig->beta_});
  tridiagonalize_each_widest(matrices);
  for (SymmetricEigen* eig : eigs) {
    if (eig->scale_ == 0.0) continue;
    // The QR iteration turns T's diagonal into the eigenvalues: a copy of it where T itself
    // is kept for the inverse iteration of vectors() (above rotated_up_to), else the diagonal
    // itself (no copy to allocate).
    if (eig->n_ > rotated_up_to)
      eig->tridiagonal_values_ = eig->diagonal_;
    else
      eig->tridiagonal_values_.swap(eig->diagonal_);
  }
}

SymmetricEigen::SymmetricEigen(const Eigen::MatrixXd& symmetric) : SymmetricEigen(symmetric, Unreduced{}) {
  if (scale_ == 0.0) return;
  reduce_each({this});
  QrIteration qr(*this);
  for (QrStep step = qr.next_step(); step.started; step = qr.next_step()) run_step(step);
  set_values();
}

void SymmetricEigen::set_values() {
  // T's eigenvalues scaled back, in their own storage where vectors() does not need them.
  if (n_ > rotated_up_to) {
    values_ = scale_ * tridiagonal_values_;
  } else {
    values_.swap(tridiagonal_values_);
    values_ *= scale_;
  }
}

std::vector<SymmetricEigen> SymmetricEigen::of_each(const std::vector<Eigen::MatrixXd>& symmetric) {
  std::vector<SymmetricEigen> eigs;
  eigs.reserve(symmetric.size());  // (the iterations below hold references into them)
  std::vector<SymmetricEigen*> all;
  all.reserve(symmetric.size());
  for (const Eigen::MatrixXd& m : symmetric) {
    eigs.push_back(SymmetricEigen(m, Unreduced{}));
    all.push_back(&eigs.back());
  }
  reduce_each(all);
  std::vector<QrIteration> iterations;
  iterations.reserve(eigs.size());
  for (SymmetricEigen& eig : eigs)
    if (eig.scale_ != 0.0) iterations.emplace_back(eig);
  // Three at a time: six 10 × 10 decompositions take 9 % less time than one by one (two at a
  // time 6 %, all six 9 %; docs/design.md §6).
  std::size_t i = 0;
  for (; i + 3 <= iterations.size(); i += 3) iterate_together<3>(&iterations[i]);
  if (iterations.size() - i == 2) iterate_together<2>(&iterations[i]);
  if (iterations.size() - i == 1) iterate_together<1>(&iterations[i]);
  for (SymmetricEigen& eig : eigs)
    if (eig.scale_ != 0.0) eig.set_values();
  return eigs;
}

Eigen::MatrixXd SymmetricEigen::vectors(const std::vector<Eigen::Index>& which) const {
  std::vector<bool> asked(static_cast<std::size_t>(n_), false);
  for (const Eigen::Index i : which) {
    if (i < 0 || i >= n_)
      throw InvalidArgument("eigenvector index " + std::to_string(i) + " is not in [0, " + std::to_string(n_) + ")");
    if (asked[static_cast<std::size_t>(i)])
      throw InvalidArgument("eigenvector index " + std::to_string(i) + " is asked for twice");
    asked[static_cast<std::size_t>(i)] = true;
  }
  const Eigen::Index k = static_cast<Eigen::Index>(which.size());
  if (scale_ == 0.0) {  // Σ = 0: the unit vectors
    Eigen::MatrixXd unit = Eigen::MatrixXd::Zero(n_, k);
    for (Eigen::Index j = 0; j < k; ++j) unit(which[j], j) = 1.0;
    return unit;
  }
  // T's eigenvectors with the padded rows: up to 16 × 16 copies of the QR iteration's, in
  // storage kept with the thread (one allocation fewer a clamp), else from inverse iteration.
  const Eigen::Index rows = reduced_.rows();
  thread_local std::vector<double> copies;
  Eigen::MatrixXd inverse_iterated;
  double* data = nullptr;
  const bool rotated = tridiagonal_vectors_.size() != 0;
  if (rotated) {
    if (copies.size() < static_cast<std::size_t>(rows * k)) copies.resize(static_cast<std::size_t>(rows * k));
    data = copies.data();
  } else {
    std::vector<double> wanted(which.size());
    for (std::size_t j = 0; j < which.size(); ++j) wanted[j] = tridiagonal_values_[which[j]];
    inverse_iterated = tridiagonal_eigenvectors(diagonal_, off_diagonal_, wanted, rows);
    data = inverse_iterated.data();
  }
  Eigen::Map<Eigen::MatrixXd> x(data, rows, k);
  if (rotated)
    for (Eigen::Index j = 0; j < k; ++j) x.col(j) = tridiagonal_vectors_.col(which[j]);
  apply_reflectors(reduced_, beta_, x);
  return x.topRows(n_);
}

}  // namespace pi2kcca
