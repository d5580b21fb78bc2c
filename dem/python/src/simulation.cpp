// fiberdem.Simulation: stepping, state as numpy arrays, checkpoints, and
// the command line's run (docs/python.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/runner.hpp"
#include "fiberdem/simulation.hpp"

namespace py = pybind11;

namespace fiberdem::python {
namespace {

// (N, 3) float64 view of a vector of Eigen 3-vectors (contiguous, 24-byte
// stride), read-only, keeping the owner alive. Node arrays never reallocate
// after construction (checkpoints restore element-wise), so the view stays
// valid for the simulation's lifetime.
py::array vec3_view(const std::vector<Vec3>& v, py::handle owner) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Eigen::Vector3d is 3 packed doubles");
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), py::ssize_t{3}},
              {static_cast<py::ssize_t>(sizeof(Vec3)), static_cast<py::ssize_t>(sizeof(double))},
              v.empty() ? nullptr : v.front().data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array scalar_view(const std::vector<double>& v, py::handle owner) {
  py::array a(py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
              {static_cast<py::ssize_t>(sizeof(double))}, v.empty() ? nullptr : v.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

void step_n(PySimulation& p, std::int64_t n) {
  if (n < 0) throw py::value_error("step(n): n = " + std::to_string(n) + ": must be >= 0");
  py::gil_scoped_release release;
  for (std::int64_t k = 0; k < n; ++k) {
    p.sim->step();
    p.loads_current = true;
  }
}

py::dict energies(const Simulation& s) {
  const Energies e = s.energies();
  py::dict d;
  d["kinetic_translational"] = e.kinetic_translational;
  d["kinetic_rotational"] = e.kinetic_rotational;
  d["kinetic"] = e.kinetic();
  d["bond_elastic"] = e.bond_elastic;
  d["contact_elastic"] = e.contact_elastic;
  return d;
}

py::dict observables(const Simulation& s) {
  const auto names = timeseries_columns(s);
  const auto values = timeseries_values(s);
  py::dict d;
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) d[py::str(names[i])] = values[i];
  return d;
}

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::success:
      return "success";
    case RunStatus::failure:
      return "failure";
    case RunStatus::interrupted:
      return "interrupted";
  }
  return "unknown";
}

py::dict summary_dict(const RunSummary& r) {
  py::dict d;
  d["status"] = status_name(r.status);
  d["termination"] = to_string(r.termination);
  d["brief"] = r.brief_report();
  d["message"] = r.message;
  d["steps"] = r.steps;
  d["simulated_time"] = r.simulated_time;
  d["wall_time"] = r.wall_time;
  d["ns_per_node_step"] = r.ns_per_node_step;
  return d;
}

// Simulation::run (the CLI's loop: health checks, stop criteria, the end of
// the wall program) up to `target` steps, with Python observers called at
// every multiple of their interval. The GIL is held only inside observers and
// for a signal check every 2000 steps; an exception in an observer stops the
// run and is re-raised.
py::dict run_until(PySimulation& p, std::int64_t target, const py::list& observers) {
  std::vector<std::pair<std::int64_t, py::object>> obs;
  for (const auto& o : observers) {
    const auto t = o.cast<py::tuple>();
    obs.emplace_back(t[0].cast<std::int64_t>(), py::reinterpret_borrow<py::object>(t[1]));
  }
  bool reached = false;
  std::exception_ptr error;
  py::object self = py::cast(&p, py::return_value_policy::reference);
  const Simulation::StepHook hook = [&](const Simulation& sim) {
    p.loads_current = true;  // a step was taken: the contact stages hold its loads
    const std::int64_t k = sim.step_count();
    bool any = false;
    for (const auto& [every, fn] : obs) any = any || k % every == 0;
    if (any || k % 2000 == 0) {
      py::gil_scoped_acquire gil;
      try {
        for (const auto& [every, fn] : obs)
          if (k % every == 0) fn(self);
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      } catch (...) {
        error = std::current_exception();
        return false;
      }
    }
    if (k >= target) {
      reached = true;
      return false;
    }
    return true;
  };
  RunSummary r;
  if (p.sim->step_count() < target) {
    py::gil_scoped_release release;
    r = p.sim->run(hook);
  }
  if (error) std::rethrow_exception(error);
  py::dict d = summary_dict(r);
  if (reached) {
    d["status"] = "success";
    d["termination"] = "until";
    d["message"] = "reached the requested time or step count";
  }
  return d;
}

