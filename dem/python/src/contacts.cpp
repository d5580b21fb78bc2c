// Simulation.contacts() and Simulation.walls(): the contact stages' records
// (fiberdem/contact_records.hpp) as numpy structured arrays (docs/python.md,
// "Contacts and walls"). One copy per call; a record array is what the
// caller keeps (the stages overwrite their records every step).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fiberdem/contact/types.hpp"
#include "fiberdem/contact_records.hpp"

namespace py = pybind11;

namespace fiberdem::python {
namespace {

// One row of Simulation.contacts() (a numpy record, packed by pybind11's
// dtype with the struct's offsets). Field names in docs/python.md.
struct ContactRow {
  std::int64_t a, b;
  std::int32_t wall, fiber_a, fiber_b;
  std::uint8_t type;
  bool is_static;
  double point[3], normal[3], normal_force[3], tangential_force[3];
  double fn, ft, overlap;
};

// One row of Simulation.walls().
struct WallRow {
  char name[32];
  std::uint8_t kind;  // 0 plane, 1 cylinder
  bool motion_finished;
  std::int32_t contacts;
  std::int64_t motion_segment;
  double point[3], normal[3], velocity[3], force[3];
  double radius, position, normal_force, shear_axial;
};

void put3(double (&dst)[3], const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) dst[k] = v[k];
}

void require_loads(const PySimulation& p, const char* what) {
  if (!p.loads_current)
    throw std::runtime_error(std::string(what) +
                             ": a resumed simulation holds the checkpoint's contacts but not their "
                             "forces; take a step first (the forces are those of the last step)");
}

py::array contacts_array(const PySimulation& p) {
  require_loads(p, "contacts()");
  const std::vector<ContactRecord> recs = contact_records(*p.sim);
  py::array_t<ContactRow> a(static_cast<py::ssize_t>(recs.size()));
  auto* rows = static_cast<ContactRow*>(a.mutable_data());
  // Padding bytes zero too: equal records are equal bytes (tobytes()).
  if (!recs.empty()) std::memset(static_cast<void*>(rows), 0, recs.size() * sizeof(ContactRow));
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const ContactRecord& r = recs[i];
    ContactRow& row = rows[i];
    row.a = r.a;
    row.b = r.b;
    row.wall = r.wall;
    row.fiber_a = r.fiber_a;
    row.fiber_b = r.fiber_b;
    row.type = static_cast<std::uint8_t>(r.type);
    row.is_static = r.sticking;
    put3(row.point, r.point);
    put3(row.normal, r.normal);
    put3(row.normal_force, r.normal_force);
    put3(row.tangential_force, r.tangential_force);
    row.fn = r.fn;
    row.ft = r.ft;
    row.overlap = r.overlap;
  }
  return a;
}

py::array walls_array(const PySimulation& p) {
  require_loads(p, "walls()");
  const std::vector<WallStatus> ws = wall_status(*p.sim);
  py::array_t<WallRow> a(static_cast<py::ssize_t>(ws.size()));
  auto* rows = static_cast<WallRow*>(a.mutable_data());
  if (!ws.empty()) std::memset(static_cast<void*>(rows), 0, ws.size() * sizeof(WallRow));
  for (std::size_t i = 0; i < ws.size(); ++i) {
    const WallStatus& w = ws[i];
    WallRow& row = rows[i];
    // Scene names are short identifiers; a longer one is cut (the full name
    // is in the scene).
    std::strncpy(row.name, w.name.c_str(), sizeof(row.name) - 1);
    row.kind = w.kind == Wall::Kind::plane ? 0 : 1;
    row.motion_finished = w.motion_finished;
    row.contacts = w.contacts;
    row.motion_segment = w.motion_segment;
    put3(row.point, w.point);
    put3(row.normal, w.normal);
    put3(row.velocity, w.velocity);
    put3(row.force, w.force);
    row.radius = w.radius;
    row.position = w.position;
    row.normal_force = w.normal_force;
    row.shear_axial = w.shear_axial;
  }
  return a;
}

}  // namespace

void bind_contacts(py::module_& m, py::class_<PySimulation>& cls) {
  PYBIND11_NUMPY_DTYPE_EX(ContactRow, a, "a", b, "b", wall, "wall", fiber_a, "fiber_a", fiber_b,
                          "fiber_b", type, "type", is_static, "static", point, "point", normal,
                          "normal", normal_force, "normal_force", tangential_force,
                          "tangential_force", fn, "fn", ft, "ft", overlap, "overlap");
  PYBIND11_NUMPY_DTYPE(WallRow, name, kind, motion_finished, contacts, motion_segment, point,
                       normal, velocity, force, radius, position, normal_force, shear_axial);
  py::tuple types(contact::contact_type_count);
  for (int t = 0; t < contact::contact_type_count; ++t)
    types[static_cast<std::size_t>(t)] =
        py::str(std::string(contact::contact_type_names[static_cast<std::size_t>(t)]));
  m.attr("CONTACT_TYPES") = types;
  m.def(
      "_contact_dtype", []() { return py::dtype::of<ContactRow>(); },
      "numpy dtype of the rows of Simulation.contacts()");
  m.def(
      "_wall_dtype", []() { return py::dtype::of<WallRow>(); },
      "numpy dtype of the rows of Simulation.walls() (name as bytes)");
  cls.def("contacts", &contacts_array,
          "Active contacts of the last step as a numpy structured array (a copy): fiber pairs in "
          "ascending (a, b) (the rows of contact_forces.csv), then wall contacts.")
      .def("walls", &walls_array,
           "Per wall its position, velocity and the force sums of the last step (structured "
           "array).");
}

}  // namespace fiberdem::python
