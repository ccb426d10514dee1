#pragma once
// numpy ⇄ Eigen conversions with checks that name the argument. The core keeps
// trajectories as DOFs × steps (a column per step); Python sees steps × DOFs.
//
// One dtype policy for every array argument of the module (to_real_array): anything
// numpy turns into an array of bool, integer or real floating dtype is accepted and
// converted to C-ordered float64 (any memory layout or byte order; a copy only when
// needed); None, complex, string, object and ragged inputs are InvalidArgument naming
// the argument. Every to_* and checked_* below applies it, and all of them reject NaN
// and inf. An argument that is already a C-ordered float64 array is used as it is (no new
// array, no copy): checked_* hand out that buffer, to_* copy it into an Eigen object.
//
// Results: new_array makes one uninitialised numpy array (the only allocation of a call
// that fills it in place); a batch call's `out=` takes the caller's array instead,
// checked by checked_out (float64, C-contiguous, writeable, the exact shape).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <array>
#include <initializer_list>
#include <string>

namespace pi2kcca::bindings {

/// A C-ordered float64 numpy array.
using RealArray = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;

/// `obj` under the module's dtype policy (above), of any shape; values not checked.
RealArray to_real_array(const pybind11::handle& obj, const std::string& name);
/// Throws InvalidArgument naming `name` unless every entry of `a` is finite.
void require_finite(const RealArray& a, const std::string& name);

/// A C-ordered (row-major) buffer as the column-major Eigen view with swapped strides,
/// which binds to the core's strided views (pi2kcca::ConstMatrixView, MatrixView).
using RowsView = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
using MutableRowsView = Eigen::Map<Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;
inline RowsView rows_view(const double* data, Eigen::Index rows, Eigen::Index cols) {
  return {data, rows, cols, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(1, cols)};
}
inline MutableRowsView rows_view(double* data, Eigen::Index rows, Eigen::Index cols) {
  return {data, rows, cols, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(1, cols)};
}

/// `obj` as a 1-D array of length `size` (−1: any), finite; the array keeps the buffer.
RealArray checked_vector(const pybind11::handle& obj, const std::string& name,
                         Eigen::Index size = -1);
/// `obj` as a 2-D array (rows × cols, −1: any; a 1-D array is one column), finite.
RealArray checked_matrix(const pybind11::handle& obj, const std::string& name,
                         Eigen::Index rows = -1, Eigen::Index cols = -1);

/// The shape of an array of up to four dimensions, held without allocating.
class Shape {
 public:
  Shape(std::initializer_list<pybind11::ssize_t> dims);
  /// (rows, *this): a batch of `rows` results of this shape.
  Shape batch_of(pybind11::ssize_t rows) const;
  const pybind11::ssize_t* begin() const { return dims_.data(); }
  const pybind11::ssize_t* end() const { return dims_.data() + size_; }
  std::size_t size() const { return size_; }
  pybind11::ssize_t back() const { return dims_[size_ - 1]; }

 private:
  std::array<pybind11::ssize_t, 4> dims_{};
  std::size_t size_ = 0;
};

/// A new uninitialised C-ordered float64 array of `shape` (numpy's one allocation).
pybind11::array_t<double> new_array(const Shape& shape);
/// `out` as the destination of a result of `shape`: throws InvalidArgument naming `name`
/// unless it is a numpy array of dtype float64, C-contiguous, writeable, of exactly that
/// shape, and shares no memory with `input` (named `input_name`), which the call reads
/// while it writes.
pybind11::array_t<double> checked_out(const pybind11::handle& out, const std::string& name,
                                      const Shape& shape,
                                      const pybind11::array& input, const std::string& input_name);
/// Throws InvalidArgument unless the C-contiguous arrays `a` and `b` are disjoint in memory.
void require_disjoint(const pybind11::array& a, const std::string& a_name, const pybind11::array& b,
                      const std::string& b_name);
/// `out` checked as above when it is given (not None), else a new array of `shape`.
pybind11::array_t<double> out_or_new(const pybind11::handle& out, const std::string& name,
                                     const Shape& shape,
                                     const pybind11::array& input, const std::string& input_name);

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
/// Writes the core's (R·D) × steps batch (row r·D + d: DOF d of rollout r) into `to`, a
/// C-ordered R × steps × D array's buffer.
void write_batch(const Eigen::MatrixXd& channels_by_steps, Eigen::Index dofs, double* to);
/// Writes step n of such a batch (its R·D channels at `step`) into `to`'s [r, n, :].
void write_step(const double* step, Eigen::Index rollouts, Eigen::Index steps, Eigen::Index dofs, Eigen::Index n,
                double* to);
/// A vector as a 1-D numpy array; a matrix as a 2-D one.
pybind11::array_t<double> from_vector(const Eigen::VectorXd& v);
pybind11::array_t<double> from_matrix(const Eigen::MatrixXd& m);

}  // namespace pi2kcca::bindings
