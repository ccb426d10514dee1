#pragma once
// A serial kinematic chain read from a URDF: forward kinematics and the geometric
// Jacobian in one pass over the chain's moving joints (the project's own, checked against
// KDL's solvers), inverse kinematics by Orocos KDL. KDL and urdfdom stay behind a pimpl;
// the interface speaks Eigen.
//
// Thread safety: a Robot is immutable after construction, and every const method may
// be called from several threads at once. FK and the Jacobian read only the immutable
// model and allocate nothing beyond a returned matrix (the overloads that write into a
// caller's matrix allocate nothing at all). IK runs KDL's solver, whose joints cache
// their last pose in `mutable` members, so a KDL chain must never be shared between
// threads: IK uses a RobotWorkspace (its own copy of the chain) kept per thread for the
// robot that thread used last (rebuilt when it switches robots). The FK and Jacobian
// overloads that take a workspace remain for callers written against them: they check
// that it belongs to this robot and compute as the others do.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pi2kcca {

/// Views that bind Eigen vectors and matrices of either storage order, their blocks, and
/// maps of numpy buffers (any strides) without a copy.
using JointVectorView = Eigen::Ref<const Eigen::VectorXd, 0, Eigen::InnerStride<>>;
using ConstMatrixView =
    Eigen::Ref<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using MatrixView = Eigen::Ref<Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

/// Limits of what a URDF may hold, checked before (size) or right after parsing, so that
/// no input can exhaust memory or the stack: a robot description is kilobytes with tens
/// of links, these are orders of magnitude beyond.
inline constexpr std::size_t max_urdf_bytes = 16u << 20;  ///< 16 MiB of URDF text
inline constexpr int max_urdf_links = 10'000;             ///< links in one model
inline constexpr double max_urdf_offset = 1e6;            ///< |joint origin offset| in m

/// URDF joint types that a chain may contain as moving joints (fixed joints are folded
/// into the link frames; floating and planar joints are rejected).
enum class JointType { Revolute, Continuous, Prismatic };

/// The URDF name of a joint type: "revolute", "continuous" or "prismatic".
std::string to_string(JointType type);

/// Per moving joint of the chain, in chain order. Continuous joints have lower = -inf
/// and upper = +inf. Units: rad (rad/s) for rotary joints, m (m/s) for prismatic ones.
struct JointLimits {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  Eigen::VectorXd velocity;
};

/// Options of inverse kinematics (Levenberg–Marquardt, KDL ChainIkSolverPos_LMA).
struct IkOptions {
  /// Largest accepted distance (m) between the reached and the requested tool point.
  double position_tolerance = 1e-9;
  /// Largest accepted rotation angle (rad) between reached and requested frame
  /// (full-pose IK only).
  double orientation_tolerance = 1e-9;
  /// Iterations of one LMA solve.
  int max_iterations = 500;
  /// LMA can stall in a local minimum; after a failed solve from the seed, up to this
  /// many further solves start from joint vectors drawn uniformly within the limits
  /// (continuous joints within [-pi, pi]).
  int random_restarts = 50;
  /// Seed of the restart draws (std::mt19937_64), so a call is deterministic.
  std::uint64_t restart_seed = 1;
};

class Robot;
namespace detail {
struct UrdfChain;
}

/// Mutable scratch space for one thread's IK: a private copy of the KDL chain and a
/// Jacobian buffer. Made for one Robot and usable only with it; not to be shared between
/// threads. Movable, not copyable.
class RobotWorkspace {
 public:
  explicit RobotWorkspace(const Robot& robot);
  ~RobotWorkspace();
  RobotWorkspace(RobotWorkspace&&) noexcept;
  RobotWorkspace& operator=(RobotWorkspace&&) noexcept;
  RobotWorkspace(const RobotWorkspace&) = delete;
  RobotWorkspace& operator=(const RobotWorkspace&) = delete;

  struct Impl;  // opaque: defined inside the core

 private:
  friend class Robot;
  std::unique_ptr<Impl> impl_;
};

/// The kinematic chain from a base link to a tip link of a URDF model. All frames and
/// positions are expressed in the base link's frame; the tool point is the origin of
/// the tip link's frame.
class Robot {
 public:
  /// Reads a URDF file. `base` defaults to the URDF root link. `tip` defaults to the
  /// single leaf link below `base` that is reached through at least one moving joint
  /// (frames hung on the base by fixed joints alone, such as the UR5's "base", are not
  /// candidates); when there are several such leaves the error lists them.
  /// Throws UrdfError for a missing file, a path with a NUL byte, a file that is not a
  /// regular file or exceeds max_urdf_bytes, malformed XML, a model beyond max_urdf_links
  /// or whose links form a cycle, names that are not UTF-8, an unknown base or tip, a tip
  /// not below the base, an unsupported joint type (floating, planar) on the chain, a
  /// non-finite or huge origin or axis, or a limit with lower > upper.
  static Robot from_urdf_file(const std::string& path, const std::string& base = "",
                              const std::string& tip = "");
  /// Same as from_urdf_file for URDF text.
  static Robot from_urdf_string(const std::string& xml, const std::string& base = "",
                                const std::string& tip = "");

