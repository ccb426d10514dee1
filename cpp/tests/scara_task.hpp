#pragma once
// The paper's Experiment 1 (SCARA via one point) as a fixture shared by learner tests.
#include <Eigen/Core>

#include "pi2kcca/dmp.hpp"
#include "pi2kcca/learner.hpp"
#include "pi2kcca/robot.hpp"
#include "pi2kcca/task.hpp"

namespace pi2kcca::testing {

inline constexpr double scara_dt = 0.001;

inline Robot scara_robot() { return Robot::from_urdf_file(PI2KCCA_ROBOTS_DIR "/scara.urdf"); }

inline Dmp scara_demo_dmp() {
  Eigen::VectorXd start = Eigen::VectorXd::Zero(4), goal(4);
  goal << 0.7068, 1.1796, 0.0, 0.0;
  return Dmp::fit(minimum_jerk(start, goal, 0.5, scara_dt), scara_dt);
}

inline Eigen::VectorXd scara_via_target() {
  Eigen::VectorXd v(3);
  v << 0.164, 0.112, 0.0;
  return v;
}

// Via-point accuracy dominates; acceleration is a light regulariser (1 mm of via error
// costs as much as 1e2·Σÿ²dt).
inline Task scara_via_one_task(const Robot& robot) {
  ViaPoint via;
  via.time = 0.3;
  via.target = scara_via_target();
  via.weight = 1e6;
  CostWeights w;
  w.acceleration = 0.01;
  w.goal = 1e4;
  return Task({via}, w, tool_position(robot), robot.limits().lower, robot.limits().upper);
}

inline LearnerOptions scara_options(Method method) {
  LearnerOptions o;
  o.method = method;
  o.dt = scara_dt;
  o.sigma = Eigen::VectorXd::Constant(1, 20.0);
  return o;
}

}  // namespace pi2kcca::testing
