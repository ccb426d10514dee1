#pragma once
// The phase grid of this thread's last batch call (Dmp.rollout_batch, PoseDmp.rollout_batch),
// reused while the DMP's basis, α_s and τ and the call's dt and steps stay the same:
// building a grid (the exponentials of every step and basis function, and PI²'s averaging
// map) costs about as much as a joint-space batch itself, and a caller rolling out batch
// after batch asks for the same one.
#include "pi2kcca/dmp.hpp"

namespace pi2kcca::bindings {

/// `d.grid(dt, steps)`, or the same grid kept from this thread's previous call.
const PhaseGrid& cached_grid(const Dmp& d, double dt, int steps);

}  // namespace pi2kcca::bindings
