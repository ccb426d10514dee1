// KDL's own solvers alone (ChainFkSolverPos_recursive, ChainJntToJacSolver) on the very
// KDL chain pi2kcca reads from the UR5's URDF: the peer of the one-pass FK and Jacobian of
// pi2kcca::Robot (docs/design.md §6), on the same 1024 random joint vectors as
// bench_robot. Cases of the bench protocol (cases.hpp): fk.kdl, jacobian.kdl.
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <Eigen/Core>
#include <fstream>
#include <iterator>
#include <vector>

#include "cases.hpp"
#include "timing.hpp"
#include "urdf_chain.hpp"

namespace {

struct Ur5Chain {
  Ur5Chain()
      : model(pi2kcca::detail::chain_from_urdf(read(PI2KCCA_ROBOTS_DIR "/ur5.urdf"), "", "", "ur5")),
        fk(model.chain), jacobian_solver(model.chain), q(6), jacobian(6) {
    for (int i = 0; i < kCount; ++i) joints.push_back(Eigen::VectorXd::Random(6) * 3.0);
  }
  static std::string read(const char* path) {
    std::ifstream file(path);
    return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  }
  // Copied in, never moved: KDL's buffers must stay with KDL's allocator.
  const KDL::JntArray& at(int i) {
    q.data = joints[static_cast<std::size_t>(i % kCount)];
    return q;
  }

  static constexpr int kCount = 1024;
  pi2kcca::detail::UrdfChain model;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jacobian_solver;
  std::vector<Eigen::VectorXd> joints;
  KDL::JntArray q;
  KDL::Frame frame;
  KDL::Jacobian jacobian;
};

template <typename Call>
double seconds_per_call(int calls, Call&& call) {
  Ur5Chain u;
  int i = 0;
  double sum = 0.0;
  const double seconds = pi2kcca::bench::best_seconds_per_call([&] { sum += call(u, i++); }, calls, 5);
  pi2kcca::bench::keep(sum);
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  return pi2kcca::bench::run_cases(
      argc, argv,
      {{"fk.kdl", "UR5 KDL ChainFkSolverPos_recursive alone, s per call",
        [] {
          return seconds_per_call(200000, [](Ur5Chain& u, int i) {
            u.fk.JntToCart(u.at(i), u.frame);
            return u.frame.p.x();
          });
        }},
       {"jacobian.kdl", "UR5 KDL ChainJntToJacSolver alone, s per call",
        [] {
          return seconds_per_call(100000, [](Ur5Chain& u, int i) {
            u.jacobian_solver.JntToJac(u.at(i), u.jacobian);
            return u.jacobian.data(0, 0);
          });
        }}});
}
