// Per-call times of UR5 forward kinematics and Jacobian (KDL behind pi2kcca::Robot).
// Reference: docs/design.md §6 quotes KDL FK at about 0.5 us per UR5 call.
// Run through bench/run.sh, or alone:
//   cmake -S . -B build/bench -DPI2KCCA_BUILD_BENCH=ON && cmake --build build/bench -j2
//   build/bench/bench/bench_robot
#include <Eigen/Core>
#include <cstdio>
#include <vector>

#include "pi2kcca/robot.hpp"
#include "timing.hpp"

namespace {

constexpr double kDesignFkMicroseconds = 0.45;

// Microseconds per call of `call(i)`, i counting the calls (so each call can take the
// next joint vector).
template <typename Call>
double microseconds_per_call(int calls, Call&& call) {
  int i = 0;
  return 1e6 * pi2kcca::bench::best_seconds_per_call([&] { call(i++); }, calls);
}

}  // namespace

int main() {
  const pi2kcca::Robot robot = pi2kcca::Robot::from_urdf_file(PI2KCCA_ROBOTS_DIR "/ur5.urdf");
  pi2kcca::RobotWorkspace workspace(robot);
  std::vector<Eigen::VectorXd> joints;
  for (int i = 0; i < 1024; ++i) joints.push_back(Eigen::VectorXd::Random(6) * 3.0);
  const auto q = [&](int i) -> const Eigen::VectorXd& { return joints[static_cast<std::size_t>(i % 1024)]; };
  double sink = 0;  // keeps the compiler from dropping the calls

  const double fk_ws = microseconds_per_call(1000000, [&](int i) { sink += robot.fk_position(q(i), workspace).x(); });
  const double frame_ws = microseconds_per_call(1000000, [&](int i) { sink += robot.fk_frame(q(i), workspace)(0, 3); });
  const double fk_temp = microseconds_per_call(200000, [&](int i) { sink += robot.fk_position(q(i)).x(); });
  const double jac_ws = microseconds_per_call(300000, [&](int i) { sink += robot.jacobian(q(i), workspace)(0, 0); });
  Eigen::MatrixXd batch(1000, 6);
  for (int i = 0; i < 1000; ++i) batch.row(i) = q(i).transpose();
  const double fk_batch = microseconds_per_call(500, [&](int) { sink += robot.fk_positions(batch)(0, 0); }) / 1000.0;
  const Eigen::Vector3d target = robot.fk_position(q(1));
  const double ik = microseconds_per_call(200, [&](int i) { sink += robot.ik_position(target, q(i + 7))[0]; });

  std::printf("UR5, pi2kcca::Robot over KDL, per call (best of 7 repeats):\n");
  std::printf("  fk_position, own workspace   %8.3f us   (%.2fx the 0.45 us KDL anchor)\n", fk_ws, fk_ws / kDesignFkMicroseconds);
  std::printf("  fk_frame, own workspace      %8.3f us\n", frame_ws);
  std::printf("  fk_position, no workspace    %8.3f us   (the thread's cached workspace)\n", fk_temp);
  std::printf("  fk_positions, 1000-row batch %8.3f us per row\n", fk_batch);
  std::printf("  jacobian, own workspace      %8.3f us\n", jac_ws);
  std::printf("  ik_position, random seeds    %8.1f us\n", ik);
  std::printf("(checksum %g)\n", sink);
  return 0;
}
