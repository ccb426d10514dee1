#include "fast_method.hpp"

#include <exception>
#include <utility>

namespace py = pybind11;

namespace pi2kcca::bindings::fast_method_detail {
namespace {

// The exception being translated, handed to the rethrowing function below (each thread
// its own: another thread may translate one at the same time once the GIL is released).
thread_local std::exception_ptr pending_exception;

}  // namespace

void set_error_from_current_exception() {
  pending_exception = std::current_exception();
  // A function bound by pybind11 that throws the exception again: pybind11's dispatcher
  // catches it and sets the Python error its translators choose. Made once and kept for
  // the process (a static py::object would be released after the interpreter is gone).
  static PyObject* const rethrow =
      py::cpp_function([] { std::rethrow_exception(std::exchange(pending_exception, nullptr)); }).release().ptr();
  PyObject* result = PyObject_CallNoArgs(rethrow);
  if (result != nullptr) {  // cannot happen: the function always throws
    Py_DECREF(result);
    PyErr_SetString(PyExc_SystemError, "pi2kcca: an exception was lost in translation");
  }
}

PyObject* single_argument(const char* method, const char* name, PyObject* const* args, Py_ssize_t nargs,
                          PyObject* kwnames) {
  const Py_ssize_t keywords = kwnames != nullptr ? PyTuple_GET_SIZE(kwnames) : 0;
  if (nargs + keywords != 1) {
    PyErr_Format(PyExc_TypeError, "%s() takes exactly one argument (%s), %zd given", method, name,
                 nargs + keywords);
    return nullptr;
  }
  if (keywords == 1 && PyUnicode_CompareWithASCIIString(PyTuple_GET_ITEM(kwnames, 0), name) != 0) {
    PyErr_Format(PyExc_TypeError, "%s() got an unexpected keyword argument '%U' (its argument is %s)", method,
                 PyTuple_GET_ITEM(kwnames, 0), name);
    return nullptr;
  }
  return args[0];  // positional, or the keyword's value (values follow the positionals)
}

void add_method(py::handle type, PyMethodDef* def) {
  PyObject* descriptor = PyDescr_NewMethod(reinterpret_cast<PyTypeObject*>(type.ptr()), def);
  if (descriptor == nullptr) throw py::error_already_set();
  type.attr(def->ml_name) = py::reinterpret_steal<py::object>(descriptor);
}

}  // namespace pi2kcca::bindings::fast_method_detail
