// The core's own forward pass (FK and geometric Jacobian, docs/design.md §6) against
// KDL's solvers on the very KDL chain the core reads, on random joint vectors: the UR5,
// the SCARA (a prismatic joint) and a chain with fixed joints between skewed moving ones.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <Eigen/Core>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/robot.hpp"
#include "robot_test_models.hpp"
#include "urdf_chain.hpp"

namespace pi2kcca {
namespace {

constexpr double kTolerance = 1e-12;

std::string read_text(const std::string& path) {
  std::ifstream file(path);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

// Revolute, prismatic and continuous joints on axes that are not coordinate axes,
// joint origins with rotations, and fixed joints between moving ones and after the last.
const std::string kSkewedChain = R"(<robot name="skewed">
  <link name="base"/><link name="a"/><link name="a_fixed"/><link name="b"/><link name="c"/>
  <link name="c_fixed"/><link name="c_fixed2"/><link name="d"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.2 0.9"/><axis xyz="0.3 -0.5 0.8"/>
    <limit lower="-3" upper="3" velocity="1" effort="0"/></joint>
  <joint name="f1" type="fixed"><parent link="a"/><child link="a_fixed"/>
    <origin xyz="0.25 0.05 -0.1" rpy="-1.1 0.4 0.2"/></joint>
  <joint name="j2" type="prismatic"><parent link="a_fixed"/><child link="b"/>
    <origin xyz="0 0.15 0.02" rpy="0.5 0.5 -0.5"/><axis xyz="-0.2 0.9 0.4"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="0"/></joint>
  <joint name="j3" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="0.3 0 0.1" rpy="0 1.2 0"/><axis xyz="0 -1 0"/></joint>
  <joint name="f2" type="fixed"><parent link="c"/><child link="c_fixed"/>
    <origin xyz="0.05 0.05 0.05" rpy="0.7 0 -0.3"/></joint>
  <joint name="f3" type="fixed"><parent link="c_fixed"/><child link="c_fixed2"/>
    <origin xyz="-0.1 0.2 0" rpy="0 0 1.5"/></joint>
  <joint name="j4" type="revolute"><parent link="c_fixed2"/><child link="d"/>
    <origin xyz="0.2 0.1 -0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" velocity="1" effort="0"/></joint>
  <joint name="tool_fixed" type="fixed"><parent link="d"/><child link="tool"/>
    <origin xyz="0.0 0.0 0.12" rpy="-0.4 0.3 2.0"/></joint>
</robot>)";

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Row-major memory seen through a column-major view with swapped strides, as the Python
// bindings see a C-ordered numpy array.
Eigen::Map<Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>> view_of(RowMajor& m) {
  return {m.data(), m.rows(), m.cols(), Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(1, m.cols())};
}

struct Case {
  std::string name;
  std::string xml;
};

std::vector<Case> cases() {
  return {{"ur5", read_text(test::robot_file("ur5"))},
          {"scara", read_text(test::robot_file("scara"))},
          {"skewed", kSkewedChain}};
}

// Within the limits, continuous joints within [-pi, pi].
Eigen::VectorXd random_joints(const Robot& robot) {
  const Eigen::VectorXd lower = robot.limits().lower.cwiseMax(-M_PI);
  const Eigen::VectorXd upper = robot.limits().upper.cwiseMin(M_PI);
  return test::random_joints(lower, upper);
}

TEST(RobotKinematics, FramesAndJacobiansMatchKdlSolvers) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Robot robot = Robot::from_urdf_string(c.xml);
    const detail::UrdfChain chain = detail::chain_from_urdf(c.xml, "", "", c.name);
    KDL::ChainFkSolverPos_recursive fk(chain.chain);
    KDL::ChainJntToJacSolver jacobian_solver(chain.chain);
    const int n = robot.n_joints();
    ASSERT_EQ(static_cast<int>(chain.chain.getNrOfJoints()), n);
    KDL::JntArray q(n);
    KDL::Frame frame;
    KDL::Jacobian jacobian(n);
    for (int trial = 0; trial < 300; ++trial) {
      // Copied in, never moved: KDL's buffers must be freed by KDL's allocator.
      const Eigen::VectorXd values = random_joints(robot);
      q.data = values;
      ASSERT_GE(fk.JntToCart(q, frame), 0);
      ASSERT_GE(jacobian_solver.JntToJac(q, jacobian), 0);
      Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) expected(r, k) = frame.M(r, k);
        expected(r, 3) = frame.p(r);
      }
      EXPECT_LT((robot.fk_frame(q.data) - expected).cwiseAbs().maxCoeff(), kTolerance);
      EXPECT_LT((robot.fk_position(q.data) - expected.topRightCorner<3, 1>()).cwiseAbs().maxCoeff(), kTolerance);
      EXPECT_LT((robot.jacobian(q.data) - jacobian.data).cwiseAbs().maxCoeff(), kTolerance);
    }
  }
}

