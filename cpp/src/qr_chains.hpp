#pragma once
// For tests: the eigensolver's QR iteration turns its four chains of a sweep (matrices
// above 16 × 16) in the lanes of one vector register; asked to, it turns them one by one,
// in order, as of_each's interleaving does, so that a test can compare the two bit for
// bit (docs/design.md §6).

namespace pi2kcca::detail {

/// True while a test has asked for the chains one by one.
bool chains_one_by_one();

/// The chains one by one (true), or in vector lanes again (false).
void rotate_chains_one_by_one(bool one_by_one);

}  // namespace pi2kcca::detail