  int n_joints() const;
  const std::string& base_link() const;
  const std::string& tip_link() const;
  /// Names of the moving joints from base to tip.
  const std::vector<std::string>& joint_names() const;
  const std::vector<JointType>& joint_types() const;
  const JointLimits& limits() const;
  /// True when every entry of q lies within [lower - tolerance, upper + tolerance].
  /// Throws InvalidArgument for a wrong size or NaN.
  bool within_limits(const Eigen::VectorXd& q, double tolerance = 0.0) const;

  /// Tool point (3) for joint vector q (n). Throws InvalidArgument for a wrong size or
  /// NaN/inf, or when the kinematics overflow (prismatic joints at 1e308).
  Eigen::Vector3d fk_position(const JointVectorView& q) const;
  Eigen::Vector3d fk_position(const JointVectorView& q, RobotWorkspace& workspace) const;
  /// Tip frame (4x4 homogeneous transform) for joint vector q.
  Eigen::Matrix4d fk_frame(const JointVectorView& q) const;
  Eigen::Matrix4d fk_frame(const JointVectorView& q, RobotWorkspace& workspace) const;
  /// Tool points for a batch of joint vectors: (steps x n) -> (steps x 3).
  Eigen::MatrixXd fk_positions(const ConstMatrixView& joints) const;
  /// The same into `positions` (steps x 3), allocating nothing. Every argument is checked
  /// before anything is written; on an overflow (InvalidArgument) `positions` is partly
  /// written.
  void fk_positions(const ConstMatrixView& joints, MatrixView positions) const;
  /// Tip frames for a batch of joint vectors: (steps x n) -> steps 4x4 transforms.
  std::vector<Eigen::Matrix4d> fk_frames(const ConstMatrixView& joints) const;
  /// The same into `frames` ((4·steps) x 4: rows 4i … 4i+3 are row i's frame).
  void fk_frames(const ConstMatrixView& joints, MatrixView frames) const;

  /// Geometric Jacobian (6 x n) at the tool point, in the base frame: rows 0-2 the
  /// linear velocity, rows 3-5 the angular velocity, per unit joint velocity.
  Eigen::MatrixXd jacobian(const JointVectorView& q) const;
  Eigen::MatrixXd jacobian(const JointVectorView& q, RobotWorkspace& workspace) const;
  /// The same into `out` (6 x n), allocating nothing.
  void jacobian(const JointVectorView& q, MatrixView out) const;
  /// Jacobians of a batch of joint vectors, stacked: (steps x n) -> (6·steps) x n, rows
  /// 6i … 6i+5 being row i's Jacobian.
  Eigen::MatrixXd jacobians(const ConstMatrixView& joints) const;
  /// The same into `out` ((6·steps) x n), allocating nothing.
  void jacobians(const ConstMatrixView& joints, MatrixView out) const;

  /// Joint vector within the limits whose tool point is `position` (3), searched from
  /// `seed` (n), then from random restarts (see IkOptions); each LMA solve is finished
  /// by a few Gauss-Newton steps on the exact error. Revolute joints are moved by whole
  /// turns into their limits where that is possible, continuous ones into [-pi, pi].
  /// Throws IkError when no solve reaches the tolerance within the limits (never returns
  /// an unconverged answer), InvalidArgument for bad arguments.
  Eigen::VectorXd ik_position(const Eigen::Vector3d& position, const Eigen::VectorXd& seed,
                              const IkOptions& options = {}) const;
  /// Same for a full tip frame (4x4 homogeneous transform with a rotation block).
  Eigen::VectorXd ik_pose(const Eigen::Matrix4d& pose, const Eigen::VectorXd& seed,
                          const IkOptions& options = {}) const;

  // Copies share the immutable model, so copying is cheap. No move operations: a
  // moved-from Robot would have no model; rvalues are copied instead.
  Robot(const Robot&) = default;
  Robot& operator=(const Robot&) = default;

 private:
  friend class RobotWorkspace;
  explicit Robot(std::shared_ptr<const detail::UrdfChain> model);
  void check_joint_vector(const JointVectorView& q, const char* what) const;
  void check_joint_batch(const ConstMatrixView& joints) const;
  /// This thread's reusable workspace for the calls made without one.
  RobotWorkspace& thread_workspace() const;
  /// The workspace's insides, after checking that it was made for this robot.
  RobotWorkspace::Impl& checked(RobotWorkspace& workspace) const;
  Eigen::VectorXd solve_ik(const Eigen::Matrix4d& target, bool position_only,
                           const Eigen::VectorXd& seed, const IkOptions& options) const;
  std::shared_ptr<const detail::UrdfChain> model_;
};

}  // namespace pi2kcca
