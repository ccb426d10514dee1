// Forward kinematics, Jacobian, joint description and thread safety of Robot, checked
// against closed-form kinematics written independently in robot_test_models.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/robot.hpp"
#include "robot_test_models.hpp"

namespace pi2kcca {
namespace {

using test::scara;
using test::ur5;

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol) {
  EXPECT_LT((actual - expected).cwiseAbs().maxCoeff(), tol)
      << "actual " << actual.transpose() << " expected " << expected.transpose();
}

// --- SCARA -----------------------------------------------------------------------------

TEST(ScaraFk, ToolAtTwiceTheLinkLengthAtZero) {
  expect_near(scara().fk_position(Eigen::Vector4d::Zero()), {0.20, 0, 0}, 1e-15);
}

TEST(ScaraFk, PaperStartPoint) {
  expect_near(scara().fk_position(Eigen::Vector4d(0.7068, 1.1796, 0, 0)), {0.045, 0.160, 0}, 1e-4);
}

TEST(ScaraFk, PaperViaPointsToTheFiveDigitsGiven) {
  const Robot robot = scara();
  expect_near(robot.fk_position(Eigen::Vector4d(0.4, 0.2, 0, 0)), {0.17464, 0.09541, 0}, 5e-6);
  expect_near(robot.fk_position(Eigen::Vector4d(0.4, 0.8, 0, 0)), {0.12834, 0.13215, 0}, 5e-6);
}

TEST(ScaraFk, MatchesClosedFormOnRandomJoints) {
  const Robot robot = scara();
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector4d q = test::random_joints(robot.limits().lower, robot.limits().upper);
    expect_near(robot.fk_position(q), test::scara_tool_point(q), 1e-14);
  }
}

