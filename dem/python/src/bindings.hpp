#pragma once
// Shared declarations of the _fiberdem extension (docs/python.md).
#include <pybind11/pybind11.h>

#include <memory>

#include "fiberdem/simulation.hpp"

namespace fiberdem::python {

// A simulation and the thread count it steps with. loads_current: the
// contact stages hold the loads of the current state (false between a
// checkpoint restore and the next step: contact_records.hpp).
struct PySimulation {
  std::unique_ptr<Simulation> sim;
  int threads = 1;
  bool loads_current = true;
};

void bind_simulation(pybind11::module_& m);
// contacts() and walls() of _Simulation, the contact type table.
void bind_contacts(pybind11::module_& m, pybind11::class_<PySimulation>& cls);
void bind_calibration(pybind11::module_& m);

}  // namespace fiberdem::python
