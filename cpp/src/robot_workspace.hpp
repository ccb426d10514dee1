#pragma once
// Private to the core: what a RobotWorkspace holds (IK's scratch space).
#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <memory>

#include "pi2kcca/robot.hpp"
#include "urdf_chain.hpp"

namespace pi2kcca {

struct RobotWorkspace::Impl {
  explicit Impl(std::shared_ptr<const detail::UrdfChain> owner)
      : model(std::move(owner)), chain(model->chain), jacobian(6, chain.getNrOfJoints()) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // The model this workspace was made for, kept alive so that identity checks by
  // address cannot be fooled by a new model at a recycled address.
  std::shared_ptr<const detail::UrdfChain> model;
  // A private copy for KDL's IK solver: KDL joints cache their last pose in mutable
  // members, so a chain used by one thread must not be read by another.
  KDL::Chain chain;
  // IK's Gauss-Newton steps reuse this 6 x n buffer. Its 6-row type keeps the steps'
  // decomposition a different template instance from the MatrixXd ones inside KDL's LMA
  // solver: with one shared instance, code built under AddressSanitizer (whose Eigen pads
  // its allocations itself) allocated what the system's KDL then freed with free().
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;
};

}  // namespace pi2kcca
