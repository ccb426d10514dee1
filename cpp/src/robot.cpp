#include "pi2kcca/robot.hpp"

#include <filesystem>
#include <fstream>

#include "kdl_eigen.hpp"
#include "pi2kcca/checks.hpp"
#include "pi2kcca/errors.hpp"
#include "robot_workspace.hpp"

namespace pi2kcca {

std::string to_string(JointType type) {
  switch (type) {
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
  }
  return "unknown";
}

// --- construction -------------------------------------------------------------------

Robot::Robot(std::shared_ptr<const detail::UrdfChain> model) : model_(std::move(model)) {}

namespace {

void check_urdf_size(std::uintmax_t bytes, const std::string& source) {
  if (bytes > max_urdf_bytes)
    throw UrdfError(source + ": more than " + std::to_string(max_urdf_bytes) +
                    " bytes, too large for a URDF");
}

// The file's text, refused before reading when it is not a regular file (a device or a
// pipe could be endless) or larger than max_urdf_bytes.
std::string read_urdf_file(const std::string& path) {
  if (path.find('\0') != std::string::npos) throw UrdfError("URDF path contains a NUL byte");
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) throw UrdfError(path + ": cannot open URDF file");
  if (!std::filesystem::is_regular_file(status)) throw UrdfError(path + ": not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw UrdfError(path + ": cannot open URDF file");
  check_urdf_size(size, path);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw UrdfError(path + ": cannot open URDF file");
  // At most one byte more than the size seen, so a file that grows meanwhile cannot make
  // the read unbounded (and is still refused when it passed the limit).
  std::string text(static_cast<std::size_t>(size) + 1, '\0');
  file.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(file.gcount()));
  check_urdf_size(text.size(), path);
  return text;
}

}  // namespace

Robot Robot::from_urdf_string(const std::string& xml, const std::string& base,
                              const std::string& tip) {
  check_urdf_size(xml.size(), "URDF string");
  return Robot(std::make_shared<const detail::UrdfChain>(
      detail::chain_from_urdf(xml, base, tip, "URDF string")));
}

Robot Robot::from_urdf_file(const std::string& path, const std::string& base,
                            const std::string& tip) {
  const std::string text = read_urdf_file(path);
  return Robot(std::make_shared<const detail::UrdfChain>(
      detail::chain_from_urdf(text, base, tip, path)));
}

RobotWorkspace::RobotWorkspace(const Robot& robot) : impl_(std::make_unique<Impl>(robot.model_)) {}
RobotWorkspace::~RobotWorkspace() = default;
RobotWorkspace::RobotWorkspace(RobotWorkspace&&) noexcept = default;
RobotWorkspace& RobotWorkspace::operator=(RobotWorkspace&&) noexcept = default;

// --- description --------------------------------------------------------------------

int Robot::n_joints() const { return static_cast<int>(model_->joint_names.size()); }
const std::string& Robot::base_link() const { return model_->base; }
const std::string& Robot::tip_link() const { return model_->tip; }
const std::vector<std::string>& Robot::joint_names() const { return model_->joint_names; }
const std::vector<JointType>& Robot::joint_types() const { return model_->joint_types; }
const JointLimits& Robot::limits() const { return model_->limits; }

bool Robot::within_limits(const Eigen::VectorXd& q, double tolerance) const {
  check_joint_vector(q, "joint vector");
  const JointLimits& limits = model_->limits;
  return ((q.array() >= limits.lower.array() - tolerance) &&
          (q.array() <= limits.upper.array() + tolerance))
      .all();
}

void Robot::check_joint_vector(const Eigen::VectorXd& q, const char* what) const {
  if (q.size() != n_joints())
    throw InvalidArgument(std::string(what) + " has " + std::to_string(q.size()) +
                          " entries, the chain " + model_->base + " -> " + model_->tip + " has " +
                          std::to_string(n_joints()) + " joints");
  require_finite(q, what);
}

