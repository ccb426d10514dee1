#include "grid_cache.hpp"

namespace pi2kcca::bindings {

const PhaseGrid& cached_grid(const Dmp& d, double dt, int steps) {
  struct Cached {
    Eigen::VectorXd centers, widths;
    double alpha_s = 0.0;
    PhaseGrid grid;
  };
  thread_local Cached cached;
  const BasisFunctions& basis = d.basis();
  const bool same = cached.grid.n_steps() == steps && cached.grid.dt == dt && cached.grid.tau == d.tau() &&
                    cached.alpha_s == d.options().alpha_s() && cached.centers.size() == basis.centers.size() &&
                    cached.centers == basis.centers && cached.widths == basis.widths;
  if (!same) {
    cached.grid = d.grid(dt, steps);
    cached.centers = basis.centers;
    cached.widths = basis.widths;
    cached.alpha_s = d.options().alpha_s();
  }
  return cached.grid;
}

}  // namespace pi2kcca::bindings