TEST(ScaraFk, ToolRollTurnsTheFrameButNotTheToolPoint) {
  const Robot robot = scara();
  const Eigen::Vector4d q(0.3, -0.9, 0, 0.02);
  const Eigen::Matrix4d rolled0 = robot.fk_frame(q);
  for (double roll : {-2.0, 0.5, 3.0}) {
    Eigen::Vector4d rolled = q;
    rolled[2] = roll;
    const Eigen::Matrix4d frame = robot.fk_frame(rolled);
    expect_near(frame.topRightCorner<3, 1>(), rolled0.topRightCorner<3, 1>(), 1e-15);
    const Eigen::Matrix3d expected =
        rolled0.topLeftCorner<3, 3>() * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT((frame.topLeftCorner<3, 3>() - expected).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(ScaraFk, LiftMovesTheToolStraightDown) {
  const Robot robot = scara();
  const Eigen::Vector4d q(0.3, -0.9, 1.1, 0);
  for (double lift : {0.01, 0.05, 0.1}) {
    const Eigen::Vector4d lifted(q[0], q[1], q[2], lift);
    expect_near(robot.fk_position(lifted) - robot.fk_position(q), {0, 0, -lift}, 1e-15);
  }
}

TEST(ScaraModel, DescribesItsJoints) {
  const Robot robot = scara();
  EXPECT_EQ(robot.n_joints(), 4);
  EXPECT_EQ(robot.base_link(), "base_link");
  EXPECT_EQ(robot.tip_link(), "tool0");
  EXPECT_EQ(robot.joint_names(), (std::vector<std::string>{"q1", "q2", "q3", "q4"}));
  EXPECT_EQ(robot.joint_types(), (std::vector<JointType>{JointType::Revolute, JointType::Revolute,
                                                         JointType::Revolute, JointType::Prismatic}));
  EXPECT_EQ(robot.limits().lower[3], 0.0);
  EXPECT_EQ(robot.limits().upper[3], 0.10);
  EXPECT_EQ(robot.limits().velocity[3], 0.5);
}

// --- UR5 -------------------------------------------------------------------------------

TEST(Ur5Fk, MatchesDhProductOnThousandRandomJointVectors) {
  const Robot robot = ur5();
  RobotWorkspace workspace(robot);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::VectorXd q = test::random_joints(robot.limits().lower, robot.limits().upper);
    const Eigen::Matrix4d dh = test::ur5_dh_frame(q);
    expect_near(robot.fk_position(q, workspace), dh.topRightCorner<3, 1>(), 1e-12);
    // tool0 is DH frame 6, orientation included.
    EXPECT_LT((robot.fk_frame(q, workspace) - dh).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Ur5Fk, AtZeroInTheDhBaseFrame) {
  expect_near(ur5().fk_position(Eigen::VectorXd::Zero(6)), {-0.81725, -0.19145, -0.005491}, 1e-12);
}

TEST(Ur5Model, DefaultsToBaseLinkAndTool0) {
  const Robot robot = ur5();
  EXPECT_EQ(robot.base_link(), "base_link");
  EXPECT_EQ(robot.tip_link(), "tool0");
  EXPECT_EQ(robot.joint_names(),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  EXPECT_EQ(robot.limits().upper[2], M_PI);
  EXPECT_EQ(robot.limits().velocity[5], 3.2);
}

TEST(Ur5Jacobian, MatchesCentralFiniteDifferencesOfFk) {
  const Robot robot = ur5();
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::random_joints(robot.limits().lower, robot.limits().upper);
    const Eigen::MatrixXd jacobian = robot.jacobian(q);
    ASSERT_EQ(jacobian.rows(), 6);
    ASSERT_EQ(jacobian.cols(), 6);
    const Eigen::Matrix3d rotation = robot.fk_frame(q).topLeftCorner<3, 3>();
    for (int j = 0; j < 6; ++j) {
      Eigen::VectorXd plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      const Eigen::Matrix4d dT = (robot.fk_frame(plus) - robot.fk_frame(minus)) / (2 * h);
      const Eigen::Matrix3d omega_hat = dT.topLeftCorner<3, 3>() * rotation.transpose();
      const Eigen::Vector3d omega(omega_hat(2, 1), omega_hat(0, 2), omega_hat(1, 0));
      expect_near(jacobian.block<3, 1>(0, j), dT.topRightCorner<3, 1>(), 1e-8);
      expect_near(jacobian.block<3, 1>(3, j), omega, 1e-8);
    }
  }
}

// --- batches, limits, arguments --------------------------------------------------------

TEST(RobotBatch, RowsEqualSingleCalls) {
  const Robot robot = ur5();
  Eigen::MatrixXd joints(7, 6);
  for (int i = 0; i < joints.rows(); ++i)
    joints.row(i) = test::random_joints(robot.limits().lower, robot.limits().upper).transpose();
  const Eigen::MatrixXd positions = robot.fk_positions(joints);
  const std::vector<Eigen::Matrix4d> frames = robot.fk_frames(joints);
  ASSERT_EQ(positions.rows(), 7);
  ASSERT_EQ(positions.cols(), 3);
  ASSERT_EQ(frames.size(), 7u);
  for (int i = 0; i < joints.rows(); ++i) {
    const Eigen::Matrix4d dh = test::ur5_dh_frame(joints.row(i).transpose());
    expect_near(positions.row(i).transpose(), dh.topRightCorner<3, 1>(), 1e-12);
    EXPECT_LT((frames[static_cast<std::size_t>(i)] - dh).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_EQ(robot.fk_positions(Eigen::MatrixXd(0, 6)).rows(), 0);
  EXPECT_THROW(robot.fk_positions(Eigen::MatrixXd::Zero(3, 5)), InvalidArgument);
}

TEST(RobotLimits, WithinLimitsChecksEveryJoint) {
  const Robot robot = scara();
  EXPECT_TRUE(robot.within_limits(Eigen::Vector4d(2.9, -2.6, 0, 0.1)));
  EXPECT_FALSE(robot.within_limits(Eigen::Vector4d(2.91, 0, 0, 0)));
  EXPECT_FALSE(robot.within_limits(Eigen::Vector4d(0, 0, 0, -0.001)));
  EXPECT_TRUE(robot.within_limits(Eigen::Vector4d(0, 0, 0, -0.001), 0.01));
}

TEST(RobotArguments, WrongSizeOrNanIsInvalidArgument) {
  const Robot robot = ur5();
  EXPECT_THROW(robot.fk_position(Eigen::VectorXd::Zero(5)), InvalidArgument);
  EXPECT_THROW(robot.jacobian(Eigen::VectorXd::Zero(7)), InvalidArgument);
  Eigen::VectorXd nan_q = Eigen::VectorXd::Zero(6);
  nan_q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(robot.fk_frame(nan_q), InvalidArgument);
  EXPECT_THROW(robot.within_limits(nan_q), InvalidArgument);
  Eigen::MatrixXd batch = Eigen::MatrixXd::Zero(4, 6);
  batch(3, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(robot.fk_positions(batch), InvalidArgument);
}

TEST(RobotWorkspaceUse, BelongsToOneRobot) {
  const Robot robot = ur5();
  const Robot copy = robot;  // copies share the model, and so accept its workspaces
  RobotWorkspace workspace(robot);
  EXPECT_NO_THROW(copy.fk_position(Eigen::VectorXd::Zero(6), workspace));
  const Robot other = ur5();
  EXPECT_THROW(other.fk_position(Eigen::VectorXd::Zero(6), workspace), InvalidArgument);
  RobotWorkspace moved = std::move(workspace);
  EXPECT_THROW(robot.fk_position(Eigen::VectorXd::Zero(6), workspace), InvalidArgument);
}

// KDL joints cache their last pose; a shared chain would give wrong answers under
// concurrent use. Every thread must see exactly the single-threaded results.
TEST(RobotThreads, ConcurrentConstUseGivesSingleThreadedResults) {
  const Robot robot = ur5();
  std::vector<Eigen::VectorXd> joints;
  std::vector<Eigen::Matrix4d> expected;
  for (int i = 0; i < 500; ++i) {
    joints.push_back(test::random_joints(robot.limits().lower, robot.limits().upper));
    expected.push_back(test::ur5_dh_frame(joints.back()));
  }
  std::vector<int> failures(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      RobotWorkspace workspace(robot);
      for (int repeat = 0; repeat < 20; ++repeat)
        for (std::size_t i = 0; i < joints.size(); ++i) {
          const Eigen::Matrix4d frame =
              t % 2 ? robot.fk_frame(joints[i], workspace) : robot.fk_frame(joints[i]);
          if ((frame - expected[i]).cwiseAbs().maxCoeff() > 1e-12) ++failures[static_cast<std::size_t>(t)];
        }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures, std::vector<int>(4, 0));
}

}  // namespace
}  // namespace pi2kcca
