// Contact kernel: normal law + damping + friction + history (Eqs. 16-28).
#include "contact/kernel.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

std::string bad(const char* key, double v, const char* rule) {
  std::ostringstream os;
  os << "contact." << key << " = " << v << ": " << rule;
  return os.str();
}

}  // namespace

std::string PairParams::validate() const {
  if (!(e_star > 0.0)) return bad("e_star", e_star, "must be > 0");
  if (tangential == TangentialModel::mindlin && !(g_star > 0.0))
    return bad("g_star", g_star, "must be > 0 for the Mindlin model");
  if (!(mu >= 0.0)) return bad("mu", mu, "must be >= 0");
  if (!(beta_c >= 0.0)) return bad("beta_c", beta_c, "must be >= 0");
  if (!(normal.kappa > 0.0)) return bad("kappa", normal.kappa, "must be > 0");
  if (!(normal.alpha > 0.0)) return bad("alpha", normal.alpha, "must be > 0");
  return {};
}

Vector3d coulomb_force(double mu, double normal_force, const Vector3d& v_t) {
  const double speed = v_t.norm();
  // Below the smallest normal double the direction is not representable.
  if (!(speed > std::numeric_limits<double>::min())) return Vector3d::Zero();
  return (-mu * normal_force / speed) * v_t;  // Eq. 24
}

Vector3d rotate_into_tangent_plane(const Vector3d& f, const Vector3d& normal) {
  const Vector3d ft = f - f.dot(normal) * normal;
  const double n2 = ft.squaredNorm();
  if (!(n2 > 0.0)) return Vector3d::Zero();
  return ft * std::sqrt(f.squaredNorm() / n2);
}

ContactResult evaluate_contact(const ContactGeometry& g, const PairParams& p, double r,
                               double m_eff, const Vector3d& v_rel, double dt, ContactHistory& h) {
  // Eqs. 16-23 (normal_laws.hpp dispatches by type and guards the log term).
  const NormalForce<double> nf =
      normal_force<double>(g.type, p.normal, r, p.e_star, g.delta, g.theta, g.contact_length);
  return evaluate_contact(g, nf, p, r, m_eff, v_rel, dt, h);
}

ContactResult evaluate_contact(const ContactGeometry& g, const NormalForce<double>& nf,
                               const PairParams& p, double r, double m_eff, const Vector3d& v_rel,
                               double dt, ContactHistory& h) {
  assert(g.delta > 0.0 && m_eff > 0.0 && dt > 0.0 && r > 0.0);
  const double v_n = v_rel.dot(g.normal);
  // Eq. 27; the net normal force never attracts.
  const double fn = std::max(0.0, nf.force + normal_damping_force(p.beta_c, nf, m_eff, v_n));
  const Vector3d v_t = v_rel - v_n * g.normal;
  const double cap = p.mu * fn;

  ContactResult res{};
  res.normal_force = fn;
  res.elastic_normal_force = nf.force;
  Vector3d ft;
  if (p.tangential == TangentialModel::coulomb) {
    ft = coulomb_force(p.mu, fn, v_t);
    h.tangential_force.setZero();
  } else {
    // Eq. 25: carry the stored force into the current tangent plane, add the
    // elastic increment, then cap at mu F_n (sliding) or add Eq. 28 damping
    // (sticking).
    const double kt = mindlin_stiffness(p.g_star, r, g.delta);
    Vector3d stored = rotate_into_tangent_plane(h.tangential_force, g.normal);
    // K_t(delta) of the spring (docs/contact.md, "Mindlin stiffness band";
    // issue 16). While K_t stays within stiffness_band of the K_t the stored
    // force refers to (h.stiffness), the spring keeps that stiffness: a
    // linear spring, exactly conservative, whatever the overlap does inside
    // the band. Any rule that follows every change of K_t makes a sticking
    // contact whose overlap vibrates either gain energy (Eq. 25 as printed:
    // unloading keeps F_t, and a loop through a shallower overlap returns
    // more than it stored) or ratchet (scaling F_t by the K_t ratio on
    // unloading drains F_t every cycle, so a fiber on a slope creeps). Beyond
    // the band the spring takes the new K_t without creating energy: the
    // stored force is scaled by K_t(new) / K_t(old) when K_t drops and kept
    // when it grows, so F_t^2 / (2 K_t) never rises.
    double k_ref = h.stiffness > 0.0 ? h.stiffness : kt;
    if (!p.scale_stored_force) {
      k_ref = kt;
    } else if (kt < k_ref * (1.0 - stiffness_band)) {
      stored *= kt / k_ref;
      k_ref = kt;
    } else if (kt > k_ref * (1.0 + stiffness_band)) {
      k_ref = kt;
    }
    Vector3d spring = stored - (k_ref * dt) * v_t;
    const double s_norm = spring.norm();
    if (s_norm >= cap) {
      spring = s_norm > 0.0 ? Vector3d((cap / s_norm) * spring) : Vector3d::Zero();
      ft = spring;
    } else {
      ft = spring - (p.beta_c * std::sqrt(2.0 * m_eff * k_ref)) * v_t;  // Eq. 28
      const double f_norm = ft.norm();
      if (f_norm > cap) ft *= cap / f_norm;
    }
    h.tangential_force = spring;
    h.stiffness = k_ref;
  }
  res.tangential = ft;
  res.tangential_force = ft.norm();
  res.sticking = res.tangential_force < cap;
  res.force_on_a = fn * g.normal + ft;
  return res;
}

double wall_friction_point(const ContactGeometry& g, double element_length,
                           const ContactHistory& h) {
  if (!(h.stiffness > 0.0) || !(h.anchor_s >= 0.0)) return g.s;  // no spring yet
  // The part of the element in contact: all of it (both ends in), the
  // penetrating part of a partial line contact (L_c from the deep end), or
  // the end of a wall_end contact.
  double lo = g.s, hi = g.s;
  if (g.type == ContactType::wall_parallel) {
    const double f = g.spans_element || !(element_length > 0.0)
                         ? 1.0
                         : std::min(1.0, g.contact_length / element_length);
    lo = g.s < 0.5 ? 0.0 : 1.0 - f;
    hi = g.s < 0.5 ? f : 1.0;
  }
  return std::clamp(h.anchor_s, lo, hi);
}

double wall_profile_energy(const ContactGeometry& g, double elastic_normal_force) {
  if (g.type != ContactType::wall_parallel) return 0.0;
  const double s_part = g.spans_element ? g.s : 1.0 / 3.0;
  const double ds = s_part - 0.5;
  return 6.0 * elastic_normal_force * g.delta * ds * ds;
}

}  // namespace fiberdem::contact
