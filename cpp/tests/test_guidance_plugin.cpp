// KCCA guidance as a plug-in of a base learner (LearnerOptions::guidance): pi2-kcca and
// pi2-kcca-shuffled are pi2-cma with guidance kcca and kcca-shuffled, bit for bit, and
// the other bases explore with it too. Both thresholds at 0.05 (per-step noise: 0.012) make
// the guidance act often (record after a larger drop, guide after a smaller one);
// significance 0.999 lets weak couplings guide.
#include <gtest/gtest.h>

#include <algorithm>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/learner.hpp"
#include "scara_task.hpp"

using namespace pi2kcca;
using namespace pi2kcca::testing;

namespace {

LearnerOptions guided(Method method, Guidance guidance, NoiseMode noise) {
  LearnerOptions o = scara_options(method);
  o.guidance = guidance;
  o.noise = noise;
  o.updates = noise == NoiseMode::per_step ? 16 : 40;
  const double threshold = noise == NoiseMode::per_step ? 0.012 : 0.05;  // per-step costs fall ~1 % per update
  o.kcca.trate_max = threshold;
  o.kcca.trate_min = threshold;
  o.kcca.significance = 0.999;
  return o;
}

int guided_updates(const History& h) {
  return static_cast<int>(std::count(h.mode.begin(), h.mode.end(), ExplorationMode::guided));
}

}  // namespace

TEST(GuidancePlugin, Pi2KccaIsPi2CmaWithKccaGuidanceBitForBit) {
  const Robot robot = scara_robot();
  const Task task = scara_via_one_task(robot);
  for (NoiseMode noise : {NoiseMode::per_rollout, NoiseMode::per_step}) {
    for (auto [named, guidance] : {std::pair{Method::pi2_kcca, Guidance::kcca},
                                   std::pair{Method::pi2_kcca_shuffled, Guidance::kcca_shuffled}}) {
      const History a = Learner(scara_demo_dmp(), task, guided(named, Guidance::none, noise)).run(5);
      const History b = Learner(scara_demo_dmp(), task, guided(Method::pi2_cma, guidance, noise)).run(5);
      const std::string what = method_name(named) + (noise == NoiseMode::per_step ? " per step" : " per rollout");
      EXPECT_GT(guided_updates(a), 0) << what << ": the guidance never acted, the test would see nothing";
      EXPECT_EQ(a.cost, b.cost) << what;
      EXPECT_EQ(a.exploration, b.exploration) << what;
      ASSERT_EQ(a.weights.size(), b.weights.size());
      for (size_t u = 0; u < a.weights.size(); ++u) EXPECT_EQ(a.weights[u], b.weights[u]) << what << " " << u;
      EXPECT_EQ(a.mode, b.mode) << what;
      EXPECT_EQ(a.log, b.log) << what;
    }
  }
}

TEST(GuidancePlugin, EveryBaseExploresWithIt) {
  const Robot robot = scara_robot();
  const Task task = scara_via_one_task(robot);
  for (Method base : {Method::pi2, Method::pi2bb, Method::pi2_coupled}) {
    const History plain = Learner(scara_demo_dmp(), task, guided(base, Guidance::none, NoiseMode::per_rollout)).run(3);
    const History with = Learner(scara_demo_dmp(), task, guided(base, Guidance::kcca, NoiseMode::per_rollout)).run(3);
    EXPECT_EQ(guided_updates(plain), 0) << method_name(base);
    EXPECT_GT(guided_updates(with), 0) << method_name(base);
    EXPECT_NE(plain.cost, with.cost) << method_name(base);
    EXPECT_FALSE(with.pcm.back().size() == 0) << method_name(base) << ": no PCM after the run";
  }
}

TEST(GuidancePlugin, NamesAndBadCombinations) {
  EXPECT_EQ(parse_guidance("kcca-shuffled"), Guidance::kcca_shuffled);
  EXPECT_EQ(guidance_name(Guidance::none), "none");
  EXPECT_THROW(parse_guidance("pcm"), InvalidArgument);
  const Robot robot = scara_robot();
  LearnerOptions o = guided(Method::pi2_kcca, Guidance::kcca_shuffled, NoiseMode::per_rollout);
  EXPECT_THROW(Learner(scara_demo_dmp(), scara_via_one_task(robot), o), InvalidArgument);
  o = guided(Method::pi2_coupled, Guidance::kcca, NoiseMode::per_rollout);
  o.kcca.n_max = 2;  // the guidance's own options are validated for a base method too
  EXPECT_THROW(Learner(scara_demo_dmp(), scara_via_one_task(robot), o), InvalidArgument);
}
