#include "arrays.hpp"

#include "pi2kcca/errors.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

RealArray to_real_array(const py::handle& obj, const std::string& name) {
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

Eigen::VectorXd to_vector(const py::handle& obj, const std::string& name, Eigen::Index size) {
  RealArray a = to_real_array(obj, name);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
    throw InvalidArgument(name + " has shape " + shape_of(a) + ", expected (" + dim(size) + ",)");
  require_finite(a, name);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

Eigen::MatrixXd to_matrix(const py::handle& obj, const std::string& name, Eigen::Index rows,
                          Eigen::Index cols) {
  RealArray a = to_real_array(obj, name);
  const Eigen::Index r = a.ndim() >= 1 ? a.shape(0) : 0;
  const Eigen::Index c = a.ndim() == 2 ? a.shape(1) : 1;
  if (a.ndim() < 1 || a.ndim() > 2 || (rows >= 0 && r != rows) || (cols >= 0 && c != cols))
    throw InvalidArgument(name + " has shape " + shape_of(a) + ", expected (" + dim(rows) +
                          ", " + dim(cols) + ")");
  require_finite(a, name);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(a.data(), r, c);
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

py::array_t<double> from_batch(const Eigen::MatrixXd& channels_by_steps, int rollouts, int dofs) {
  // Column-major (R·D) × steps is, in memory, a C-ordered steps × R × D array: copy it as
  // is and hand out the R × steps × D view.
  const py::ssize_t steps = channels_by_steps.cols();
  py::array_t<double> out({steps, static_cast<py::ssize_t>(rollouts), static_cast<py::ssize_t>(dofs)});
  std::copy_n(channels_by_steps.data(), channels_by_steps.size(), out.mutable_data());
  return out.attr("transpose")(1, 0, 2);
}

py::array_t<double> from_vector(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::copy_n(v.data(), v.size(), out.mutable_data());
  return out;
}

py::array_t<double> from_matrix(const Eigen::MatrixXd& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) view(i, j) = m(i, j);
  return out;
}

}  // namespace pi2kcca::bindings
