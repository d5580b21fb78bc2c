// One bond between two nodes (paper Eqs. 3-10): stiffnesses, the loads of
// update_bond for small imposed relative motions against K * displacement,
// and the moment balance of the loads.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "fiberdem/model/bond.hpp"

namespace fiberdem {
namespace {

constexpr double kPi = std::numbers::pi;
// Paper fiber (Table 1) and its bond length for N_n = 11, L = 60 mm tip to tip.
constexpr double kE = 6.35e6, kNu = 0.3, kR = 1.2e-3, kL = (0.06 - 2 * 1.2e-3) / 10.0;
constexpr double kDt = 6e-6;
// Exact algebra (no subtraction of near-equal numbers): a few ulps.
constexpr double kRoundOff = 1e-12;
// K_n = E pi r^2 / l_b = 4987 N/m is a hand value rounded to 1 N/m: 0.5 N/m.
constexpr double kHandValueRounding = 0.5;
// rotate_minimal vs Eigen's quaternion: (1 + cos phi) down to 0.1 amplifies
// round-off by ~10: 1e-13 of |v|.
constexpr double kRotationRoundOff = 1e-13;
// The stretch (l + 2e-6) - l loses ~eps l / 2e-6 ~ 1e-12 relative; the
// energy's four terms add a little: 1e-8.
constexpr double kStretchCancellation = 1e-8;

// Independent closed forms of Eqs. 3-6 (Section 2 definitions of A, G, I, I_p).
struct Closed {
  double area = kPi * kR * kR;
  double shear_mod = kE / (2.0 * (1.0 + kNu));
  double i_area = kPi * std::pow(kR, 4) / 4.0;
  double i_polar = kPi * std::pow(kR, 4) / 2.0;
  double kn = kE * area / kL;
  double kt = shear_mod * area / kL;
  double ktwist = shear_mod * i_polar / kL;
  double kbend = kE * i_area / kL;
};

BondParams undamped() { return make_bond_params(kE, kNu, kR, kL, 0.0, 1e-5, 1e-10); }

BondState fresh_state(const Vec3& axis) {
  BondState s{};
  s.shear_force.setZero();
  s.twist_moment = 0.0;
  s.bend_moment.setZero();
  s.axis = axis.normalized();
  return s;
}

// Nodes i at the origin, j at l e_x, both at rest.
BondKinematics straight() {
  BondKinematics k;
  k.xi = Vec3::Zero();
  k.xj = Vec3(kL, 0, 0);
  k.vi = k.vj = k.wi = k.wj = Vec3::Zero();
  return k;
}

// Drive the bond for `steps` steps with the kinematics' velocities,
// moving the positions with them (explicit drift), and return the last load.
BondLoad drive(const BondParams& p, BondKinematics k, BondState& s, int steps) {
  BondLoad load{};
  for (int n = 0; n < steps; ++n) {
    k.xi += kDt * k.vi;
    k.xj += kDt * k.vj;
    load = update_bond(p, k, s, kDt);
  }
  return load;
}

TEST(BondParams, StiffnessesFollowEqs3To6) {
  const Closed c;
  const BondParams p = undamped();
  EXPECT_NEAR(p.kn, c.kn, kRoundOff * c.kn);
  EXPECT_NEAR(p.kt, c.kt, kRoundOff * c.kt);
  EXPECT_NEAR(p.ktwist, c.ktwist, kRoundOff * c.ktwist);
  EXPECT_NEAR(p.kbend, c.kbend, kRoundOff * c.kbend);
  EXPECT_DOUBLE_EQ(p.rest_length, kL);
  // Paper fiber, l_b = 5.76 mm: K_n = E pi r^2 / l_b = 4987 N/m (hand value).
  EXPECT_NEAR(p.kn, 4987.0, kHandValueRounding);
}

TEST(BondParams, DampingCoefficientsFollowEqs7To10) {
  const Closed c;
  const double beta = 0.0335, m = 2.0e-5, j = 3.0e-11;
  const BondParams p = make_bond_params(kE, kNu, kR, kL, beta, m, j);
  EXPECT_NEAR(p.cn, beta * std::sqrt(2.0 * m * c.kn), kRoundOff * p.cn);
  EXPECT_NEAR(p.ct, beta * std::sqrt(2.0 * m * c.kt), kRoundOff * p.ct);
  EXPECT_NEAR(p.ctwist, beta * std::sqrt(2.0 * j * c.ktwist), kRoundOff * p.ctwist);
  EXPECT_NEAR(p.cbend, beta * std::sqrt(2.0 * j * c.kbend), kRoundOff * p.cbend);
}

TEST(UpdateBond, AxialForceIsKnTimesTotalStretch) {
  const BondParams p = undamped();
  // Stretch by 1e-6 l over 10 steps, then compress back to -1e-6 l.
  const double delta = 1e-6 * kL;
  BondKinematics k = straight();
  BondState s = fresh_state(Vec3::UnitX());
  k.vj = Vec3(delta / (10 * kDt), 0, 0);
  BondLoad load = drive(p, k, s, 10);
  // len - l_b loses ~eps * l / delta = 2e-10 relative to cancellation.
  constexpr double kCancellation = 1e-8;
  EXPECT_NEAR(load.force_j.x(), -p.kn * delta, kCancellation * p.kn * delta);
  EXPECT_NEAR(load.force_j.tail<2>().norm(), 0.0, kRoundOff * p.kn * delta);
  EXPECT_LT(load.moment_i.norm() + load.moment_j.norm(), kRoundOff * p.kn * delta * kL);

  BondKinematics k2 = k;
  k2.xj = Vec3(kL + delta, 0, 0);
  k2.vj = Vec3(-2.0 * delta / (10 * kDt), 0, 0);
  load = drive(p, k2, s, 10);
  EXPECT_NEAR(load.force_j.x(), p.kn * delta, kCancellation * p.kn * delta);
}

TEST(UpdateBond, ShearFromTranslationIsKtTimesDisplacement) {
  const BondParams p = undamped();
  const double u = 1e-6 * kL;  // small strain: errors O(u / l) = 1e-6
  BondKinematics k = straight();
  BondState s = fresh_state(Vec3::UnitX());
  k.vj = Vec3(0, u / (10 * kDt), 0);
  const BondLoad load = drive(p, k, s, 10);
  // Small-strain limit: the axis turns by u/l and the axial stretch is
  // u^2 / (2 l), both O(u / l) relative to K_t u (K_n / K_t = 2.6).
  constexpr double kSmallStrain = 1e-5;
  const double f = p.kt * u;
  EXPECT_NEAR(load.force_j.y(), -f, kSmallStrain * f);
  EXPECT_NEAR(load.force_j.x(), 0.0, kSmallStrain * f);
  EXPECT_NEAR(load.force_j.z(), 0.0, kRoundOff * f);
  // The shear force acts at the bond midpoint: lever moment (l/2) K_t u about
  // +z on both nodes (it balances the couple -F x l of the node forces).
  EXPECT_NEAR(load.moment_i.z(), 0.5 * kL * f, kSmallStrain * 0.5 * kL * f);
  EXPECT_NEAR(load.moment_j.z(), 0.5 * kL * f, kSmallStrain * 0.5 * kL * f);
  EXPECT_NEAR(load.moment_j.head<2>().norm(), 0.0, kSmallStrain * kL * f);
}

TEST(UpdateBond, ShearFromEqualNodeRotations) {
  // Both nodes turn by theta about z, centres fixed: the bond point of i
  // (at +l/2) moves by +theta l/2 e_y, that of j (at -l/2) by -theta l/2 e_y,
  // so Delta_t = -theta l e_y and F_j = +K_t theta l e_y (Eq. 4), with the
  // lever moment (-l/2 e_x) x F_j = -K_t theta l^2/2 e_z on each node.
  const BondParams p = undamped();
  const double theta = 1e-6;
  const int steps = 8;
  BondKinematics k = straight();
  k.wi = k.wj = Vec3(0, 0, theta / (steps * kDt));
  BondState s = fresh_state(Vec3::UnitX());
  const BondLoad load = drive(p, k, s, steps);
  const double f = p.kt * theta * kL;
  EXPECT_NEAR(load.force_j.y(), f, kRoundOff * f);
  EXPECT_NEAR(load.force_j.x(), 0.0, kRoundOff * f);
  EXPECT_NEAR(load.moment_i.z(), -0.5 * kL * f, kRoundOff * kL * f);
  EXPECT_NEAR(load.moment_j.z(), -0.5 * kL * f, kRoundOff * kL * f);
  EXPECT_NEAR(s.bend_moment.norm(), 0.0, kRoundOff * p.kbend * theta);
}

TEST(UpdateBond, TwistIsIncrementalKtwistTimesAngle) {
  const BondParams p = undamped();
  const double theta = 2e-6;
  const int steps = 5;
  BondKinematics k = straight();
  const double rate = theta / (steps * kDt);
  k.wi = Vec3(-0.5 * rate, 0, 0);
  k.wj = Vec3(0.5 * rate, 0, 0);
  BondState s = fresh_state(Vec3::UnitX());
  const BondLoad load = drive(p, k, s, steps);
  const double m = p.ktwist * theta;  // Eq. 5 summed over the steps
  EXPECT_NEAR(load.moment_j.x(), -m, kRoundOff * m);
  EXPECT_NEAR(load.moment_i.x(), m, kRoundOff * m);
  EXPECT_NEAR(load.moment_j.tail<2>().norm(), 0.0, kRoundOff * m);
  EXPECT_NEAR(load.force_j.norm(), 0.0, kRoundOff * p.kt * kL * theta);
  EXPECT_NEAR(s.twist_moment, -m, kRoundOff * m);
}

TEST(UpdateBond, BendIsIncrementalKbendTimesAngle) {
  const BondParams p = undamped();
  const double theta = 3e-6;
  const int steps = 7;
  BondKinematics k = straight();
  const double rate = theta / (steps * kDt);
  // Antisymmetric rotation: w_i + w_j = 0, so no shear (pure bending).
  k.wi = Vec3(0, 0, -0.5 * rate);
  k.wj = Vec3(0, 0, 0.5 * rate);
  BondState s = fresh_state(Vec3::UnitX());
  const BondLoad load = drive(p, k, s, steps);
  const double m = p.kbend * theta;  // Eq. 6 summed over the steps
  EXPECT_NEAR(load.moment_j.z(), -m, kRoundOff * m);
  EXPECT_NEAR(load.moment_i.z(), m, kRoundOff * m);
  EXPECT_NEAR(load.moment_j.head<2>().norm(), 0.0, kRoundOff * m);
  EXPECT_NEAR(load.force_j.norm(), 0.0, kRoundOff * m / kL);
}

TEST(UpdateBond, DampingOpposesRelativeVelocity) {
  // One call from rest: loads = -(K dt + c) * rate for the incremental parts
  // (Eqs. 4-10) and -c_n v_n for the axial part.
  const BondParams p = make_bond_params(kE, kNu, kR, kL, 0.05, 2e-5, 5e-11);
  BondKinematics k = straight();
  k.vj = Vec3(0.01, 0.02, 0.0);
  k.wi = Vec3(-0.5, 0.0, -1.0);
  k.wj = Vec3(0.5, 0.0, 1.0);  // w_i + w_j = 0: no shear from rotation
  BondState s = fresh_state(Vec3::UnitX());
  const BondLoad load = update_bond(p, k, s, kDt);
  const double stretch = kL - kL;  // positions not moved by update_bond itself
  EXPECT_NEAR(load.force_j.x(), -p.kn * stretch - p.cn * 0.01, kRoundOff * p.cn);
  EXPECT_NEAR(load.force_j.y(), -(p.kt * kDt + p.ct) * 0.02, kRoundOff * p.ct);
  const double mt = -(p.ktwist * kDt + p.ctwist) * 1.0;
  const double mb = -(p.kbend * kDt + p.cbend) * 2.0;
  const Vec3 lever = Vec3(-0.5 * kL, 0, 0).cross(load.force_j);
  EXPECT_NEAR((load.moment_j - lever).x(), mt, kRoundOff * std::abs(mt));
  EXPECT_NEAR((load.moment_j - lever).z(), mb, kRoundOff * std::abs(mb));
  EXPECT_NEAR((load.moment_i - lever).x(), -mt, kRoundOff * std::abs(mt));
  EXPECT_NEAR((load.moment_i - lever).z(), -mb, kRoundOff * std::abs(mb));
}

TEST(UpdateBond, LoadsBalanceForceAndTorqueAboutAnyPoint) {
  // Random bond geometry, velocities and stored state: the node forces sum
  // to zero and the total torque (moments + r x F) about any point vanishes,
  // so a free fiber conserves linear and angular momentum.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rvec = [&](double s) { return Vec3(s * u(rng), s * u(rng), s * u(rng)); };
  const BondParams p = make_bond_params(kE, kNu, kR, kL, 0.03, 2e-5, 5e-11);
  for (int trial = 0; trial < 200; ++trial) {
    BondKinematics k;
    k.xi = rvec(0.05);
    const Vec3 axis = rvec(1.0).normalized();
    k.xj = k.xi + kL * (1.0 + 0.01 * u(rng)) * axis;
    k.vi = rvec(0.1);
    k.vj = rvec(0.1);
    k.wi = rvec(10.0);
    k.wj = rvec(10.0);
    BondState s = fresh_state((axis + rvec(0.01)).normalized());
    const Vec3 sf = rvec(1e-3);
    s.shear_force = sf - sf.dot(s.axis) * s.axis;
    const Vec3 bm = rvec(1e-6);
    s.bend_moment = bm - bm.dot(s.axis) * s.axis;
    s.twist_moment = 1e-6 * u(rng);
    const BondLoad l = update_bond(p, k, s, kDt);
    const Vec3 point = rvec(1.0);
    const Vec3 torque = (k.xi - point).cross(-l.force_j) + (k.xj - point).cross(l.force_j) +
                        l.moment_i + l.moment_j;
    // Scale: |F| times the lever arm |x - point| ~ 1 m, plus the moments.
    const double scale = l.force_j.norm() * 2.0 + l.moment_i.norm() + l.moment_j.norm();
    EXPECT_LT(torque.norm(), kRoundOff * scale) << "trial " << trial;
    // Stored vectors stay perpendicular to the new axis.
    const Vec3 n = (k.xj - k.xi).normalized();
    EXPECT_LT(std::abs(s.shear_force.dot(n)), kRoundOff * s.shear_force.norm());
    EXPECT_LT(std::abs(s.bend_moment.dot(n)), kRoundOff * s.bend_moment.norm());
  }
}

TEST(RotateMinimal, MatchesEigenTwoVectorRotation) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 a = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Vec3 b = Vec3(u(rng), u(rng), u(rng)).normalized();
    if (a.dot(b) < -0.9) continue;  // documented: not for near-flips
    Vec3 v(u(rng), u(rng), u(rng));
    v -= v.dot(a) * a;
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(a, b);
    const Vec3 ref = q * v;
    const Vec3 got = rotate_minimal(a, b, v);
    // (1 + cos phi) down to 0.1 amplifies round-off by ~10.
    EXPECT_LT((got - ref).norm(), kRotationRoundOff * v.norm()) << "trial " << trial;
  }
}

TEST(BondEnergy, SumsTheFourQuadraticForms) {
  const BondParams p = undamped();
  BondState s = fresh_state(Vec3::UnitX());
  s.shear_force = Vec3(0, 1e-3, -2e-3);
  s.twist_moment = 4e-7;
  s.bend_moment = Vec3(0, -3e-7, 1e-7);
  const double stretch = 2e-6;
  const double e = bond_energy(p, Vec3::Zero(), Vec3(kL + stretch, 0, 0), s);
  const double ref = 0.5 * p.kn * stretch * stretch + 0.5 * 5e-6 / p.kt +
                     0.5 * 16e-14 / p.ktwist + 0.5 * 10e-14 / p.kbend;
  // The stretch (l + 2e-6) - l loses ~eps l / 2e-6 relative.
  EXPECT_NEAR(e, ref, kStretchCancellation * ref);
}

}  // namespace
}  // namespace fiberdem
