#pragma once
// Shared declarations of the _fiberdem extension (docs/python.md).
#include <pybind11/pybind11.h>

namespace fiberdem::python {

void bind_simulation(pybind11::module_& m);
void bind_calibration(pybind11::module_& m);

}  // namespace fiberdem::python
