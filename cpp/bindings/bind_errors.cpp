// C++ exceptions become Python exceptions of the same names. InvalidArgument (and so
// UrdfError) derive from ValueError so that ordinary Python code can catch them.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "pi2kcca/errors.hpp"

namespace py = pybind11;

namespace pi2kcca::bindings {

void bind_errors(py::module_& m) {
  // Base classes first: pybind11 tries translators in reverse order of registration,
  // so a derived exception registered later is matched before its base.
  auto& error = py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  auto& invalid = py::register_exception<InvalidArgument>(m, "InvalidArgument", PyExc_ValueError);
  py::register_exception<UrdfError>(m, "UrdfError", invalid.ptr());
  py::register_exception<IkError>(m, "IkError", error.ptr());
  py::register_exception<NumericalError>(m, "NumericalError", error.ptr());
}

}  // namespace pi2kcca::bindings
