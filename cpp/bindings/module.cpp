// The pybind11 module pi2kcca._core: thin conversions over the C++ core.
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of pi2kcca (DMPs, robots, tasks, PI2 learners, KCCA)";
  pi2kcca::bindings::bind_errors(m);
  pi2kcca::bindings::bind_dmp(m);
  pi2kcca::bindings::bind_pose_dmp(m);
  pi2kcca::bindings::bind_robot(m);
  pi2kcca::bindings::bind_task_space(m);
  pi2kcca::bindings::bind_learner(m);
  pi2kcca::bindings::bind_pi2(m);
  pi2kcca::bindings::bind_kcca(m);
  pi2kcca::bindings::bind_coupled(m);
}
