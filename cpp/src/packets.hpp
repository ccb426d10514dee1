#pragma once
// Vectors of doubles in registers (GCC's and Clang's vector extension: the compiler picks
// the instructions), loaded and stored unaligned, for the hand-vectorised loops of the
// eigensolver, the Cholesky factor and the large noise product. Their own namespace: fixed_dofs.hpp's
// detail::Packet is Eigen's widest packet, 4 doubles only with AVX.
#include <cstring>

namespace pi2kcca::packets {

/// Four doubles in one vector register.
using Packet = double __attribute__((vector_size(32)));
/// Eight, for AVX-512 copies of a loop (GCC warns, and notes, that such a vector passed by
/// value from code without AVX-512 changes the ABI: the functions over it are only ever
/// inlined into such copies).
using WidePacket = double __attribute__((vector_size(64)));
// (Ignored for the files that include this, whose functions over these vectors are inlined.)
#pragma GCC diagnostic ignored "-Wpsabi"
template <typename V = Packet>
inline V load(const double* p) {
  V x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
template <typename V>
inline void store(double* p, V x) {
  std::memcpy(p, &x, sizeof x);
}

}  // namespace pi2kcca::packets
