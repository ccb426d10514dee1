#include "arrays.hpp"

#include "fixed_dofs.hpp"  // the core's (cpp/src)

#include <algorithm>
#include <stdexcept>

#include "pi2kcca/errors.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

RealArray to_real_array(const py::handle& obj, const std::string& name) {
  // Already a C-ordered float64 array (the common case): itself, without numpy's
  // conversion machinery.
  if (RealArray::check_(obj)) return py::reinterpret_borrow<RealArray>(obj);
  if (obj.is_none()) throw InvalidArgument(name + " is None, expected an array");
  py::array raw = py::array::ensure(obj);
  if (!raw) throw InvalidArgument(name + " is not an array of numbers");
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw InvalidArgument(name + " has dtype " + std::string(py::str(raw.dtype())) +
                          ", expected a real number type");
  return RealArray::ensure(raw);
}

void require_finite(const RealArray& a, const std::string& name) {
  const double* data = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(data[i])) throw InvalidArgument(name + " contains NaN or inf");
}

namespace {

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dim(Eigen::Index n) { return n < 0 ? "any" : std::to_string(n); }

}  // namespace

RealArray checked_vector(const py::handle& obj, const std::string& name, Eigen::Index size) {
  RealArray a = to_real_array(obj, name);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
    throw InvalidArgument(name + " has shape " + shape_of(a) + ", expected (" + dim(size) + ",)");
  require_finite(a, name);
  return a;
}

RealArray checked_matrix(const py::handle& obj, const std::string& name, Eigen::Index rows,
                         Eigen::Index cols) {
  RealArray a = to_real_array(obj, name);
  const Eigen::Index r = a.ndim() >= 1 ? a.shape(0) : 0;
  const Eigen::Index c = a.ndim() == 2 ? a.shape(1) : 1;
  if (a.ndim() < 1 || a.ndim() > 2 || (rows >= 0 && r != rows) || (cols >= 0 && c != cols))
    throw InvalidArgument(name + " has shape " + shape_of(a) + ", expected (" + dim(rows) +
                          ", " + dim(cols) + ")");
  require_finite(a, name);
  return a;
}

Eigen::VectorXd to_vector(const py::handle& obj, const std::string& name, Eigen::Index size) {
  const RealArray a = checked_vector(obj, name, size);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

Eigen::MatrixXd to_matrix(const py::handle& obj, const std::string& name, Eigen::Index rows,
                          Eigen::Index cols) {
  const RealArray a = checked_matrix(obj, name, rows, cols);
  const Eigen::Index r = a.shape(0), c = a.ndim() == 2 ? a.shape(1) : 1;
  return rows_view(a.data(), r, c);
}

Shape::Shape(std::initializer_list<py::ssize_t> dims) : size_(dims.size()) {
  if (size_ > dims_.size()) throw std::logic_error("Shape holds at most 4 dimensions");
  std::copy(dims.begin(), dims.end(), dims_.begin());
}

Shape Shape::batch_of(py::ssize_t rows) const {
  Shape batch{rows};
  if (size_ + 1 > dims_.size()) throw std::logic_error("Shape holds at most 4 dimensions");
  std::copy(begin(), end(), batch.dims_.begin() + 1);
  batch.size_ = size_ + 1;
  return batch;
}

py::array_t<double> new_array(const Shape& shape) {
  // numpy's own constructor: pybind11's would first build shape and stride vectors.
  auto& api = py::detail::npy_api::get();
  PyObject* array = api.PyArray_NewFromDescr_(
      api.PyArray_Type_, api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_),
      static_cast<int>(shape.size()), shape.begin(), nullptr, nullptr, 0, nullptr);
  if (!array) throw py::error_already_set();
  return py::reinterpret_steal<py::array_t<double>>(array);
}

namespace {

std::string shape_text(const Shape& shape) {
  std::string s = "(";
  for (const py::ssize_t n : shape) s += (s.size() > 1 ? ", " : "") + std::to_string(n);
  return s + (shape.size() == 1 ? ",)" : ")");
}

}  // namespace

