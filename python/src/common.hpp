// Shared helpers of the openmla extension: the registration functions of each submodule and
// the conversions between numpy arrays and the library's types.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace mla::python {

namespace py = pybind11;

// A C-contiguous float64 array (copied when the input is not one already).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

void bind_otg(py::module_& m);
void bind_sea(py::module_& m);
void bind_kin(py::module_& m);
void bind_predict(py::module_& m);
void bind_plan(py::module_& m);
void bind_sim(py::module_& m);

// A 1-D float64 numpy array holding a copy of `values`.
template <typename Container>
py::array_t<double> to_array(const Container& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  double* p = out.mutable_data();
  std::size_t i = 0;
  for (double v : values) p[i++] = v;
  return out;
}

// Refuses an argument whose shape is not what a function needs, naming the argument.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

}  // namespace mla::python
