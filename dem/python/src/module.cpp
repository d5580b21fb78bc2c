// _fiberdem: the C++ half of the Python module (issue 20, docs/python.md).
// Scenes are parsed by the same reader as the command line (so a dict built
// in Python and the TOML file it mirrors give the same Scene, bit for bit);
// errors keep their messages and become Python exceptions.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fiberdem/elastica.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/model/scene.hpp"
#include "fiberdem/model/stability.hpp"
#include "fiberdem/version.hpp"

namespace py = pybind11;

namespace fiberdem::python {
namespace {

py::dict elastica_cantilever(double alpha) {
  if (!(std::isfinite(alpha) && alpha >= 0.0))
    throw py::value_error("alpha = " + std::to_string(alpha) + ": must be finite and >= 0 (F L^2 / (E I))");
  const ElasticaTip t = elastica_tip_load(alpha);
  py::dict d;
  d["alpha"] = alpha;
  d["tip_deflection_over_L"] = t.y0_over_L;
  d["shortening_over_L"] = t.shortening_over_L;
  d["tip_angle_rad"] = t.tip_angle;
  d["root_curvature"] = t.root_curvature;
  return d;
}

}  // namespace
}  // namespace fiberdem::python

PYBIND11_MODULE(_fiberdem, m) {
  using namespace fiberdem;
  m.doc() = "fiberdem C++ core (use the `fiberdem` package, not this module directly)";
  m.attr("__version__") = std::string(version());

  static py::exception<InputError> scene_error(m, "SceneError", PyExc_ValueError);
  static py::exception<CheckpointError> checkpoint_error(m, "CheckpointError", PyExc_RuntimeError);
  scene_error.attr("__doc__") =
      "A scene that breaks a rule: the message names the file:line (or key), the value and the rule.";
  checkpoint_error.attr("__doc__") =
      "A checkpoint that cannot be read or does not belong to the scene (the message says why).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      scene_error(e.what());
    } catch (const CheckpointError& e) {
      checkpoint_error(e.what());
    }
  });

  py::class_<Scene>(m, "_Scene", "A validated scene (fiberdem::Scene); build it with fiberdem.Scene")
      .def_property_readonly("dt", [](const Scene& s) { return s.dt; }, "time step (s)")
      .def_property_readonly("duration", [](const Scene& s) { return s.duration; }, "simulated time (s)")
      .def_property_readonly("fiber_count", [](const Scene& s) { return s.fibers.size(); },
                             "number of fibers")
      .def_property_readonly("wall_count", [](const Scene& s) { return s.walls.size(); },
                             "number of walls (the piston and the container included)")
      .def_property_readonly("source", [](const Scene& s) { return s.source; },
                             "the file (or <dict>) the scene came from, for messages");

  m.def("_parse_scene", &parse_scene, py::arg("text"), py::arg("source"),
        py::arg("overrides") = std::vector<std::string>{},
        "Parse and validate TOML scene text (raises SceneError with file:line, key, value, rule).");
  m.def("_load_scene", [](const std::string& path, const std::vector<std::string>& overrides) {
        return load_scene(path, overrides);
      }, py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
        "Read, parse and validate a scene file.");
  m.def("_elastica_cantilever", &python::elastica_cantilever, py::arg("alpha"),
        "Large-deflection cantilever with a tip load, alpha = F L^2 / (E I) (shooting method).");

  m.def("_check", [](const Scene& scene, double critical_dt) {
        py::list warnings;
        for (const auto& w : stability_warnings(scene, critical_dt)) {
          py::dict d;
          d["key"] = w.key;
          d["value"] = w.value;
          d["limit"] = w.limit;
          d["text"] = w.text;
          warnings.append(d);
        }
        validate_time_step(scene, critical_dt);  // SceneError as `fiberdem check` exits 2
        return warnings;
      }, py::arg("scene"), py::arg("critical_dt"),
        "The pre-run warnings of `fiberdem check` (and its time-step refusal).");

  python::bind_simulation(m);
  python::bind_calibration(m);
}
