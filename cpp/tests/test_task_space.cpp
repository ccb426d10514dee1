// Task space to joints and the pose DMP: IK per step reproduces the tool poses of a pose
// trajectory (checked with the independent DH model of the UR5), an unreachable pose
// names its step (follow_poses: the arm stops there), and a pose DMP fitted to a tool path
// reproduces it.
#include <gtest/gtest.h>

#include <string>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/pose_dmp.hpp"
#include "pi2kcca/task_space.hpp"
#include "robot_test_models.hpp"

using namespace pi2kcca;

namespace {

const double dt = 0.002;

// The tool poses of a minimum-jerk joint movement of the UR5 (DH model): positions
// 3 × steps and quaternions 4 × steps.
struct Poses {
  Eigen::MatrixXd joints, positions, quaternions;
};

Poses ur5_poses() {
  Eigen::VectorXd a(6), b(6);
  a << 0.3, -1.2, 1.4, -1.5, -1.4, 0.2;
  b << 1.1, -0.8, 0.9, -1.9, -1.7, 0.9;
  Poses p{minimum_jerk(a, b, 0.5, dt), {}, {}};
  p.positions.resize(3, p.joints.cols());
  p.quaternions.resize(4, p.joints.cols());
  for (Eigen::Index n = 0; n < p.joints.cols(); ++n) {
    const Eigen::Matrix4d frame = test::ur5_dh_frame(p.joints.col(n));
    p.positions.col(n) = frame.topRightCorner<3, 1>();
    p.quaternions.col(n) = Eigen::Quaterniond(Eigen::Matrix3d(frame.topLeftCorner<3, 3>())).coeffs();
  }
  return p;
}

}  // namespace

TEST(JointsAlongPoses, ReproducesTheToolPosesToIkTolerance) {
  const Robot robot = test::ur5();
  const Poses p = ur5_poses();
  const TrajectoryBatch joints = joints_along_poses(robot, p.positions, p.quaternions, dt, p.joints.col(0));
  ASSERT_EQ(joints.n_steps(), p.joints.cols());
  for (Eigen::Index n = 0; n < p.joints.cols(); ++n) {
    const Eigen::Matrix4d frame = test::ur5_dh_frame(joints.position.col(n));
    EXPECT_LT((frame.topRightCorner<3, 1>() - p.positions.col(n)).norm(), 1e-8) << n;
    const Eigen::Quaterniond reached(Eigen::Matrix3d(frame.topLeftCorner<3, 3>()));
    EXPECT_LT(rotation_angle(reached, quaternion_at(p.quaternions, n)), 1e-8) << n;
  }
  // Warm starts keep the branch of the seed: the very joint movement comes back.
  EXPECT_LT((joints.position - p.joints).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(JointsAlongPoses, AnUnreachablePoseNamesItsStep) {
  const Robot robot = test::ur5();
  Poses p = ur5_poses();
  p.positions.col(137) << 2.0, 0.0, 0.3;  // beyond the UR5's reach (about 0.95 m)
  IkOptions options;
  options.random_restarts = 2;
  try {
    joints_along_poses(robot, p.positions, p.quaternions, dt, p.joints.col(0), options);
    FAIL() << "no exception";
  } catch (const IkError& e) {
    EXPECT_NE(std::string(e.what()).find("pose step 137 of 251 (t = 0.274 s"), std::string::npos) << e.what();
  }
}

TEST(FollowPoses, StopsTheArmAtTheFirstUnreachableStep) {
  const Robot robot = test::ur5();
  Poses p = ur5_poses();
  p.positions.col(137) << 2.0, 0.0, 0.3;  // beyond the UR5's reach; the later poses are reachable again
  const PoseFollowing followed = follow_poses(robot, p.positions, p.quaternions, dt, p.joints.col(0));
  EXPECT_EQ(followed.unreachable_steps, 251 - 137);
  EXPECT_NE(followed.first_unreachable.find("pose step 137 of 251"), std::string::npos) << followed.first_unreachable;
  // Before the step: the movement IK reproduces; from it on: step 136's joints, held.
  const Eigen::MatrixXd& q = followed.joints.position;
  EXPECT_LT((q.leftCols(137) - p.joints.leftCols(137)).cwiseAbs().maxCoeff(), 1e-6);
  for (Eigen::Index n = 137; n < q.cols(); ++n) EXPECT_EQ(q.col(n), q.col(136)) << n;
  EXPECT_EQ(followed.joints.velocity.rightCols(q.cols() - 138), Eigen::MatrixXd::Zero(6, q.cols() - 138));
  // A reachable path holds nothing.
  EXPECT_EQ(follow_poses(robot, ur5_poses().positions, p.quaternions, dt, p.joints.col(0)).unreachable_steps, 0);
}

TEST(PoseDmp, FitReproducesAToolPathAndRollsOutInBatches) {
  const Poses p = ur5_poses();
  DmpOptions options;
  options.fit_method = FitMethod::least_squares;
  options.n_basis = 20;
  const PoseDmp dmp = PoseDmp::fit(p.positions, p.quaternions, dt, options);
  const PhaseGrid grid = dmp.grid(dt);
  const PoseBatch out = dmp.rollout(grid);
  for (Eigen::Index n = 0; n < p.positions.cols(); ++n) {
    EXPECT_LT((out.position.position.col(n) - p.positions.col(n)).norm(), 2e-3) << n;
    EXPECT_LT(rotation_angle(quaternion_at(out.orientation.quaternion, n), quaternion_at(p.quaternions, n)), 1e-2) << n;
  }
  // Two rollouts in one batch: the DMP's weights and zero weights (a pure spring).
  Eigen::MatrixXd weights(dmp.n_basis(), 12);
  weights.leftCols(6) = dmp.weights().transpose();
  weights.rightCols(6).setZero();
  PoseBatch batch;
  dmp.rollout_batch(grid, weights, batch);
  // Equal up to the rounding of the mixture product, whose blocking depends on its size.
  EXPECT_LT((batch.position.position_of(0) - out.position.position).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((batch.orientation.quaternion_of(0) - out.orientation.quaternion).cwiseAbs().maxCoeff(), 1e-12);
  PoseDmp spring = dmp;
  spring.set_weights(Eigen::MatrixXd::Zero(6, dmp.n_basis()));
  const PoseBatch zero = spring.rollout(grid);
  EXPECT_LT((batch.position.position_of(1) - zero.position.position).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((batch.orientation.quaternion_of(1) - zero.orientation.quaternion).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PoseDmp, PartsMustShareTauAndShape) {
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  EXPECT_THROW(PoseDmp(Dmp(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), 1.0), OrientationDmp(identity, identity, 2.0)),
               InvalidArgument);
  EXPECT_THROW(PoseDmp(Dmp(Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones(), 1.0), OrientationDmp(identity, identity, 1.0)),
               InvalidArgument);
}
