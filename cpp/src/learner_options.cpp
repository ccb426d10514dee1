#include <cmath>

#include "pi2kcca/checks.hpp"
#include "pi2kcca/learner.hpp"

namespace pi2kcca {

Method parse_method(const std::string& name) {
  if (name == "pi2") return Method::pi2;
  if (name == "pi2-cma") return Method::pi2_cma;
  if (name == "pi2bb") return Method::pi2bb;
  if (name == "pi2-kcca") return Method::pi2_kcca;
  if (name == "pi2-kcca-shuffled") return Method::pi2_kcca_shuffled;
  if (name == "pi2-coupled") return Method::pi2_coupled;
  if (name == "pi2-block") return Method::pi2_block;
  throw InvalidArgument("method must be one of pi2, pi2-cma, pi2bb, pi2-kcca, pi2-kcca-shuffled, pi2-coupled, "
                        "pi2-block; got '" +
                        name + "'");
}

std::string method_name(Method method) {
  switch (method) {
    case Method::pi2: return "pi2";
    case Method::pi2_cma: return "pi2-cma";
    case Method::pi2bb: return "pi2bb";
    case Method::pi2_kcca: return "pi2-kcca";
    case Method::pi2_kcca_shuffled: return "pi2-kcca-shuffled";
    case Method::pi2_coupled: return "pi2-coupled";
    case Method::pi2_block: return "pi2-block";
  }
  return "?";
}

bool uses_guidance(Method method) { return method == Method::pi2_kcca || method == Method::pi2_kcca_shuffled; }

Guidance parse_guidance(const std::string& name) {
  if (name == "none") return Guidance::none;
  if (name == "kcca") return Guidance::kcca;
  if (name == "kcca-shuffled") return Guidance::kcca_shuffled;
  throw InvalidArgument("guidance must be one of none, kcca, kcca-shuffled; got '" + name + "'");
}

std::string guidance_name(Guidance guidance) {
  switch (guidance) {
    case Guidance::none: return "none";
    case Guidance::kcca: return "kcca";
    case Guidance::kcca_shuffled: return "kcca-shuffled";
  }
  return "?";
}

Guidance LearnerOptions::effective_guidance() const {
  if (method == Method::pi2_kcca) return Guidance::kcca;
  if (method == Method::pi2_kcca_shuffled) return Guidance::kcca_shuffled;
  return guidance;
}

void LearnerOptions::validate(int dofs) const {
  if (rollouts < 2) throw InvalidArgument("rollouts must be >= 2, got " + std::to_string(rollouts));
  if (updates < 0 || updates > 10'000'000)
    throw InvalidArgument("updates must be in [0, 10000000], got " + std::to_string(updates));
  if (rollouts > 100'000)
    throw InvalidArgument("rollouts must be at most 100000, got " + std::to_string(rollouts));
  require_positive(dt, "dt");
  if (n_steps != -1 && n_steps < 2)
    throw InvalidArgument("n_steps must be >= 2 (or -1), got " + std::to_string(n_steps));
  if (sigma.size() != 1 && sigma.size() != dofs)
    throw InvalidArgument("sigma has " + std::to_string(sigma.size()) +
                          " entries, expected 1 or one per DOF (" + std::to_string(dofs) + ")");
  for (Eigen::Index d = 0; d < sigma.size(); ++d)
    require_positive(sigma[d], "sigma[" + std::to_string(d) + "]");
  require_positive(h, "h");
  if (!(decay > 0.0 && decay <= 1.0))
    throw InvalidArgument("decay must be in (0, 1], got " + std::to_string(decay));
  if (reuse < 0 || reuse >= rollouts)
    throw InvalidArgument("reuse must be in [0, rollouts), got " + std::to_string(reuse));
  if (reuse > 0 && noise == NoiseMode::per_step)
    throw InvalidArgument("reuse needs noise per rollout: a per-step rollout has no single θ_k");
  if (!(cma.learning_rate > 0.0 && cma.learning_rate <= 1.0))
    throw InvalidArgument("cma.learning_rate must be in (0, 1], got " +
                          std::to_string(cma.learning_rate));
  cma.bounds.validate();
  cma.path.validate(cma.learning_rate);
  if (method == Method::pi2_coupled) coupling.validate(dofs);
  if (uses_guidance(method) && guidance != Guidance::none)
    throw InvalidArgument("guidance is part of method " + method_name(method) +
                          "; for another guidance give its base method pi2-cma");
  if (effective_guidance() != Guidance::none) kcca.validate(dofs);
}

}  // namespace pi2kcca
