#include "urdf_chain.hpp"

#include <console_bridge/console.h>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include <limits>
#include <mutex>

#include "pi2kcca/errors.hpp"

namespace pi2kcca::detail {
namespace {

// urdfdom reports parse errors through console_bridge, to stderr by default. The core
// prints nothing, so the messages are collected while parsing and the first error goes
// into the exception instead.
class CollectErrors : public console_bridge::OutputHandler {
 public:
  CollectErrors() { console_bridge::useOutputHandler(this); }
  ~CollectErrors() override { console_bridge::restorePreviousOutputHandler(); }
  CollectErrors(const CollectErrors&) = delete;
  CollectErrors& operator=(const CollectErrors&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, const std::string& source) {
  // console_bridge's output handler is process-wide: one parse at a time.
  static std::mutex parse_mutex;
  std::lock_guard<std::mutex> lock(parse_mutex);
  CollectErrors errors;
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {  // urdfdom throws for some malformed numbers
    throw UrdfError(source + ": not a valid URDF: " + e.what());
  }
  if (!model)
    throw UrdfError(source + ": not a valid URDF" +
                    (errors.first_error.empty() ? "" : ": " + errors.first_error));
  return model;
}

KDL::Frame to_kdl(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  const urdf::Vector3& p = pose.position;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w), KDL::Vector(p.x, p.y, p.z));
}

std::string type_name(const urdf::Joint& joint) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FIXED: return "fixed";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    default: return "unknown";
  }
}

// A KDL joint sits at the joint origin (in the parent link's frame) and turns about, or
// slides along, the URDF axis; that axis is given in the joint frame, so it is rotated
// into the parent frame here. The origin itself becomes the segment's tip frame.
KDL::Joint to_kdl(const urdf::Joint& joint, const KDL::Frame& origin, const std::string& source) {
  if (joint.type == urdf::Joint::FIXED) return KDL::Joint(joint.name, KDL::Joint::Fixed);
  const bool rotary = joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS;
  if (!rotary && joint.type != urdf::Joint::PRISMATIC)
    throw UrdfError(source + ": joint '" + joint.name + "' is " + type_name(joint) +
                    "; only revolute, continuous, prismatic and fixed joints are supported");
  const KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
  if (axis.Norm() < 1e-12) throw UrdfError(source + ": joint '" + joint.name + "' has a zero axis");
  return KDL::Joint(joint.name, origin.p, origin.M * (axis / axis.Norm()),
                    rotary ? KDL::Joint::RotAxis : KDL::Joint::TransAxis);
}

// Adds every link below `link` to the tree, and collects the leaves reached through at
// least one moving joint (the candidates for a default tip).
void add_subtree(const urdf::Link& link, bool moved, const std::string& source, KDL::Tree& tree,
                 std::vector<std::string>& moving_leaves) {
  for (const urdf::LinkSharedPtr& child : link.child_links) {
    const urdf::Joint& joint = *child->parent_joint;
    const KDL::Frame origin = to_kdl(joint.parent_to_joint_origin_transform);
    tree.addSegment(KDL::Segment(child->name, to_kdl(joint, origin, source), origin), link.name);
    add_subtree(*child, moved || joint.type != urdf::Joint::FIXED, source, tree, moving_leaves);
  }
  if (link.child_links.empty() && moved) moving_leaves.push_back(link.name);
}

std::string choose_tip(const std::vector<std::string>& moving_leaves, const std::string& base,
                       const std::string& source) {
  if (moving_leaves.size() == 1) return moving_leaves.front();
  if (moving_leaves.empty())
    throw UrdfError(source + ": no link below base link '" + base + "' moves; nothing to control");
  std::string names;
  for (const std::string& leaf : moving_leaves) names += (names.empty() ? "" : ", ") + leaf;
  throw UrdfError(source + ": several tip links below base link '" + base + "' (" + names +
                  "); choose one as tip");
}

JointType joint_type(const urdf::Joint& joint) {
  switch (joint.type) {
    case urdf::Joint::CONTINUOUS: return JointType::Continuous;
    case urdf::Joint::PRISMATIC: return JointType::Prismatic;
    default: return JointType::Revolute;
  }
}

// Names, types and limits of the chain's moving joints, in chain order.
void describe_joints(const std::vector<urdf::JointConstSharedPtr>& joints, UrdfChain& out) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const Eigen::Index n = static_cast<Eigen::Index>(joints.size());
  out.limits = {Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const urdf::Joint& joint = *joints[static_cast<std::size_t>(i)];
    out.joint_names.push_back(joint.name);
    out.joint_types.push_back(joint_type(joint));
    // urdfdom insists on <limit> for revolute and prismatic joints; a continuous joint
    // has no position limits and may lack a velocity limit.
    const bool continuous = joint.type == urdf::Joint::CONTINUOUS;
    out.limits.lower[i] = continuous ? -inf : joint.limits->lower;
    out.limits.upper[i] = continuous ? inf : joint.limits->upper;
    out.limits.velocity[i] = joint.limits ? joint.limits->velocity : inf;
  }
}

}  // namespace

UrdfChain chain_from_urdf(const std::string& xml, const std::string& base, const std::string& tip,
                          const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = parse(xml, source);
  const urdf::LinkConstSharedPtr base_link = base.empty() ? model->getRoot() : model->getLink(base);
  if (!base_link) throw UrdfError(source + ": unknown base link '" + base + "'");

  // Only the subtree below the base becomes a KDL tree: what hangs elsewhere (a
  // floating joint above an arm's base, say) does not matter to this chain.
  KDL::Tree tree(base_link->name);
  std::vector<std::string> moving_leaves;
  add_subtree(*base_link, false, source, tree, moving_leaves);

  UrdfChain out;
  out.base = base_link->name;
  out.tip = tip.empty() ? choose_tip(moving_leaves, out.base, source) : tip;
  if (!model->getLink(out.tip)) throw UrdfError(source + ": unknown tip link '" + out.tip + "'");
  if (out.tip == out.base || tree.getSegments().count(out.tip) == 0)
    throw UrdfError(source + ": tip link '" + out.tip + "' is not below base link '" + out.base + "'");
  tree.getChain(out.base, out.tip, out.chain);

  std::vector<urdf::JointConstSharedPtr> moving_joints;
  for (const KDL::Segment& segment : out.chain.segments)
    if (segment.getJoint().getType() != KDL::Joint::Fixed)
      moving_joints.push_back(model->getJoint(segment.getJoint().getName()));
  describe_joints(moving_joints, out);
  return out;
}

}  // namespace pi2kcca::detail
