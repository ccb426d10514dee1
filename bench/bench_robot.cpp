// Per-call times of UR5 forward kinematics, Jacobian and IK (pi2kcca::Robot), on 1024
// random joint vectors taken in turn. Reference: docs/design.md §6 quotes KDL FK at about
// 0.5 us per UR5 call. Cases of the bench protocol (cases.hpp); `--list` names them.
#include <Eigen/Core>
#include <vector>

#include "cases.hpp"
#include "pi2kcca/robot.hpp"
#include "timing.hpp"

namespace {

using pi2kcca::Robot;

struct Ur5Joints {
  Ur5Joints() : robot(Robot::from_urdf_file(PI2KCCA_ROBOTS_DIR "/ur5.urdf")), workspace(robot) {
    for (int i = 0; i < kCount; ++i) joints.push_back(Eigen::VectorXd::Random(6) * 3.0);
  }
  const Eigen::VectorXd& q(int i) const { return joints[static_cast<std::size_t>(i % kCount)]; }
  Eigen::MatrixXd rows(int count) const {
    Eigen::MatrixXd batch(count, 6);
    for (int i = 0; i < count; ++i) batch.row(i) = q(i).transpose();
    return batch;
  }

  static constexpr int kCount = 1024;
  const Robot robot;
  pi2kcca::RobotWorkspace workspace;
  std::vector<Eigen::VectorXd> joints;
};

// Seconds per call of `call(u, i)`, i counting the calls (so each call takes the next
// joint vector); the call returns a number that is kept.
template <typename Call>
double seconds_per_call(Ur5Joints& u, int calls, Call&& call) {
  int i = 0;
  double sum = 0.0;
  const double seconds = pi2kcca::bench::best_seconds_per_call([&] { sum += call(u, i++); }, calls, 5);
  pi2kcca::bench::keep(sum);
  return seconds;
}

template <typename Call>
double seconds_per_call(int calls, Call&& call) {
  Ur5Joints u;
  return seconds_per_call(u, calls, call);
}

}  // namespace

int main(int argc, char** argv) {
  constexpr int kBatchRows = 1000;
  return pi2kcca::bench::run_cases(
      argc, argv,
      {{"fk.cpp", "UR5 fk_position with its own workspace, s per call",
        [] { return seconds_per_call(200000, [](Ur5Joints& u, int i) { return u.robot.fk_position(u.q(i), u.workspace).x(); }); }},
       {"fk_frame.cpp", "UR5 fk_frame with its own workspace, s per call",
        [] { return seconds_per_call(200000, [](Ur5Joints& u, int i) { return u.robot.fk_frame(u.q(i), u.workspace)(0, 3); }); }},
       {"fk_no_workspace.cpp", "UR5 fk_position with the thread's cached workspace, s per call",
        [] { return seconds_per_call(200000, [](Ur5Joints& u, int i) { return u.robot.fk_position(u.q(i)).x(); }); }},
       {"fk_batch.cpp", "UR5 fk_positions of a 1000-row batch, s per row",
        [] {
          Ur5Joints u;
          const Eigen::MatrixXd batch = u.rows(kBatchRows);
          return seconds_per_call(u, 100, [&](Ur5Joints&, int) { return u.robot.fk_positions(batch)(0, 0); }) / kBatchRows;
        }},
       {"jacobian.cpp", "UR5 jacobian with its own workspace, s per call",
        [] { return seconds_per_call(100000, [](Ur5Joints& u, int i) { return u.robot.jacobian(u.q(i), u.workspace)(0, 0); }); }},
       {"jacobian_into.cpp", "UR5 jacobian into the caller's 6 x 6 matrix (no allocation), s per call",
        [] {
          Eigen::MatrixXd out(6, 6);
          return seconds_per_call(100000, [&](Ur5Joints& u, int i) { u.robot.jacobian(u.q(i), out); return out(0, 0); });
        }},
       {"jacobian_batch.cpp", "UR5 jacobians of a 1000-row batch into the caller's matrix, s per row",
        [] {
          Ur5Joints u;
          const Eigen::MatrixXd batch = u.rows(kBatchRows);
          Eigen::MatrixXd out(6 * kBatchRows, 6);
          return seconds_per_call(u, 100, [&](Ur5Joints&, int) { u.robot.jacobians(batch, out); return out(0, 0); }) / kBatchRows;
        }},
       {"ik.cpp", "UR5 ik_position from random seeds, s per call",
        [] {
          return seconds_per_call(100, [](Ur5Joints& u, int i) {
            return u.robot.ik_position(u.robot.fk_position(u.q(1)), u.q(i + 7))[0];
          });
        }}});
}