TEST(RobotKinematics, BatchesAndViewsGiveTheSingleCallsBits) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Robot robot = Robot::from_urdf_string(c.xml);
    const int n = robot.n_joints(), rows = 9;
    // Row-major joints, as numpy hands them over, through a strided view.
    RowMajor joint_rows(rows, n);
    for (int i = 0; i < rows; ++i) joint_rows.row(i) = random_joints(robot).transpose();
    const auto joints = view_of(joint_rows);
    const Eigen::MatrixXd positions = robot.fk_positions(joints);
    const std::vector<Eigen::Matrix4d> frames = robot.fk_frames(joints);
    const Eigen::MatrixXd stacked = robot.jacobians(joints);
    // Row-major outputs: a C-ordered (rows, 6, n) array is a (6·rows) × n row-major matrix.
    RowMajor stacked_rows(6 * rows, n), frame_rows(4 * rows, 4), into(6, n);
    robot.jacobians(joints, view_of(stacked_rows));
    robot.fk_frames(joints, view_of(frame_rows));
    ASSERT_EQ(stacked.rows(), 6 * rows);
    for (int i = 0; i < rows; ++i) {
      const Eigen::VectorXd q = joints.row(i).transpose();
      EXPECT_EQ(Eigen::Vector3d(positions.row(i).transpose()), robot.fk_position(q));
      EXPECT_EQ(frames[static_cast<std::size_t>(i)], robot.fk_frame(q));
      EXPECT_EQ(Eigen::Matrix4d(frame_rows.middleRows<4>(4 * i)), robot.fk_frame(q));
      const Eigen::MatrixXd single = robot.jacobian(q);
      EXPECT_EQ(Eigen::MatrixXd(stacked.middleRows(6 * i, 6)), single);
      EXPECT_EQ(Eigen::MatrixXd(stacked_rows.middleRows(6 * i, 6)), single);
      robot.jacobian(q, view_of(into));
      EXPECT_EQ(Eigen::MatrixXd(into), single);
    }
  }
}

TEST(RobotKinematics, OutputsOfTheWrongShapeAreInvalidArgument) {
  const Robot robot = test::ur5();
  const Eigen::MatrixXd joints = Eigen::MatrixXd::Zero(3, 6);
  Eigen::MatrixXd wrong(5, 6);
  EXPECT_THROW(robot.jacobian(Eigen::VectorXd::Zero(6), wrong), InvalidArgument);
  EXPECT_THROW(robot.jacobians(joints, wrong), InvalidArgument);
  EXPECT_THROW(robot.fk_positions(joints, wrong), InvalidArgument);
  EXPECT_THROW(robot.fk_frames(joints, wrong), InvalidArgument);
  EXPECT_EQ(robot.jacobians(Eigen::MatrixXd(0, 6)).rows(), 0);
}

}  // namespace
}  // namespace pi2kcca
