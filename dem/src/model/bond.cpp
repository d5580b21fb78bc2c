#include "fiberdem/model/bond.hpp"

#include <cmath>
#include <numbers>

namespace fiberdem {

BondParams make_bond_params(double youngs, double poisson, double radius, double rest_length,
                            double beta_b, double m_eff, double j_eff) {
  const double pi = std::numbers::pi;
  const double area = pi * radius * radius;
  const double i_area = pi * std::pow(radius, 4) / 4.0;  // I, Section 2
  const double i_polar = 2.0 * i_area;                    // I_p
  const double shear_mod = youngs / (2.0 * (1.0 + poisson));  // G_b
  BondParams p{};
  p.kn = youngs * area / rest_length;          // Eq. 3
  p.kt = shear_mod * area / rest_length;       // Eq. 4
  p.ktwist = shear_mod * i_polar / rest_length;  // Eq. 5
  p.kbend = youngs * i_area / rest_length;     // Eq. 6
  p.cn = beta_b * std::sqrt(2.0 * m_eff * p.kn);         // Eq. 7
  p.ct = beta_b * std::sqrt(2.0 * m_eff * p.kt);         // Eq. 8
  p.ctwist = beta_b * std::sqrt(2.0 * j_eff * p.ktwist);  // Eq. 9
  p.cbend = beta_b * std::sqrt(2.0 * j_eff * p.kbend);    // Eq. 10
  p.rest_length = rest_length;
  return p;
}

namespace {
// Rodrigues without normalising the axis: k = a x b (|k| = sin phi),
// u' = u + k x u + k x (k x u) / (1 + cos phi). Valid for cos phi > -1;
// a bond never flips within one step.
[[gnu::always_inline]] inline Vec3 rodrigues(const Vec3& k, double inv_1pc, const Vec3& u) {
  const Vec3 ku = k.cross(u);
  return u + ku + inv_1pc * k.cross(ku);
}
}  // namespace

Vec3 rotate_minimal(const Vec3& a, const Vec3& b, const Vec3& u) {
  return rodrigues(a.cross(b), 1.0 / (1.0 + a.dot(b)), u);
}

namespace {
// The frame rotation of one step, shared by the two stored vectors: the
// minimal rotation n_old -> n (Rodrigues with k = n_old x n, |k| = sin phi),
// then the spin about n by (cos_spin, sin_spin).
struct FrameRotation {
  Vec3 k;
  double inv_1pc;  // 1 / (1 + cos phi); a bond never flips within one step
  Vec3 n;
  double cs, sn;
  [[gnu::always_inline]] Vec3 apply(const Vec3& u) const {
    Vec3 r = rodrigues(k, inv_1pc, u);
    r = cs * r + sn * n.cross(r);
    return r - r.dot(n) * n;  // remove the round-off component along n
  }
};

// Carry a stored perpendicular vector into the new frame (model-notes:
// rotate, do not just project). The rotation keeps the magnitude to
// round-off; the magnitude is restored exactly only when the round-off
// could matter (relative change above 1e-12), which a rotation never
// produces: no square root per bond and step in practice.
[[gnu::always_inline]] inline Vec3 carry(const Vec3& u, const FrameRotation& rot) {
  const double mag2 = u.squaredNorm();
  if (mag2 == 0.0) return u;
  const Vec3 r = rot.apply(u);
  const double r2 = r.squaredNorm();
  if (!(r2 > 0.0)) return Vec3::Zero();
  const double rel = r2 / mag2 - 1.0;
  if (std::abs(rel) < 1e-12) return r;
  return r * std::sqrt(mag2 / r2);
}
}  // namespace

BondLoad update_bond(const BondParams& p, const BondKinematics& k, BondState& s, double dt) {
  const Vec3 d = k.xj - k.xi;
  const double len = d.norm();
  const Vec3 n = d / len;
  const Vec3 half = 0.5 * d;

  // Frame update of the incremental quantities.
  // Spin of the frame about the new axis: for a rigid rotation by
  // phi = |w| dt about w (w the mean angular velocity, c = cos(w, n)) the
  // exact turn is 2 atan(tan(phi/2) c); to 5th order
  // phi c (1 + phi^2 (1 - c^2)/12) = (w.n) dt (1 + dt^2 (|w|^2 - (w.n)^2)/12),
  // which needs no square root.
  const Vec3 wm = 0.5 * (k.wi + k.wj);
  const double w2 = wm.squaredNorm();
  double spin = 0.0;
  if (w2 > 0.0) {
    const double wn_dt = wm.dot(n) * dt;
    const double phi2 = w2 * dt * dt;
    if (phi2 < 1e-4) {
      spin = wn_dt * (1.0 + (phi2 - wn_dt * wn_dt) / 12.0);
    } else {
      const double phi = std::sqrt(phi2);
      spin = 2.0 * std::atan(std::tan(0.5 * phi) * (wn_dt / phi));
    }
  }
  FrameRotation rot;
  if (std::abs(spin) < 1e-2) {
    // Taylor to 5th order: error below spin^6/720 ~ 1e-15 relative.
    const double s2 = spin * spin;
    rot.cs = 1.0 - s2 * (0.5 - s2 / 24.0);
    rot.sn = spin * (1.0 - s2 * (1.0 / 6.0 - s2 / 120.0));
  } else {
    rot.cs = std::cos(spin);
    rot.sn = std::sin(spin);
  }
  rot.k = s.axis.cross(n);
  rot.inv_1pc = 1.0 / (1.0 + s.axis.dot(n));
  rot.n = n;
  s.shear_force = carry(s.shear_force, rot);
  s.bend_moment = carry(s.bend_moment, rot);
  s.axis = n;

  // Relative velocity of j's bond point w.r.t. i's, at the bond midpoint.
  const Vec3 v_rel = k.vj - k.vi - (k.wi + k.wj).cross(half);
  const double v_n = v_rel.dot(n);
  const Vec3 v_t = v_rel - v_n * n;
  const Vec3 w_rel = k.wj - k.wi;
  const double twist_rate = w_rel.dot(n);
  const Vec3 bend_rate = w_rel - twist_rate * n;

  // Increments, Eqs. 4-6 (the stored loads act on j against its relative motion).
  s.shear_force -= p.kt * dt * v_t;
  s.twist_moment -= p.ktwist * dt * twist_rate;
  s.bend_moment -= p.kbend * dt * bend_rate;

  // Eq. 3 (total stretch) + damping Eqs. 7-8.
  const Vec3 force_j = (-p.kn * (len - p.rest_length) - p.cn * v_n) * n + s.shear_force -
                       p.ct * v_t;
  // Eqs. 5-6 + damping Eqs. 9-10.
  const Vec3 bond_moment_j =
      (s.twist_moment - p.ctwist * twist_rate) * n + s.bend_moment - p.cbend * bend_rate;
  // The force acts at the bond midpoint: lever moment (-d/2) x F on both nodes
  // (node i: (d/2) x (-F)), so angular momentum is conserved exactly.
  const Vec3 lever = (-half).cross(force_j);
  return {force_j, lever - bond_moment_j, lever + bond_moment_j};
}

double bond_energy(const BondParams& p, const Vec3& xi, const Vec3& xj, const BondState& s) {
  const double stretch = (xj - xi).norm() - p.rest_length;
  return 0.5 * p.kn * stretch * stretch + 0.5 * s.shear_force.squaredNorm() / p.kt +
         0.5 * s.twist_moment * s.twist_moment / p.ktwist +
         0.5 * s.bend_moment.squaredNorm() / p.kbend;
}

}  // namespace fiberdem
