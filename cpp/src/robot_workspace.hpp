#pragma once
// Private to the core: what a RobotWorkspace holds.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <memory>

#include "pi2kcca/errors.hpp"
#include "pi2kcca/robot.hpp"
#include "urdf_chain.hpp"

namespace pi2kcca {

struct RobotWorkspace::Impl {
  explicit Impl(std::shared_ptr<const detail::UrdfChain> owner)
      : model(std::move(owner)),
        chain(model->chain),
        q(chain.getNrOfJoints()),
        jacobian(chain.getNrOfJoints()),
        fk(chain),
        jacobian_solver(chain) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  /// Loads q into the KDL joint array (same size, so no allocation) and returns it.
  const KDL::JntArray& joints(const Eigen::VectorXd& values) {
    q.data = values;
    return q;
  }

  /// Runs KDL forward kinematics; the result stays in `frame` until the next call.
  const KDL::Frame& tip_frame(const Eigen::VectorXd& values) {
    if (fk.JntToCart(joints(values), frame) < 0) throw Error("KDL forward kinematics failed");
    return frame;
  }

  // The model this workspace was made for, kept alive so that identity checks by
  // address cannot be fooled by a new model at a recycled address.
  std::shared_ptr<const detail::UrdfChain> model;
  // A private copy: KDL joints cache their last pose in mutable members, so a chain
  // used by one thread must not be read by another. The solvers refer to this copy.
  KDL::Chain chain;
  KDL::JntArray q;
  KDL::Frame frame;
  KDL::Jacobian jacobian;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jacobian_solver;
};

}  // namespace pi2kcca
