#pragma once
// Methods of one argument bound straight to CPython's vectorcall convention
// (METH_FASTCALL | METH_KEYWORDS), for per-call methods whose work is about as short as
// pybind11's dispatch: a UR5 Jacobian is about 1 350 instructions, and pybind11's
// dispatcher (overload loop, argument loader, return policy) added about 800 to each call
// from Python (docs/design.md §6). The body is an ordinary C++ function of the bound object
// and the argument's handle; its C++ exceptions still become the module's Python
// exceptions, by pybind11's own translators (fast_method.cpp).
#include <pybind11/pybind11.h>

#include <string>

namespace pi2kcca::bindings {

/// A method body: the instance and its one argument; returns the result.
template <typename Class>
using UnaryBody = pybind11::object (*)(const Class& self, pybind11::handle argument);

namespace fast_method_detail {

/// Sets the Python error for the exception being handled (call inside a catch block):
/// the exception passes through pybind11's dispatcher, so its registered translators
/// pick the Python type, exactly as for a method bound by pybind11.
void set_error_from_current_exception();

/// The one argument of a call (positional, or by keyword `name`), or null with a
/// TypeError set naming `method`.
PyObject* single_argument(const char* method, const char* name, PyObject* const* args, Py_ssize_t nargs,
                          PyObject* kwnames);

/// Puts a method descriptor for `def` on the class `type` under def->ml_name.
void add_method(pybind11::handle type, PyMethodDef* def);

template <typename Class, UnaryBody<Class> Body>
struct Binding {
  static inline const char* argument = nullptr;
  static inline std::string doc;
  static inline PyMethodDef def{};

  static PyObject* call(PyObject* self, PyObject* const* args, Py_ssize_t nargs, PyObject* kwnames) {
    PyObject* value = single_argument(def.ml_name, argument, args, nargs, kwnames);
    if (value == nullptr) return nullptr;
    try {
      return Body(pybind11::cast<const Class&>(pybind11::handle(self)), pybind11::handle(value)).release().ptr();
    } catch (...) {
      set_error_from_current_exception();
      return nullptr;
    }
  }
};

}  // namespace fast_method_detail

/// Binds `Body` as the method `name(argument)` of `cls`, with docstring `doc` and the
/// signature `name($self, argument)` for help() and inspect.signature.
template <typename Class, UnaryBody<Class> Body, typename... Options>
void def_fast_unary(pybind11::class_<Class, Options...>& cls, const char* name, const char* argument,
                    const char* doc) {
  using B = fast_method_detail::Binding<Class, Body>;
  B::argument = argument;
  B::doc = std::string(name) + "($self, " + argument + ")\n--\n\n" + doc;
  B::def = PyMethodDef{name, reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&B::call)),
                       METH_FASTCALL | METH_KEYWORDS, B::doc.c_str()};
  fast_method_detail::add_method(cls, &B::def);
}

}  // namespace pi2kcca::bindings