void check_threads(int threads) {
  if (threads < 1) throw py::value_error("threads = " + std::to_string(threads) + ": must be >= 1");
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<PySimulation> cls(m, "_Simulation",
                               "A fiberdem::Simulation and its thread count (use fiberdem.Simulation)");
  cls
      .def(py::init([](const Scene& scene, int threads, bool start) {
             check_threads(threads);
             auto p = std::make_unique<PySimulation>();
             p->sim = std::make_unique<Simulation>(scene);
             p->threads = threads;
             p->sim->set_threads(threads);
             if (start) start_fresh(*p->sim);
             return p;
           }),
           py::arg("scene"), py::arg("threads") = 1, py::arg("start") = true,
           "Build the simulation of a scene; start=True does what `fiberdem run` does first (load "
           "packing.from, place the walls).")
      .def("step", &step_n, py::arg("n") = 1, "Advance n steps (the GIL is released meanwhile).")
      .def("_run_until", &run_until, py::arg("target"), py::arg("observers"),
           "Simulation::run up to step `target` with observers [(every, callback)]; the summary dict.")
      .def("health", [](const PySimulation& p) { return p.sim->health_diagnostic(); },
           "Empty when the state is healthy, else the blow-up diagnostic (docs/stability.md).")
      .def_property_readonly("time", [](const PySimulation& p) { return p.sim->time(); }, "simulated time (s)")
      .def_property_readonly("step_count", [](const PySimulation& p) { return p.sim->step_count(); },
                             "steps taken")
      .def_property_readonly("dt", [](const PySimulation& p) { return p.sim->dt(); }, "time step (s)")
      .def_property_readonly("threads", [](const PySimulation& p) { return p.threads; },
                             "threads the simulation steps with")
      .def("critical_time_step", [](const PySimulation& p) { return p.sim->critical_time_step(); },
           "Critical time step estimate (s), as `fiberdem check` prints it.")
      .def("planned_end_time", [](const PySimulation& p) { return planned_end_time(*p.sim); },
           "End of the run the CLI would do: the duration or the end of the wall program (s).")
      .def_property_readonly("positions", [](py::object self) {
             return vec3_view(self.cast<PySimulation&>().sim->nodes().x, self);
           }, "node positions (N, 3) m, read-only view")
      .def_property_readonly("velocities", [](py::object self) {
             return vec3_view(self.cast<PySimulation&>().sim->nodes().v, self);
           }, "node velocities (N, 3) m/s, read-only view")
      .def_property_readonly("angular_velocities", [](py::object self) {
             return vec3_view(self.cast<PySimulation&>().sim->nodes().w, self);
           }, "node angular velocities (N, 3) rad/s, read-only view")
      .def_property_readonly("forces", [](py::object self) {
             return vec3_view(self.cast<PySimulation&>().sim->nodes().f, self);
           }, "node forces of the last step (N, 3) N, read-only view")
      .def_property_readonly("moments", [](py::object self) {
             return vec3_view(self.cast<PySimulation&>().sim->nodes().m, self);
           }, "node moments of the last step (N, 3) N m, read-only view")
      .def_property_readonly("masses", [](py::object self) {
             return scalar_view(self.cast<PySimulation&>().sim->nodes().mass, self);
           }, "lumped node masses (N,) kg, read-only view")
      .def_property_readonly("inertias", [](py::object self) {
             return scalar_view(self.cast<PySimulation&>().sim->nodes().inertia, self);
           }, "node rotational inertias (N,) kg m^2, read-only view")
      .def_property_readonly("fiber_ranges", [](const PySimulation& p) {
             const auto& fr = p.sim->fibers();
             py::array_t<std::int64_t> a({static_cast<py::ssize_t>(fr.size()), py::ssize_t{3}});
             auto v = a.mutable_unchecked<2>();
             for (std::size_t i = 0; i < fr.size(); ++i) {
               const auto k = static_cast<py::ssize_t>(i);
               v(k, 0) = fr[i].first_node;
               v(k, 1) = fr[i].nodes;
               v(k, 2) = fr[i].first_bond;
             }
             return a;
           }, "per fiber: first node, node count, first bond (element) (copy)")
      .def_property_readonly("element_radii", [](const PySimulation& p) {
             std::vector<double> r;
             for (const auto& f : p.sim->fibers()) r.insert(r.end(), f.nodes > 0 ? f.nodes - 1 : 0, f.radius);
             return py::array_t<double>(static_cast<py::ssize_t>(r.size()), r.data());
           }, "radius of every element (bond), fiber by fiber (copy)")
      .def("energies", [](const PySimulation& p) { return energies(*p.sim); },
           "kinetic, bond and contact elastic energies (J)")
      .def("observables", [](const PySimulation& p) { return observables(*p.sim); },
           "the current row of timeseries.csv as a dict (wall forces and positions, phi, ...)")
      .def("save", [](const PySimulation& p, const std::filesystem::path& path) {
             save_checkpoint(*p.sim, path);
           }, py::arg("path"), "Write a checkpoint (the CLI's format; atomic).")
      .def("_restore", [](PySimulation& p, const std::filesystem::path& path) {
             load_checkpoint(*p.sim, path, RestoreMode::resume);
             p.loads_current = false;  // the checkpoint holds no loads (contact_records.hpp)
           }, py::arg("path"),
           "Continue from a checkpoint (RestoreMode::resume); contacts() and walls() need a step first.");

  m.def("_run", [](const Scene& scene, const std::filesystem::path& out, int threads, bool force,
                   bool progress) {
        check_threads(threads);
        RunOptions o;
        o.out_dir = out;
        o.threads = threads;
        o.force = force;
        o.progress = progress;
        o.adaptive_threads = false;
        RunSummary r;
        {
          py::gil_scoped_release release;
          r = run_scene(scene, o);
        }
        return summary_dict(r);
      }, py::arg("scene"), py::arg("out"), py::arg("threads") = 1, py::arg("force") = false,
      py::arg("progress") = false,
      "`fiberdem run` of a scene into the output folder `out` (the GIL released); the summary as a dict.");
  bind_contacts(m, cls);
}

}  // namespace fiberdem::python
