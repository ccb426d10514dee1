// Reading URDF: the conversion to KDL (rotated joint origins and axes), chain selection,
// and a typed error with one clear line for every kind of bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/robot.hpp"
#include "robot_test_models.hpp"

namespace pi2kcca {
namespace {

std::string joint_xml(const std::string& name, const std::string& type, const std::string& parent,
                      const std::string& child, const std::string& inner = "") {
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent +
         "'/><child link='" + child + "'/>" + inner + "</joint>";
}

std::string robot_xml(const std::string& links, const std::string& joints) {
  return "<robot name='r'>" + links + joints + "</robot>";
}

const std::string kLimit = "<limit lower='-1' upper='1' velocity='2' effort='0'/>";

// Throws UrdfError whose message contains `needle` and is a single line.
void expect_urdf_error(const std::function<void()>& make, const std::string& needle) {
  try {
    make();
    ADD_FAILURE() << "no UrdfError; expected one mentioning '" << needle << "'";
  } catch (const UrdfError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(needle), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(UrdfConversion, RotatedOriginTurnsTheAxisIntoTheParentFrame) {
  // Joint frame turned by pi/2 about z, axis x in that frame (= y of the parent), and a
  // tool 0.1 m along z of the child.
  const std::string xml = robot_xml(
      "<link name='a'/><link name='b'/><link name='tool'/>",
      joint_xml("j", "revolute", "a", "b",
                "<origin xyz='0.2 0 0' rpy='0 0 1.5707963267948966'/><axis xyz='1 0 0'/>" + kLimit) +
          joint_xml("t", "fixed", "b", "tool", "<origin xyz='0 0 0.1'/>"));
  const Robot robot = Robot::from_urdf_string(xml);
  for (double q : {-0.9, 0.0, 0.4}) {
    const Eigen::Vector3d expected =
        Eigen::Vector3d(0.2, 0, 0) + Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                         (Eigen::AngleAxisd(q, Eigen::Vector3d::UnitX()) *
                                          Eigen::Vector3d(0, 0, 0.1));
    EXPECT_LT((robot.fk_position(Eigen::VectorXd::Constant(1, q)) - expected).norm(), 1e-15);
  }
}

TEST(UrdfConversion, FileAndStringGiveTheSameChain) {
  std::ifstream file(test::robot_file("ur5"));
  const std::string xml((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const Robot from_string = Robot::from_urdf_string(xml);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, 0.2, 1.7);
  EXPECT_EQ(from_string.joint_names(), test::ur5().joint_names());
  EXPECT_EQ(from_string.fk_frame(q), test::ur5().fk_frame(q));
}

TEST(UrdfConversion, ContinuousJointHasNoPositionLimits) {
  const std::string xml = robot_xml(
      "<link name='a'/><link name='b'/>",
      joint_xml("spin", "continuous", "a", "b", "<axis xyz='0 0 1'/><limit velocity='4' effort='0'/>"));
  const Robot robot = Robot::from_urdf_string(xml);
  EXPECT_EQ(robot.joint_types().at(0), JointType::Continuous);
  EXPECT_EQ(to_string(robot.joint_types().at(0)), "continuous");
  EXPECT_TRUE(std::isinf(robot.limits().lower[0]) && robot.limits().lower[0] < 0);
  EXPECT_TRUE(std::isinf(robot.limits().upper[0]) && robot.limits().upper[0] > 0);
  EXPECT_EQ(robot.limits().velocity[0], 4.0);
  EXPECT_TRUE(robot.within_limits(Eigen::VectorXd::Constant(1, 100.0)));
}

TEST(UrdfConversion, ExplicitSubChain) {
  const Robot robot = Robot::from_urdf_file(test::robot_file("ur5"), "upper_arm_link", "wrist_2_link");
  EXPECT_EQ(robot.joint_names(), (std::vector<std::string>{"elbow_joint", "wrist_1_joint", "wrist_2_joint"}));
}

TEST(UrdfConversion, FloatingJointAboveTheBaseDoesNotMatter) {
  const std::string xml = robot_xml(
      "<link name='world'/><link name='a'/><link name='b'/>",
      joint_xml("free", "floating", "world", "a") +
          joint_xml("j", "prismatic", "a", "b", "<axis xyz='0 0 1'/>" + kLimit));
  const Robot robot = Robot::from_urdf_string(xml, "a");
  EXPECT_EQ(robot.joint_types(), std::vector<JointType>{JointType::Prismatic});
  EXPECT_LT((robot.fk_position(Eigen::VectorXd::Constant(1, 0.5)) - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-15);
}

TEST(UrdfErrors, MissingFile) {
  expect_urdf_error([] { Robot::from_urdf_file("/nonexistent/robot.urdf"); }, "/nonexistent/robot.urdf");
}

TEST(UrdfErrors, MalformedXml) {
  expect_urdf_error([] { Robot::from_urdf_string("<robot name='r'><link name='a'>"); }, "not a valid URDF");
  expect_urdf_error([] { Robot::from_urdf_string("not xml at all"); }, "not a valid URDF");
}

TEST(UrdfErrors, UnknownBaseOrTip) {
  const std::string path = test::robot_file("ur5");
  expect_urdf_error([&] { Robot::from_urdf_file(path, "no_such_link"); }, "unknown base link 'no_such_link'");
  expect_urdf_error([&] { Robot::from_urdf_file(path, "", "no_such_tip"); }, "unknown tip link 'no_such_tip'");
}

TEST(UrdfErrors, TipNotBelowBase) {
  const std::string path = test::robot_file("ur5");
  expect_urdf_error([&] { Robot::from_urdf_file(path, "tool0", "base_link"); }, "is not below base link");
  expect_urdf_error([&] { Robot::from_urdf_file(path, "base", "tool0"); }, "is not below base link");
  expect_urdf_error([&] { Robot::from_urdf_file(path, "tool0", "tool0"); }, "is not below base link");
}

TEST(UrdfErrors, UnsupportedJointTypes) {
  for (const std::string type : {"floating", "planar"}) {
    const std::string xml = robot_xml("<link name='a'/><link name='b'/>",
                                      joint_xml("odd", type, "a", "b", "<axis xyz='0 0 1'/>"));
    expect_urdf_error([&] { Robot::from_urdf_string(xml); }, "joint 'odd' is " + type);
  }
}

TEST(UrdfErrors, SeveralTipsAreListed) {
  const std::string xml = robot_xml(
      "<link name='a'/><link name='left'/><link name='right'/>",
      joint_xml("l", "revolute", "a", "left", kLimit) + joint_xml("r", "revolute", "a", "right", kLimit));
  expect_urdf_error([&] { Robot::from_urdf_string(xml); }, "(left, right)");
  EXPECT_EQ(Robot::from_urdf_string(xml, "", "right").joint_names(), std::vector<std::string>{"r"});
}

TEST(UrdfErrors, ChainWithoutMovingJoints) {
  const std::string xml = robot_xml("<link name='a'/><link name='b'/>", joint_xml("f", "fixed", "a", "b"));
  expect_urdf_error([&] { Robot::from_urdf_string(xml); }, "moves");
}

// A serial chain of `joints` revolute joints l0 -> l1 -> ... -> l<joints>.
std::string serial_chain(int joints) {
  std::string links = "<link name='l0'/>", chain;
  for (int i = 0; i < joints; ++i) {
    const std::string parent = "l" + std::to_string(i), child = "l" + std::to_string(i + 1);
    links += "<link name='" + child + "'/>";
    chain += joint_xml("j" + std::to_string(i), "revolute", parent, child,
                       "<origin xyz='0.001 0 0'/><axis xyz='0 0 1'/>" + kLimit);
  }
  return robot_xml(links, chain);
}

TEST(UrdfLimits, LongChainIsConvertedWithoutRecursion) {
  // 9000 joints overflowed the stack of the recursive conversion; the explicit stack
  // handles them, and FK at q = 0 is the sum of the offsets along x.
  const Robot robot = Robot::from_urdf_string(serial_chain(9000));
  EXPECT_EQ(robot.n_joints(), 9000);
  EXPECT_NEAR(robot.fk_position(Eigen::VectorXd::Zero(9000)).x(), 9.0, 1e-9);
}

TEST(UrdfLimits, ModelBeyondTheLinkLimitIsRefused) {
  expect_urdf_error([] { Robot::from_urdf_string(serial_chain(max_urdf_links)); },
                    "more than the 10000 a model may have");
}

TEST(UrdfLimits, TextBeyondTheSizeLimitIsRefusedBeforeParsing) {
  const std::string huge = robot_xml("<link name='a'/>", "") + std::string(max_urdf_bytes, ' ');
  expect_urdf_error([&] { Robot::from_urdf_string(huge); }, "too large for a URDF");
}

TEST(UrdfErrors, CycleOfLinksIsRefused) {
  // The SCARA's first joint hung on its tool: from link1 the links go round in a cycle.
  std::ifstream file(test::robot_file("scara"));
  std::string xml((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  xml.replace(xml.find("<parent link=\"base_link\"/>"), 26, "<parent link=\"tool0\"/>");
  expect_urdf_error([&] { Robot::from_urdf_string(xml, "link1"); }, "the links form a cycle");
}

TEST(UrdfErrors, DevicesDirectoriesAndNulPathsAreRefused) {
  expect_urdf_error([] { Robot::from_urdf_file("/dev/zero"); }, "/dev/zero: not a regular file");
  expect_urdf_error([] { Robot::from_urdf_file("/tmp"); }, "/tmp: not a regular file");
  expect_urdf_error([] { Robot::from_urdf_file(test::robot_file("scara") + std::string(1, '\0') + "x"); },
                    "NUL byte");
}

TEST(UrdfErrors, NamesThatAreNotUtf8AreRefused) {
  const std::string xml = robot_xml("<link name='a'/><link name='b\xE9'/>",
                                    joint_xml("j", "revolute", "a", "b\xE9", "<axis xyz='0 0 1'/>" + kLimit));
  expect_urdf_error([&] { Robot::from_urdf_string(xml); }, "link name 'b\\xE9' is not UTF-8 text");
}

TEST(UrdfErrors, LimitsAndGeometryThatGiveNoFiniteKinematics) {
  const auto one_joint = [](const std::string& inner) {
    return robot_xml("<link name='a'/><link name='b'/>", joint_xml("j", "revolute", "a", "b", inner));
  };
  const std::string axis = "<axis xyz='0 0 1'/>";
  expect_urdf_error([&] { Robot::from_urdf_string(one_joint(axis + "<limit lower='1' upper='-1' velocity='1' effort='0'/>")); },
                    "joint 'j' has limit lower = 1.000000 above upper = -1.000000");
  expect_urdf_error([&] { Robot::from_urdf_string(one_joint(axis + "<limit lower='-1' upper='1' velocity='-1' effort='0'/>")); },
                    "negative or NaN velocity limit");
  expect_urdf_error([&] { Robot::from_urdf_string(one_joint("<origin xyz='1e300 0 0'/>" + axis + kLimit)); },
                    "origin offset beyond");
  expect_urdf_error([&] { Robot::from_urdf_string(one_joint("<axis xyz='1e300 1e300 0'/>" + kLimit)); },
                    "has a zero, huge or non-finite axis");
}

TEST(UrdfKinematics, OverflowingJointValuesAreAnError) {
  // Two prismatic joints pushed to 1e308 each: the tool point would be inf.
  const std::string slide = "<axis xyz='1 0 0'/><limit lower='-1' upper='1' velocity='1' effort='0'/>";
  const Robot robot = Robot::from_urdf_string(robot_xml(
      "<link name='a'/><link name='b'/><link name='c'/>",
      joint_xml("s1", "prismatic", "a", "b", slide) + joint_xml("s2", "prismatic", "b", "c", slide)));
  const Eigen::Vector2d q(1e308, 1e308);
  EXPECT_THROW(robot.fk_position(q), InvalidArgument);
  EXPECT_THROW(robot.fk_frame(q), InvalidArgument);
  EXPECT_THROW(robot.jacobian(q), InvalidArgument);  // it refers to the tool point
  EXPECT_TRUE(robot.fk_position(Eigen::Vector2d(1.0, 2.0)).isApprox(Eigen::Vector3d(3, 0, 0)));
}

}  // namespace
}  // namespace pi2kcca
