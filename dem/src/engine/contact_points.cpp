// ContactEngine::contact_points: the last step's active contacts for the
// observers (VTK contacts_*.vtp). Reads the pair slots, the fiber-contact
// stage's side loads and the wall hits; computes nothing the step uses.
#include "engine/contact_engine.hpp"

namespace fiberdem {

std::vector<ContactPoint> ContactEngine::contact_points(const NodeArrays& nodes) const {
  std::vector<ContactPoint> out;
  const auto& slots = pairs_.slots();
  const auto& loads = pair_contacts_.side_loads();
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const PairSlot& p = slots[k];
    if (!p.active || 2 * k + 1 >= loads.size()) continue;
    // Side records 2k (element i) and 2k + 1 (element j): the force on i and
    // the axis parameters of the two closest points (contact::lever_load).
    const contact::Segment a = el_.segment(nodes, p.i), b = el_.segment(nodes, p.j);
    const Eigen::Vector3d ca = a.p0 + loads[2 * k].s * (a.p1 - a.p0);
    const Eigen::Vector3d cb = b.p0 + loads[2 * k + 1].s * (b.p1 - b.p0);
    ContactPoint c;
    c.point = 0.5 * (ca + cb);
    const Eigen::Vector3d d = ca - cb;
    const double dn = d.norm();
    c.normal = dn > 0.0 ? Eigen::Vector3d(d / dn) : Eigen::Vector3d::Zero();
    c.force = loads[2 * k].f;
    c.normal_force = p.fn;
    c.tangential_force = p.ft;
    c.type = p.type;
    c.sticking = p.sticking;
    c.element_a = p.i;
    c.element_b = p.j;
    out.push_back(c);
  }
  const auto& walls = walls_.walls();
  for (const WallHit& h : wall_contacts_.hits()) {
    const std::size_t w = wall_contacts_.wall_of(h, walls.size());
    const Wall& spec = walls[w].spec;
    ContactPoint c;
    c.point = h.point;
    if (spec.kind == Wall::Kind::plane) {
      c.normal = spec.normal.normalized();
    } else {  // inside of a cylinder: towards the axis
      const Eigen::Vector3d ax = spec.normal.normalized();
      Eigen::Vector3d r = h.point - spec.point;
      r -= r.dot(ax) * ax;
      const double rn = r.norm();
      c.normal = rn > 0.0 ? Eigen::Vector3d(-r / rn) : Eigen::Vector3d::Zero();
    }
    c.force = h.force_on_elem;
    c.normal_force = h.fn;
    c.tangential_force = h.ft;
    c.type = h.type;
    c.sticking = h.ft < walls_.params(w, el_.elems[h.element].material).mu * h.fn;
    c.wall = static_cast<int>(w);
    c.element_a = h.element;
    out.push_back(c);
  }
  return out;
}

}  // namespace fiberdem
