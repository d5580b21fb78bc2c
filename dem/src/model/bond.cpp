#include "fiberdem/model/bond.hpp"

#include "model/bond_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fiberdem {

BondParams make_bond_params(double youngs, double poisson, double radius, double rest_length,
                            double beta_b, double m_eff, double j_eff,
                            double shear_coefficient) {
  const double pi = std::numbers::pi;
  const double area = pi * radius * radius;
  const double i_area = pi * std::pow(radius, 4) / 4.0;  // I, Section 2
  const double i_polar = 2.0 * i_area;                    // I_p
  const double shear_mod = youngs / (2.0 * (1.0 + poisson));  // G_b
  BondParams p{};
  p.kn = youngs * area / rest_length;          // Eq. 3
  p.kt = shear_coefficient * shear_mod * area / rest_length;  // Eq. 4 (kappa_s = 1: the paper's)
  p.ktwist = shear_mod * i_polar / rest_length;  // Eq. 5
  p.kbend = youngs * i_area / rest_length;     // Eq. 6
  p.cn = beta_b * std::sqrt(2.0 * m_eff * p.kn);         // Eq. 7
  p.ct = beta_b * std::sqrt(2.0 * m_eff * p.kt);         // Eq. 8
  p.ctwist = beta_b * std::sqrt(2.0 * j_eff * p.ktwist);  // Eq. 9
  p.cbend = beta_b * std::sqrt(2.0 * j_eff * p.kbend);    // Eq. 10
  p.rest_length = rest_length;
  return p;
}

BondParams with_retardation_of(BondParams p, const BondParams& reference) {
  p.cn = reference.cn / reference.kn * p.kn;
  p.ct = reference.ct / reference.kt * p.kt;
  p.ctwist = reference.ctwist / reference.ktwist * p.ktwist;
  p.cbend = reference.cbend / reference.kbend * p.kbend;
  return p;
}

double max_retardation_time(const BondParams& p) {
  return std::max({p.cn / p.kn, p.ct / p.kt, p.ctwist / p.ktwist, p.cbend / p.kbend});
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

// One bond through the lane implementation with N = 1 (model/bond_lanes.hpp,
// Eqs. 3-10): the same code as the engine's 4-lane blocks, hence the same bits.
BondLoad update_bond(const BondParams& p, const BondKinematics& k, BondState& s, double dt) {
  BondLoad out;
  const bond_lanes::BondLaneRefs<1> ref{{&p}, {&k.xi}, {&k.xj}, {&k.vi}, {&k.vj},
                                        {&k.wi}, {&k.wj}, {&s}, {&out}};
  bond_lanes::update_bonds_lanes<1>(ref, dt);
  return out;
}

double bond_energy(const BondParams& p, const Vec3& xi, const Vec3& xj, const BondState& s) {
  const double stretch = (xj - xi).norm() - p.rest_length;
  return 0.5 * p.kn * stretch * stretch + 0.5 * s.shear_force.squaredNorm() / p.kt +
         0.5 * s.twist_moment * s.twist_moment / p.ktwist +
         0.5 * s.bend_moment.squaredNorm() / p.kbend;
}

}  // namespace fiberdem
