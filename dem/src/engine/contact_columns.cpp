// The time-series columns of the contact stages (ContactEngine::columns /
// values): counts of the pair loop, wall positions and forces, and the
// container observables (container_observer.hpp).
#include "engine/contact_engine.hpp"

namespace fiberdem {

std::vector<std::string> ContactEngine::columns() const {
  std::vector<std::string> c;
  if (fiber_fiber_) {
    c.insert(c.end(), {"ff_contacts", "ff_hemisphere_hemisphere", "ff_hemisphere_cylinder",
                       "ff_cylinder_parallel", "ff_cylinder_skewed", "ff_static_fraction",
                       "max_overlap_over_r", "ff_candidate_pairs", "neighbor_rebuilds",
                       "contacts_per_element", "lb_over_lambda"});
  }
  if (!walls_.empty()) c.push_back("fw_contacts");
  bool cylinder = false;
  for (const auto& w : walls_.walls()) {
    if (w.spec.kind == Wall::Kind::plane) {
      c.push_back(w.spec.name + "_position_m");
      c.push_back(w.spec.name + "_force_N");
    } else {
      cylinder = true;
    }
    c.push_back(w.spec.name + "_fx_N");
    c.push_back(w.spec.name + "_fy_N");
    c.push_back(w.spec.name + "_fz_N");
  }
  if (cylinder) {
    c.insert(c.end(), {"wetted_height_m", "solid_fraction", "wall_sigma_rr_Pa", "wall_sigma_ry_Pa",
                       "wall_stress_ratio"});
  }
  return c;
}

void ContactEngine::values(const Simulation& sim, std::vector<double>& out) const {
  if (fiber_fiber_) {
    const double n = stats_.fiber_fiber;
    out.insert(out.end(), {n, double(stats_.by_type[0]), double(stats_.by_type[1]),
                           double(stats_.by_type[2]), double(stats_.by_type[3]),
                           n > 0 ? stats_.fiber_fiber_static / n : 0.0, stats_.max_overlap_ratio,
                           double(pairs_.slots().size()), double(pairs_.rebuilds())});
    // Resolution (issue 17, docs/resolution.md): contacts per element c
    // (each fiber-fiber contact on two elements, a wall contact on one);
    // the mean contact spacing along a fiber is l_b / c, and the span
    // between contacts on opposite sides lambda ~ 2 l_b / c, so
    // l_b / lambda = c / 2. Above 1/3 the rigid elements lock.
    const double ne = static_cast<double>(el_.size());
    const double c = ne > 0.0 ? (2.0 * n + stats_.fiber_wall) / ne : 0.0;
    out.insert(out.end(), {c, 0.5 * c});
  }
  if (!walls_.empty()) out.push_back(stats_.fiber_wall);
  for (const auto& w : walls_.walls()) {
    if (w.spec.kind == Wall::Kind::plane) {
      out.push_back(w.spec.point.dot(w.spec.travel_axis));
      out.push_back(w.normal_force);
    }
    out.insert(out.end(), {w.force.x(), w.force.y(), w.force.z()});
  }
  ContainerState cs;
  if (observe_container(walls_, sim.nodes(), sim.fibers(), el_.fiber_volume, cs))
    out.insert(out.end(),
               {cs.wetted_height, cs.solid_fraction, cs.sigma_rr, cs.sigma_ry, cs.stress_ratio});
}

}  // namespace fiberdem
