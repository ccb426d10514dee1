#pragma once
// Typed exceptions of the core. The Python bindings map each to a Python exception
// class of the same name; the CLI turns InvalidArgument and its kin into exit code 2.
#include <stdexcept>
#include <string>

namespace pi2kcca {

/// Base of every error the core throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument is out of range, has the wrong shape, or holds NaN/inf.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A URDF file or string cannot be read, parsed or turned into a chain.
class UrdfError : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// Inverse kinematics did not converge to the requested tolerance.
class IkError : public Error {
 public:
  using Error::Error;
};

/// A computation produced NaN or inf (e.g. a cost during learning).
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace pi2kcca
