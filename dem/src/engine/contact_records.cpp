// Records of the contact stages' last evaluation (fiberdem/contact_records.hpp).
#include "fiberdem/contact_records.hpp"

#include <limits>
#include <stdexcept>

#include "engine/contact_engine.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem {

namespace {

using contact::Segment;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The unit normal of a wall contact, from the wall into the element, as the
// wall's geometry gives it at the element's axis point of parameter s
// (contact/wall_contact.cpp: the plane's normal; the inward radial direction
// of the cylinder).
Vector3d wall_normal(const Wall& w, const Segment& sa, double s) {
  if (w.kind == Wall::Kind::plane) return w.normal;
  const Vector3d pc = s == 0.0 ? sa.p0 : s == 1.0 ? sa.p1 : Vector3d(sa.p0 + s * (sa.p1 - sa.p0));
  const Vector3d q = pc - w.point;
  const Vector3d radial = q - q.dot(w.normal) * w.normal;
  const double rho = radial.norm();
  return rho > 0.0 ? Vector3d(-radial / rho) : Vector3d::Constant(kNaN);
}

}  // namespace

std::vector<ContactRecord> contact_records(const Simulation& sim) {
  std::vector<ContactRecord> out;
  const ContactEngine* ce = sim.contacts();
  if (!ce) return out;
  const ElementTable& el = ce->elements();
  const NodeArrays& nd = sim.nodes();
  const auto& slots = ce->pairs();
  const auto& loads = ce->pair_loads();
  bool any_active = false;
  for (const PairSlot& p : slots) any_active = any_active || p.active;
  if (any_active && loads.size() != 2 * slots.size())
    throw std::logic_error(
        "contact records: the contact stages hold a restored checkpoint's pairs but no loads "
        "yet; take a step first");
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const PairSlot& p = slots[k];
    if (!p.active) continue;
    ContactRecord r;
    r.a = p.i;
    r.b = p.j;
    r.fiber_a = el.elems[p.i].fiber;
    r.fiber_b = el.elems[p.j].fiber;
    r.type = p.type;
    r.fn = p.fn;
    r.ft = p.ft;
    r.overlap = p.delta;
    r.sticking = p.sticking;
    // The point and normal the law was evaluated with (PairSlot): on the
    // arcs for curved elements, the line contact's own for a nearly
    // parallel pair, else the chords' closest-point geometry after the
    // joint rule.
    r.point = p.point;
    r.normal = p.normal;
    const Vector3d& f = loads[2 * k].f;  // force on a (contact::LeverLoad of side i)
    r.normal_force = p.fn * r.normal;
    r.tangential_force = f - r.normal_force;
    out.push_back(r);
  }
  const auto& walls = ce->walls();
  const std::size_t nw = walls.size();
  for (const WallHit& h : ce->wall_hits()) {
    ContactRecord r;
    r.a = h.element;
    r.wall = static_cast<std::int32_t>((h.slot / FiberWallContacts::kWallSlots) % nw);
    r.fiber_a = el.elems[h.element].fiber;
    r.type = h.type;
    r.fn = h.fn;
    r.ft = h.ft;
    r.overlap = h.delta;
    r.sticking = h.sticking;
    r.point = h.point;
    r.normal =
        wall_normal(walls[static_cast<std::size_t>(r.wall)].spec, el.segment(nd, h.element), h.s);
    r.tangential_force = h.friction;
    r.normal_force = h.force_on_elem - h.friction;
    out.push_back(r);
  }
  return out;
}

std::vector<WallStatus> wall_status(const Simulation& sim) {
  std::vector<WallStatus> out;
  const ContactEngine* ce = sim.contacts();
  if (!ce) return out;
  for (const WallState& w : ce->walls()) {
    WallStatus s;
    s.name = w.spec.name;
    s.kind = w.spec.kind;
    s.point = w.spec.point;
    s.normal = w.spec.normal;
    s.radius = w.spec.radius;
    s.position = w.spec.point.dot(w.spec.travel_axis);
    s.velocity = w.motion.velocity();
    s.force = w.force;
    s.normal_force = w.normal_force;
    s.shear_axial = w.shear_axial;
    s.contacts = w.contacts;
    s.motion_segment = w.motion.has_program() ? static_cast<std::int64_t>(w.motion.segment()) : -1;
    s.motion_finished = w.motion.finished();
    out.push_back(s);
  }
  return out;
}

}  // namespace fiberdem
