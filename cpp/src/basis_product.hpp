#pragma once
// The basis products g_iᵀw of every channel and step (docs/design.md §6): C = Aᵀ B with A
// the K × channels weights or noise and B the grid's K × steps basis, K (the basis count)
// small. Eigen's general product packs B and zero-fills C on every call, which at
// 60 × 10 × 500 (an update's noise projections) costs about a quarter of the product; here
// B is read in place and C written once.
//
// The sums are Eigen's, bit for bit: its micro kernel (AVX, 4-double packets) takes rows in
// blocks of 12 and 8, each entry a chain of fused multiply-adds from zero in k order, and a
// block of 4 rows whose chains alternate between two accumulators over the first
// multiple of 8 k's, summed, then go on in order, and a last block of 2 rows (a half
// packet) done the same way; C = chain + 0 (its C += 1·chain on a zero C, which makes
// −0 +0). This product computes the same where it applies (an even number of rows, AVX
// packets with FMA, k in one block, a matrix product as Eigen would do it; checked against
// Eigen 3.4 by the tests) and calls Eigen's otherwise, so every caller gets the same bits
// either way.
#include <Eigen/Core>

namespace pi2kcca::detail {

/// c = aᵀ b, resized to a.cols() × b.cols(), then `zero_rows` rows of zeros below it
/// (the noise of rollouts without noise, batched with noisy ones); c must not be a or b.
void transposed_product(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                        Eigen::MatrixXd& c, Eigen::Index zero_rows = 0);

}  // namespace pi2kcca::detail