void require_disjoint(const py::array& a, const std::string& a_name, const py::array& b,
                      const std::string& b_name) {
  // Both are C-contiguous, so each occupies [data, data + nbytes).
  const auto* a0 = static_cast<const char*>(a.data());
  const auto* b0 = static_cast<const char*>(b.data());
  if (a.nbytes() > 0 && b.nbytes() > 0 && a0 < b0 + b.nbytes() && b0 < a0 + a.nbytes())
    throw InvalidArgument(a_name + " shares memory with " + b_name);
}

py::array_t<double> checked_out(const py::handle& out, const std::string& name,
                                const Shape& shape, const py::array& input,
                                const std::string& input_name) {
  if (!py::isinstance<py::array>(out))
    throw InvalidArgument(name + " must be a numpy array, got " +
                          std::string(py::str(py::type::handle_of(out).attr("__name__"))));
  const auto array = py::reinterpret_borrow<py::array>(out);
  if (!array.dtype().equal(py::dtype::of<double>()))
    throw InvalidArgument(name + " has dtype " + std::string(py::str(array.dtype())) +
                          ", expected float64");
  if (!(array.flags() & py::array::c_style)) throw InvalidArgument(name + " is not C-contiguous");
  if (!array.writeable()) throw InvalidArgument(name + " is read-only");
  const bool same_shape = array.ndim() == static_cast<py::ssize_t>(shape.size()) &&
                          std::equal(shape.begin(), shape.end(), array.shape());
  if (!same_shape)
    throw InvalidArgument(name + " has shape " + shape_of(array) + ", expected " + shape_text(shape));
  require_disjoint(array, name, input, input_name);
  return py::reinterpret_borrow<py::array_t<double>>(out);
}

py::array_t<double> out_or_new(const py::handle& out, const std::string& name,
                               const Shape& shape, const py::array& input,
                               const std::string& input_name) {
  return out.is_none() ? new_array(shape) : checked_out(out, name, shape, input, input_name);
}

Eigen::MatrixXd to_trajectory(const py::handle& obj, const std::string& name, Eigen::Index dofs) {
  return to_matrix(obj, name, -1, dofs).transpose();
}

py::array_t<double> from_trajectory(const Eigen::MatrixXd& dofs_by_steps) {
  // Column-major D × steps is row-major steps × D: the memory can be copied as is.
  py::array_t<double> out({dofs_by_steps.cols(), dofs_by_steps.rows()});
  std::copy_n(dofs_by_steps.data(), dofs_by_steps.size(), out.mutable_data());
  return out;
}

void write_step(const double* step, Eigen::Index rollouts, Eigen::Index steps, Eigen::Index dofs, Eigen::Index n,
                double* to) {
  // The step's column holds every rollout's D values in a row: read it in order, write
  // each rollout's D values to [r, n, :]. D is fixed at compile time for the robots' DOF
  // counts: with a run-time D the loop becomes a memmove call per rollout, 15 000 for the
  // three arrays of a 10-rollout, 500-step batch, which took longer than the rollout.
  detail::with_fixed_dofs(static_cast<int>(dofs), [&](auto fixed) {
    const Eigen::Index d = fixed.value > 0 ? fixed.value : dofs;
    for (Eigen::Index r = 0; r < rollouts; ++r)
      for (Eigen::Index k = 0; k < d; ++k) to[(r * steps + n) * d + k] = step[r * d + k];
  });
}

void write_batch(const Eigen::MatrixXd& channels_by_steps, Eigen::Index dofs, double* to) {
  const Eigen::Index rollouts = channels_by_steps.rows() / dofs, steps = channels_by_steps.cols();
  for (Eigen::Index n = 0; n < steps; ++n) write_step(channels_by_steps.col(n).data(), rollouts, steps, dofs, n, to);
}

py::array_t<double> from_vector(const Eigen::VectorXd& v) {
  py::array_t<double> out = new_array({v.size()});
  std::copy_n(v.data(), v.size(), out.mutable_data());
  return out;
}

py::array_t<double> from_matrix(const Eigen::MatrixXd& m) {
  py::array_t<double> out = new_array({m.rows(), m.cols()});
  rows_view(out.mutable_data(), m.rows(), m.cols()) = m;
  return out;
}

}  // namespace pi2kcca::bindings
