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
// either way. It leaves out the terms of B's zeros beyond each column's support: a grid's
// basis is 0 beyond a few Gaussians of each step's phase, about a third of its entries
// (UR5, 10 basis functions), and a zero term changes no sum's bits.
#include <Eigen/Core>

namespace pi2kcca::detail {

/// For each column of b, the rows [first, end) outside which it is 0 (NaN is not 0; a
/// column of zeros gets [0, 0)): column_support(grid.basis_t) is a grid's basis_support.
Eigen::Matrix2Xi column_support(const Eigen::Ref<const Eigen::MatrixXd>& b);

/// c = aᵀ b, resized to a.cols() × b.cols(), then `zero_rows` rows of zeros below it
/// (the noise of rollouts without noise, batched with noisy ones); c must not be a or b.
/// `support` is column_support(b) (or covers it; rows beyond b's are taken as b's first or
/// last): the products of b's zeros outside it are left out, which changes no bit of c (a
/// finite). Throws InvalidArgument if it does not
/// have b's columns.
void transposed_product(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                        const Eigen::Ref<const Eigen::Matrix2Xi>& support, Eigen::MatrixXd& c,
                        Eigen::Index zero_rows = 0);

}  // namespace pi2kcca::detail
