#include "engine/wall_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fiberdem {

WallSet::WallSet(const Scene& scene)
    : nmat_(scene.materials.size()), normal_(scene.contact.normal) {
  for (const auto& w : scene.walls) {
    WallState ws;
    ws.spec = w;
    ws.motion = WallMotion(w);
    walls_.push_back(ws);
    // Fiber-wall parameters per material (wall material, friction).
    for (const Material& m : scene.materials) {
      contact::PairParams p;
      p.normal = scene.contact.normal;
      p.tangential = scene.contact.tangential;
      p.e_star = contact::wall_effective_modulus(m.youngs, m.poisson, w.youngs, w.poisson);
      p.g_star = contact::shear_effective_modulus(m.youngs, m.poisson, w.youngs, w.poisson);
      p.mu = w.friction.value_or(scene.contact.mu_fw);
      p.beta_c = m.contact_damping;
      p.scale_stored_force = scene.contact.tangential_unload_scaling;
      fw_params_.push_back(p);
    }
  }
}

void WallSet::advance(double dt) {
  for (auto& w : walls_) {
    if (!w.motion.has_program()) continue;
    w.motion.advance(w.spec.point, dt, w.normal_force);
  }
}

void WallSet::place(const NodeArrays& nd, const std::vector<FiberRange>& fibers) {
  for (auto& w : walls_) {
    if (w.spec.kind != Wall::Kind::plane) continue;
    const Eigen::Vector3d& ax = w.spec.travel_axis;
    if (w.spec.start_gap) {
      double top = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < nd.size(); ++i)
        top = std::max(top, nd.x[i].dot(ax) + fibers[nd.fiber[i]].radius);
      if (std::isfinite(top)) w.spec.point += (top + *w.spec.start_gap - w.spec.point.dot(ax)) * ax;
    }
    w.motion.resolve_start(w.spec.point.dot(ax));
  }
}

double WallSet::motion_end_time() const {
  double t = -1.0;
  for (const auto& w : walls_) {
    if (!w.motion.has_program()) continue;
    const double start = w.motion.start_position();
    if (!std::isfinite(start)) return std::numeric_limits<double>::infinity();
    t = std::max(t, w.motion.total_time(start));
  }
  return t < 0.0 ? std::numeric_limits<double>::infinity() : t;
}

bool WallSet::motion_finished() const {
  bool any = false;
  for (const auto& w : walls_) {
    if (!w.motion.has_program()) continue;
    any = true;
    if (!w.motion.finished()) return false;
  }
  return any;
}

double WallSet::update_travel() {
  // Whatever moved them: a motion step, a restored checkpoint.
  const std::size_t nw = walls_.size();
  if (prev_.size() != nw) {
    prev_.clear();
    for (const auto& w : walls_) prev_.push_back(w.spec.point);
  }
  for (std::size_t w = 0; w < nw; ++w) {
    travel_ += (walls_[w].spec.point - prev_[w]).norm() * (1.0 + 1e-12) + 1e-15 * (1.0 + travel_);
    prev_[w] = walls_[w].spec.point;
  }
  return travel_;
}

void WallSet::clear_force_sums() {
  for (auto& w : walls_) {
    w.force.setZero();
    w.contacts = 0;
    w.normal_force = 0.0;
    w.shear_axial = 0.0;
  }
}

void WallSet::add_contact_force(std::size_t w, const Eigen::Vector3d& fw,
                                const Eigen::Vector3d& point) {
  WallState& ws = walls_[w];
  ws.force += fw;
  ++ws.contacts;
  if (ws.spec.kind == Wall::Kind::plane) {
    ws.normal_force += -fw.dot(ws.spec.normal);
  } else {
    // Radial outward component (normal stress) and drag along -axis.
    const Eigen::Vector3d& ax = ws.spec.normal;
    const Eigen::Vector3d c = point - ws.spec.point;
    Eigen::Vector3d radial = c - c.dot(ax) * ax;
    const double rn = radial.norm();
    if (rn > 0.0) radial /= rn;
    ws.normal_force += fw.dot(radial);
    ws.shear_axial += -fw.dot(ax);
  }
}

double WallSet::reference_stiffness(const ContactElement& e, const Material& m, double len) const {
  const double r = e.radius;
  const double d = 0.05 * r;
  double k_max = 0.0;
  for (const auto& w : walls_) {
    const double es =
        contact::wall_effective_modulus(m.youngs, m.poisson, w.spec.youngs, w.spec.poisson);
    double k = 0.0;
    for (auto t : {contact::ContactType::wall_parallel, contact::ContactType::wall_end})
      k = std::max(k, contact::normal_force<double>(t, normal_, r, es, d, 0.0, len).stiffness);
    k_max = std::max(k_max, k);
  }
  return k_max;
}

}  // namespace fiberdem
