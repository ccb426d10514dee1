#pragma once
// Each concept's bindings live in bind_<concept>.cpp and are joined in module.cpp.
#include <pybind11/pybind11.h>

namespace pi2kcca::bindings {
void bind_errors(pybind11::module_& m);
void bind_dmp(pybind11::module_& m);
void bind_pose_dmp(pybind11::module_& m);
void bind_task_space(pybind11::module_& m);
void bind_robot(pybind11::module_& m);
void bind_learner(pybind11::module_& m);
void bind_pi2(pybind11::module_& m);
void bind_kcca(pybind11::module_& m);
void bind_coupled(pybind11::module_& m);
}  // namespace pi2kcca::bindings
