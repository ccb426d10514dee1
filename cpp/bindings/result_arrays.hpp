#pragma once
// The named result arrays of a batch call that returns a dict of them (Dmp.rollout_batch,
// PoseDmp.rollout_batch, TaskSpaceMovement.costs): the arrays of the caller's `out` dict,
// each checked as checked_out does (arrays.hpp) and none sharing memory with another, or
// new ones. The call writes into them and returns the dict (docs/design.md §3).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "arrays.hpp"

namespace pi2kcca::bindings {

class ResultArrays {
 public:
  /// One result: its key in the dict and its exact shape.
  struct Result {
    const char* key;
    Shape shape;
  };

  /// `out` is None (new arrays) or a dict holding an array under every key of `results`;
  /// `input` (named `input_name`) is what the call reads while it writes. `call` names the
  /// call in the error for an `out` that is not a dict ("as <call> returns it").
  ResultArrays(const pybind11::handle& out, std::initializer_list<Result> results,
               const pybind11::array& input, const std::string& input_name, const char* call);

  /// The i-th result's buffer, in the order of `results`.
  double* data(std::size_t i) { return arrays_[i].mutable_data(); }
  pybind11::array_t<double>& array(std::size_t i) { return arrays_[i]; }
  /// The caller's dict (or a new one) with every result under its key.
  pybind11::dict dict();

 private:
  pybind11::dict dict_;
  std::vector<const char*> keys_;
  std::vector<pybind11::array_t<double>> arrays_;
};

}  // namespace pi2kcca::bindings
