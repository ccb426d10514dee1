#include "pi2kcca/robot.hpp"

#include <filesystem>
#include <fstream>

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

void Robot::check_joint_vector(const JointVectorView& q, const char* what) const {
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

// Every entry finite: x·0 is 0 for finite x and NaN for ±inf and NaN, and zeros sum
// without overflow. The view is walked in memory order: a Jacobian written into a
// row-major numpy array is a view whose columns step a row apart, which Eigen's
// allFinite walks column by column (this walk takes about 140 instructions fewer per
// Python Jacobian call, 5 552 → 5 414).
template <typename Matrix>
bool all_entries_finite(const Matrix& m) {
  double zero = 0.0;
  if (m.innerStride() <= m.outerStride()) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) zero += m(i, j) * 0.0;
  } else {
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) zero += m(i, j) * 0.0;
  }
  return zero == 0.0;
}

// Finite joint values can still overflow forward kinematics (prismatic joints at 1e308):
// a result leaves the core finite or not at all.
template <typename Matrix>
const Matrix& finite_kinematics(const Matrix& result) {
  if (!all_entries_finite(result))
    throw InvalidArgument("joint vector is too large: the kinematics overflowed");
  return result;
}

Eigen::Matrix4d homogeneous(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
  Eigen::Matrix4d frame;
  frame << rotation, position, Eigen::RowVector4d(0, 0, 0, 1);
  return frame;
}

}  // namespace

void Robot::check_joint_batch(const ConstMatrixView& joints) const {
  require_shape(joints, -1, n_joints(), "joint batch");
  require_finite(joints, "joint batch");
}

Eigen::Vector3d Robot::fk_position(const JointVectorView& q) const {
  check_joint_vector(q, "joint vector");
  return finite_kinematics(model_->kinematics.tip_position(q));
}

Eigen::Matrix4d Robot::fk_frame(const JointVectorView& q) const {
  check_joint_vector(q, "joint vector");
  Eigen::Matrix3d rotation;
  Eigen::Vector3d position;
  model_->kinematics.tip_frame(q, rotation, position);
  return finite_kinematics(homogeneous(rotation, position));
}

void Robot::jacobian(const JointVectorView& q, MatrixView out) const {
  check_joint_vector(q, "joint vector");
  require_shape(out, 6, n_joints(), "Jacobian output");
  // A Jacobian refers to the tool point: where that overflows, so does the question.
  finite_kinematics(model_->kinematics.jacobian(q, out));
  finite_kinematics(out);
}

Eigen::MatrixXd Robot::jacobian(const JointVectorView& q) const {
  Eigen::MatrixXd out(6, n_joints());
  jacobian(q, out);
  return out;
}

Eigen::Vector3d Robot::fk_position(const JointVectorView& q, RobotWorkspace& workspace) const {
  checked(workspace);
  return fk_position(q);
}

Eigen::Matrix4d Robot::fk_frame(const JointVectorView& q, RobotWorkspace& workspace) const {
  checked(workspace);
  return fk_frame(q);
}

Eigen::MatrixXd Robot::jacobian(const JointVectorView& q, RobotWorkspace& workspace) const {
  checked(workspace);
  return jacobian(q);
}

RobotWorkspace& Robot::thread_workspace() const {
  // IK reuses one workspace per thread, made for the robot this thread used last,
  // instead of copying the chain on every call. The cached workspace holds that robot's
  // model alive until the thread uses another robot or ends; IK never re-enters it.
  thread_local std::unique_ptr<RobotWorkspace> cached;
  if (!cached || cached->impl_->model != model_) cached = std::make_unique<RobotWorkspace>(*this);
  return *cached;
}

void Robot::fk_positions(const ConstMatrixView& joints, MatrixView positions) const {
  check_joint_batch(joints);
  require_shape(positions, joints.rows(), 3, "positions output");
  for (Eigen::Index i = 0; i < joints.rows(); ++i)
    positions.row(i) = model_->kinematics.tip_position(joints.row(i).transpose()).transpose();
  finite_kinematics(positions);
}

Eigen::MatrixXd Robot::fk_positions(const ConstMatrixView& joints) const {
  Eigen::MatrixXd positions(joints.rows(), 3);
  fk_positions(joints, positions);
  return positions;
}

void Robot::fk_frames(const ConstMatrixView& joints, MatrixView frames) const {
  check_joint_batch(joints);
  require_shape(frames, 4 * joints.rows(), 4, "frames output");
  Eigen::Matrix3d rotation;
  Eigen::Vector3d position;
  for (Eigen::Index i = 0; i < joints.rows(); ++i) {
    model_->kinematics.tip_frame(joints.row(i).transpose(), rotation, position);
    frames.middleRows<4>(4 * i) = homogeneous(rotation, position);
  }
  finite_kinematics(frames);
}

std::vector<Eigen::Matrix4d> Robot::fk_frames(const ConstMatrixView& joints) const {
  Eigen::MatrixXd stacked(4 * joints.rows(), 4);
  fk_frames(joints, stacked);
  std::vector<Eigen::Matrix4d> frames(static_cast<std::size_t>(joints.rows()));
  for (std::size_t i = 0; i < frames.size(); ++i)
    frames[i] = stacked.middleRows<4>(4 * static_cast<Eigen::Index>(i));
  return frames;
}

void Robot::jacobians(const ConstMatrixView& joints, MatrixView out) const {
  check_joint_batch(joints);
  require_shape(out, 6 * joints.rows(), n_joints(), "Jacobians output");
  for (Eigen::Index i = 0; i < joints.rows(); ++i)
    finite_kinematics(model_->kinematics.jacobian(joints.row(i).transpose(), out.middleRows(6 * i, 6)));
  finite_kinematics(out);
}

Eigen::MatrixXd Robot::jacobians(const ConstMatrixView& joints) const {
  Eigen::MatrixXd out(6 * joints.rows(), n_joints());
  jacobians(joints, out);
  return out;
}

}  // namespace pi2kcca
