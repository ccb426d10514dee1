#pragma once
// numpy ⇄ Eigen conversions with checks that name the argument. The core keeps
// trajectories as DOFs × steps (a column per step); Python sees steps × DOFs.
//
// One dtype policy for every array argument of the module (to_real_array): anything
// numpy turns into an array of bool, integer or real floating dtype is accepted and
// converted to C-ordered float64 (any memory layout or byte order; a copy only when
// needed); None, complex, string, object and ragged inputs are InvalidArgument naming
// the argument. Every to_* below applies it, and all of them reject NaN and inf.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>

namespace pi2kcca::bindings {

/// A C-ordered float64 numpy array.
using RealArray = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;

/// `obj` under the module's dtype policy (above), of any shape; values not checked.
RealArray to_real_array(const pybind11::handle& obj, const std::string& name);
/// Throws InvalidArgument naming `name` unless every entry of `a` is finite.
void require_finite(const RealArray& a, const std::string& name);

/// A 1-D float array of length `size` (−1: any) as a vector; finiteness is checked.
Eigen::VectorXd to_vector(const pybind11::handle& obj, const std::string& name,
                          Eigen::Index size = -1);
/// A 2-D float array (rows × cols, −1: any; a 1-D array is one column) as a matrix.
Eigen::MatrixXd to_matrix(const pybind11::handle& obj, const std::string& name,
                          Eigen::Index rows = -1, Eigen::Index cols = -1);
/// A steps × D array as the core's D × steps matrix.
Eigen::MatrixXd to_trajectory(const pybind11::handle& obj, const std::string& name,
                              Eigen::Index dofs = -1);

/// The core's D × steps matrix as a steps × D numpy array.
pybind11::array_t<double> from_trajectory(const Eigen::MatrixXd& dofs_by_steps);
/// An (R·D) × steps batch as an R × steps × D numpy array.
pybind11::array_t<double> from_batch(const Eigen::MatrixXd& channels_by_steps, int rollouts,
                                     int dofs);
/// A vector as a 1-D numpy array; a matrix as a 2-D one.
pybind11::array_t<double> from_vector(const Eigen::VectorXd& v);
pybind11::array_t<double> from_matrix(const Eigen::MatrixXd& m);

}  // namespace pi2kcca::bindings
