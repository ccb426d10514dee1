#include "urdf_chain.hpp"

#include <console_bridge/console.h>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_set>

#include "pi2kcca/errors.hpp"
#include "utf8.hpp"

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

// Every name that may reach a message or Python must be UTF-8 text; a model beyond
// max_urdf_links is refused before anything walks it.
void check_model(const urdf::ModelInterface& model, const std::string& source) {
  if (model.links_.size() > static_cast<std::size_t>(max_urdf_links))
    throw UrdfError(source + ": " + std::to_string(model.links_.size()) + " links, more than the " +
                    std::to_string(max_urdf_links) + " a model may have");
  for (const auto& [name, link] : model.links_)
    if (!is_utf8(name)) throw UrdfError(source + ": link name '" + printable(name) + "' is not UTF-8 text");
  for (const auto& [name, joint] : model.joints_)
    if (!is_utf8(name)) throw UrdfError(source + ": joint name '" + printable(name) + "' is not UTF-8 text");
}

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
                    (errors.first_error.empty() ? "" : ": " + printable(errors.first_error)));
  return model;
}

// A joint origin; its offset is bounded (max_urdf_offset) so that forward kinematics of
// finite joint values stays finite.
KDL::Frame to_kdl(const urdf::Pose& pose, const std::string& joint, const std::string& source) {
  const urdf::Rotation& r = pose.rotation;
  const urdf::Vector3& p = pose.position;
  for (double v : {p.x, p.y, p.z})
    if (!(std::abs(v) <= max_urdf_offset))
      throw UrdfError(source + ": joint '" + joint + "' has an origin offset beyond " +
                      std::to_string(max_urdf_offset) + " m or not finite");
  for (double v : {r.x, r.y, r.z, r.w})
    if (!std::isfinite(v)) throw UrdfError(source + ": joint '" + joint + "' has a non-finite origin rotation");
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
  const double norm = axis.Norm();
  if (!(norm >= 1e-12 && norm <= 1e12))
    throw UrdfError(source + ": joint '" + joint.name + "' has a zero, huge or non-finite axis");
  return KDL::Joint(joint.name, origin.p, origin.M * (axis / norm),
                    rotary ? KDL::Joint::RotAxis : KDL::Joint::TransAxis);
}

// Adds every link below `base` to the tree, and collects the leaves reached through at
// least one moving joint (the candidates for a default tip). Iterative (depth-first with
// an explicit stack), so a long chain cannot overflow the call stack; a link met twice
// means the links form a cycle, which urdfdom does not reject on its own.
void add_subtree(const urdf::Link& base, const std::string& source, KDL::Tree& tree,
                 std::vector<std::string>& moving_leaves) {
  struct Pending {
    const urdf::Link* link;
    bool moved;  // reached through a moving joint
  };
  std::vector<Pending> stack{{&base, false}};
  std::unordered_set<const urdf::Link*> seen{&base};
  while (!stack.empty()) {
    const Pending at = stack.back();
    stack.pop_back();
    if (at.link->child_links.empty() && at.moved) moving_leaves.push_back(at.link->name);
    // Children in reverse, so that they come off the stack in the file's order.
    for (auto child = at.link->child_links.rbegin(); child != at.link->child_links.rend(); ++child) {
      if (!seen.insert(child->get()).second)
        throw UrdfError(source + ": the links form a cycle through link '" + (*child)->name + "'");
      const urdf::Joint& joint = *(*child)->parent_joint;
      const KDL::Frame origin = to_kdl(joint.parent_to_joint_origin_transform, joint.name, source);
      tree.addSegment(KDL::Segment((*child)->name, to_kdl(joint, origin, source), origin), at.link->name);
      stack.push_back({child->get(), at.moved || joint.type != urdf::Joint::FIXED});
    }
  }
}

std::string choose_tip(const std::vector<std::string>& moving_leaves, const std::string& base,
                       const std::string& source) {
  if (moving_leaves.size() == 1) return moving_leaves.front();
  if (moving_leaves.empty())
    throw UrdfError(source + ": no link below base link '" + base + "' moves; nothing to control");
  std::string names;
  for (const std::string& leaf : moving_leaves) names += (names.empty() ? "" : ", ") + leaf;
  // The list of many leaves is cut short: the message stays one readable line.
  if (names.size() > 300) names = names.substr(0, 300) + ", ...";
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
void describe_joints(const std::vector<urdf::JointConstSharedPtr>& joints, const std::string& source,
                     UrdfChain& out) {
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
    if (!(out.limits.lower[i] <= out.limits.upper[i]) || std::isnan(out.limits.lower[i]))
      throw UrdfError(source + ": joint '" + joint.name + "' has limit lower = " +
                      std::to_string(out.limits.lower[i]) + " above upper = " +
                      std::to_string(out.limits.upper[i]) + " (or not a number)");
    if (!(out.limits.velocity[i] >= 0.0))
      throw UrdfError(source + ": joint '" + joint.name + "' has a negative or NaN velocity limit");
  }
}

// urdfdom's links own their children by shared_ptr, so the links of a model that form a
// cycle keep each other alive and are never freed. Clearing every link's child lists when
// the conversion is done (or has thrown) breaks such cycles; for a tree it changes nothing.
struct ReleasesLinkCycles {
  urdf::ModelInterfaceSharedPtr model;
  ~ReleasesLinkCycles() {
    for (const auto& entry : model->links_) {
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
    }
  }
};

}  // namespace

UrdfChain chain_from_urdf(const std::string& xml, const std::string& base, const std::string& tip,
                          const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = parse(xml, source);
  const ReleasesLinkCycles release{model};
  check_model(*model, source);
  const urdf::LinkConstSharedPtr base_link = base.empty() ? model->getRoot() : model->getLink(base);
  if (!base_link) throw UrdfError(source + ": unknown base link '" + printable(base) + "'");

  // Only the subtree below the base becomes a KDL tree: what hangs elsewhere (a
  // floating joint above an arm's base, say) does not matter to this chain.
  KDL::Tree tree(base_link->name);
  std::vector<std::string> moving_leaves;
  add_subtree(*base_link, source, tree, moving_leaves);

  UrdfChain out;
  out.base = base_link->name;
  out.tip = tip.empty() ? choose_tip(moving_leaves, out.base, source) : tip;
  if (!model->getLink(out.tip)) throw UrdfError(source + ": unknown tip link '" + printable(out.tip) + "'");
  if (out.tip == out.base || tree.getSegments().count(out.tip) == 0)
    throw UrdfError(source + ": tip link '" + out.tip + "' is not below base link '" + out.base + "'");
  tree.getChain(out.base, out.tip, out.chain);

  std::vector<urdf::JointConstSharedPtr> moving_joints;
  for (const KDL::Segment& segment : out.chain.segments)
    if (segment.getJoint().getType() != KDL::Joint::Fixed)
      moving_joints.push_back(model->getJoint(segment.getJoint().getName()));
  describe_joints(moving_joints, source, out);
  out.kinematics = ChainKinematics(out.chain);
  return out;
}

}  // namespace pi2kcca::detail