RobotWorkspace::Impl& Robot::checked(RobotWorkspace& workspace) const {
  if (!workspace.impl_) throw InvalidArgument("workspace was moved from");
  if (workspace.impl_->model != model_)
    throw InvalidArgument("workspace was made for another robot");
  return *workspace.impl_;
}

// --- kinematics ---------------------------------------------------------------------

namespace {

// Finite joint values can still overflow forward kinematics (prismatic joints at 1e308):
// a result leaves the core finite or not at all.
template <typename Matrix>
Matrix finite_kinematics(Matrix result, const char* what) {
  if (!result.allFinite())
    throw InvalidArgument(std::string(what) + " is too large: the kinematics overflowed");
  return result;
}

}  // namespace

Eigen::Matrix4d Robot::fk_frame(const Eigen::VectorXd& q, RobotWorkspace& workspace) const {
  check_joint_vector(q, "joint vector");
  return finite_kinematics(detail::to_eigen(checked(workspace).tip_frame(q)), "joint vector");
}

Eigen::Vector3d Robot::fk_position(const Eigen::VectorXd& q, RobotWorkspace& workspace) const {
  check_joint_vector(q, "joint vector");
  const KDL::Vector& p = checked(workspace).tip_frame(q).p;
  return finite_kinematics(Eigen::Vector3d(p.x(), p.y(), p.z()), "joint vector");
}

Eigen::MatrixXd Robot::jacobian(const Eigen::VectorXd& q, RobotWorkspace& workspace) const {
  check_joint_vector(q, "joint vector");
  RobotWorkspace::Impl& ws = checked(workspace);
  if (ws.jacobian_solver.JntToJac(ws.joints(q), ws.jacobian) < 0)
    throw Error("KDL Jacobian failed");
  return finite_kinematics(Eigen::MatrixXd(ws.jacobian.data), "joint vector");
}

RobotWorkspace& Robot::thread_workspace() const {
  // Calls without a workspace reuse one per thread, made for the robot this thread used
  // last, instead of copying the chain and building KDL's solvers on every call. The
  // cached workspace holds that robot's model alive until the thread uses another robot
  // or ends; none of the calls that use it call each other, so it is never re-entered.
  thread_local std::unique_ptr<RobotWorkspace> cached;
  if (!cached || cached->impl_->model != model_) cached = std::make_unique<RobotWorkspace>(*this);
  return *cached;
}

Eigen::Matrix4d Robot::fk_frame(const Eigen::VectorXd& q) const {
  RobotWorkspace& workspace = thread_workspace();
  return fk_frame(q, workspace);
}

Eigen::Vector3d Robot::fk_position(const Eigen::VectorXd& q) const {
  RobotWorkspace& workspace = thread_workspace();
  return fk_position(q, workspace);
}

Eigen::MatrixXd Robot::jacobian(const Eigen::VectorXd& q) const {
  RobotWorkspace& workspace = thread_workspace();
  return jacobian(q, workspace);
}

Eigen::MatrixXd Robot::fk_positions(const Eigen::MatrixXd& joints) const {
  require_shape(joints, -1, n_joints(), "joint batch");
  RobotWorkspace& workspace = thread_workspace();
  Eigen::MatrixXd positions(joints.rows(), 3);
  Eigen::VectorXd q(n_joints());
  for (Eigen::Index i = 0; i < joints.rows(); ++i) {
    q = joints.row(i).transpose();
    positions.row(i) = fk_position(q, workspace).transpose();
  }
  return positions;
}

std::vector<Eigen::Matrix4d> Robot::fk_frames(const Eigen::MatrixXd& joints) const {
  require_shape(joints, -1, n_joints(), "joint batch");
  RobotWorkspace& workspace = thread_workspace();
  std::vector<Eigen::Matrix4d> frames(static_cast<std::size_t>(joints.rows()));
  Eigen::VectorXd q(n_joints());
  for (Eigen::Index i = 0; i < joints.rows(); ++i) {
    q = joints.row(i).transpose();
    frames[static_cast<std::size_t>(i)] = fk_frame(q, workspace);
  }
  return frames;
}

}  // namespace pi2kcca
