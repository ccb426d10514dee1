// Inverse kinematics: round trips through forward kinematics (itself checked against the
// DH product in test_robot.cpp), limits, determinism and failure.
#include <gtest/gtest.h>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/robot.hpp"
#include "robot_test_models.hpp"

namespace pi2kcca {
namespace {

using test::ur5;

void expect_position_round_trip(const Robot& robot, const Eigen::Vector3d& target,
                                const Eigen::VectorXd& seed) {
  const Eigen::VectorXd q = robot.ik_position(target, seed);
  EXPECT_TRUE(robot.within_limits(q)) << q.transpose();
  EXPECT_LT((robot.fk_position(q) - target).norm(), 1e-6) << "target " << target.transpose();
  EXPECT_LT((test::ur5_dh_frame(q).topRightCorner<3, 1>() - target).norm(), 1e-6);
}

TEST(Ur5Ik, PaperPointsRoundTrip) {
  const Robot robot = ur5();
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  for (const Eigen::Vector3d& mm : {Eigen::Vector3d(83.88, -175.09, 601.31),     // start
                                    Eigen::Vector3d(91.23, -630.98, -296.22),    // terminal
                                    Eigen::Vector3d(-325.92, -552.71, 231.54)})  // via
    expect_position_round_trip(robot, mm / 1000.0, seed);
}

TEST(Ur5Ik, RandomReachablePointsRoundTrip) {
  const Robot robot = ur5();
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd q = test::random_joints(robot.limits().lower, robot.limits().upper);
    const Eigen::VectorXd seed = test::random_joints(robot.limits().lower, robot.limits().upper);
    expect_position_round_trip(robot, test::ur5_dh_frame(q).topRightCorner<3, 1>(), seed);
  }
}

TEST(Ur5Ik, FullPoseRoundTrips) {
  const Robot robot = ur5();
  for (int i = 0; i < 30; ++i) {
    const Eigen::VectorXd q = test::random_joints(robot.limits().lower, robot.limits().upper);
    const Eigen::Matrix4d target = test::ur5_dh_frame(q);
    const Eigen::VectorXd seed = q + 0.3 * Eigen::VectorXd::Random(6);
    const Eigen::VectorXd solution = robot.ik_pose(target, seed);
    EXPECT_TRUE(robot.within_limits(solution));
    EXPECT_LT((test::ur5_dh_frame(solution) - target).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(Ur5Ik, SameCallGivesTheSameAnswer) {
  const Robot robot = ur5();
  const Eigen::Vector3d target(0.3, -0.4, 0.2);
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  EXPECT_EQ(robot.ik_position(target, seed), robot.ik_position(target, seed));
}

TEST(Ur5Ik, UnreachablePointIsIkError) {
  const Robot robot = ur5();
  IkOptions quick;
  quick.random_restarts = 5;
  EXPECT_THROW(robot.ik_position({2.0, 0.0, 0.0}, Eigen::VectorXd::Zero(6), quick), IkError);
}

TEST(Ur5Ik, BadArgumentsAreInvalidArgument) {
  const Robot robot = ur5();
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(robot.ik_position({0.3, 0.2, 0.1}, Eigen::VectorXd::Zero(3)), InvalidArgument);
  EXPECT_THROW(robot.ik_position({std::nan(""), 0.2, 0.1}, seed), InvalidArgument);
  IkOptions bad;
  bad.position_tolerance = 0;
  EXPECT_THROW(robot.ik_position({0.3, 0.2, 0.1}, seed, bad), InvalidArgument);
  Eigen::Matrix4d sheared = Eigen::Matrix4d::Identity();
  sheared(0, 1) = 0.5;
  EXPECT_THROW(robot.ik_pose(sheared, seed), InvalidArgument);
}

TEST(ScaraIk, ReachesPaperViaPointWithinLimits) {
  const Robot robot = test::scara();
  const Eigen::Vector3d target(0.164, 0.112, 0);
  const Eigen::VectorXd q = robot.ik_position(target, Eigen::Vector4d(0.1, 0.1, 0, 0.05));
  EXPECT_TRUE(robot.within_limits(q));
  EXPECT_LT((test::scara_tool_point(q) - target).norm(), 1e-6);
}

}  // namespace
}  // namespace pi2kcca
