#include "result_arrays.hpp"

#include "pi2kcca/errors.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

namespace {

// "position, velocity and acceleration": the keys as the error for a wrong `out` lists them.
std::string listed(const std::vector<const char*>& keys) {
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i)
    s += std::string(i == 0 ? "" : i + 1 == keys.size() ? " and " : ", ") + keys[i];
  return s;
}

std::string out_name(const char* key) { return std::string("out['") + key + "']"; }

}  // namespace

ResultArrays::ResultArrays(const py::handle& out, std::initializer_list<Result> results,
                           const py::array& input, const std::string& input_name, const char* call) {
  for (const Result& r : results) keys_.push_back(r.key);
  if (!out.is_none() && !py::isinstance<py::dict>(out))
    throw InvalidArgument("out must be a dict of " + listed(keys_) + " arrays (as " + call +
                          " returns it), got " +
                          std::string(py::str(py::type::handle_of(out).attr("__name__"))));
  dict_ = out.is_none() ? py::dict() : py::reinterpret_borrow<py::dict>(out);
  for (const Result& r : results) {
    if (out.is_none()) {
      arrays_.push_back(new_array(r.shape));
      continue;
    }
    if (!dict_.contains(r.key)) throw InvalidArgument("out has no '" + std::string(r.key) + "' array");
    arrays_.push_back(checked_out(dict_[r.key], out_name(r.key), r.shape, input, input_name));
    for (std::size_t j = 0; j + 1 < arrays_.size(); ++j)
      require_disjoint(arrays_.back(), out_name(r.key), arrays_[j], out_name(keys_[j]));
  }
}

py::dict ResultArrays::dict() {
  for (std::size_t i = 0; i < arrays_.size(); ++i) dict_[keys_[i]] = arrays_[i];
  return dict_;
}

}  // namespace pi2kcca::bindings
