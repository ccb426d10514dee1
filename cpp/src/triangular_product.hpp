#pragma once
// The exploration noise ε = L z of a DOF (L the K × K Cholesky factor of its covariance, z
// standard normal draws, K × R), as Eigen's L.triangularView<Lower>() * z sums it, bit for
// bit. Eigen's triangular product copies L's triangle into a zero-filled 12 × 12 buffer,
// packs it and z, zero-fills a temporary for the result and runs its general micro
// kernels on them: for a 10 × 10 L and 10 rollouts about 7 500 instructions, and as many
// bytes written by memset, for 550 multiply-adds.
//
// Eigen's sums, for a K of at most 12 (one panel of its kernel, the k sum not blocked):
// each entry a chain of fused multiply-adds from zero in k order, except in the rows
// past its 12- or 8-row blocks within whole 4-column tiles: there the 2-row (half-packet)
// block alternates even and odd k between two accumulators over the first multiple of 8
// k's and adds them before going on, and a last single row keeps four accumulators by
// k mod 4 over the first multiple of 4 k's, summed pairwise ((0 + 1) + (2 + 3)); the
// result is the chain + 0. Zero terms of the upper triangle change no sum. Above K = 12
// (pi2-coupled's one 60 × 60 factor) the sums are its own, each a chain of fused
// multiply-adds in k order (not Eigen's blocked order; within rounding of it); elsewhere
// (other kernels or blocking) this calls Eigen's product.
#include <Eigen/Core>

namespace pi2kcca::detail {

/// z ← L z with L's lower triangle (L square, z with as many rows).
void lower_triangular_product(const Eigen::MatrixXd& lower, Eigen::Ref<Eigen::MatrixXd> z);

}  // namespace pi2kcca::detail
