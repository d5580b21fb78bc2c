// Objectivity of the incremental bond loads (model-notes: "Incremental
// quantities must be carried into the current bond frame every step"): a
// whole fiber moved rigidly, fast and for many steps, by PRESCRIBED
// kinematics (x = c + R(t) (X - c), v = w x (x - c), every node spinning at
// w) must keep zero loads at zero, and a pre-loaded state must turn with the
// body: same magnitudes, same body-frame components.
//
// A free-flying spinning fiber integrated dynamically has a real centripetal
// bond tension, so these tests call update_bond directly instead.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fiberdem/model/bond.hpp"
#include "test_fiber.hpp"

namespace fiberdem {
namespace {

constexpr double kE = 6.35e6, kNu = 0.3, kR = 1.2e-3;
constexpr int kNodes = 11;
constexpr double kLb = (0.06 - 2 * kR) / (kNodes - 1);
constexpr double kDt = 6e-6;
constexpr int kSteps = 100000;
// The third-order frame truncation bound plus 5 % for the O(phi^5) terms and
// round-off (the earlier phi cos(b) spin reached the bound itself).
constexpr double kTruncationMargin = 1.05;
// 500 rad/s about a generic axis: 3e-3 rad per step, 300 rad (48 turns) in
// total, with a spin component along every bond axis.
const Vec3 kOmega = 500.0 * Vec3(1.0, 2.0, 3.0).normalized();
const Vec3 kCentre(0.01, -0.02, 0.005);

struct Body {
  std::vector<Vec3> x0;  // body (t = 0) positions
};

// Straight fiber along x, or bent on an arc of radius rho in the xy plane.
Body make_body(double rho) {
  Body b;
  for (int i = 0; i < kNodes; ++i) {
    if (rho <= 0.0) {
      b.x0.emplace_back(kR + kLb * i, 0.0, 0.0);
    } else {
      const double phi = kLb * i / rho;  // arc length ~ chord for rho >> l_b
      b.x0.emplace_back(rho * std::sin(phi), rho * (1.0 - std::cos(phi)), 0.0);
    }
  }
  return b;
}

Eigen::Matrix3d rotation_at(double t) {
  return Eigen::AngleAxisd(kOmega.norm() * t, kOmega.normalized()).toRotationMatrix();
}

// The kinematics the integrator gives a bond (velocity Verlet: the drift
// x' = x + dt v with the half-step velocity): positions at the end of the
// step, velocities the chords (x(t) - x(t - dt)) / dt of the rigid motion,
// every node spinning at omega. (Until issue 16 these tests used
// v = omega x (x - c) at the end positions, which no integrator step
// produces; the bond was made exact for that and was then not objective,
// to O(dt), for the integrator's own chords.)
BondKinematics kinematics(const Body& b, int i, const Eigen::Matrix3d& rot,
                          const Eigen::Matrix3d& rot_prev, const Vec3& omega = kOmega) {
  BondKinematics k;
  const Vec3 ri = b.x0[static_cast<std::size_t>(i)] - kCentre;
  const Vec3 rj = b.x0[static_cast<std::size_t>(i + 1)] - kCentre;
  k.xi = kCentre + rot * ri;
  k.xj = kCentre + rot * rj;
  k.vi = (rot * ri - rot_prev * ri) / kDt;
  k.vj = (rot * rj - rot_prev * rj) / kDt;
  k.wi = k.wj = omega;
  return k;
}

BondParams params() { return make_bond_params(kE, kNu, kR, kLb, 0.0, 1e-5, 1e-10); }

TEST(BondObjectivity, RigidSpinOfUnloadedFiberKeepsLoadsAtRoundOff) {
  const BondParams p = params();
  const Body body = make_body(0.0);
  std::vector<BondState> s(kNodes - 1);
  for (int i = 0; i + 1 < kNodes; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    s[iu] = BondState{Vec3::Zero(), 0.0, Vec3::Zero(), (body.x0[iu + 1] - body.x0[iu]).normalized()};
  }
  // Any spurious increment is K_t dt |v_rel| with v_rel at round-off
  // (eps |w| |x - c| ~ 3e-15 m/s, 4e-17 N per step); summed over 1e5 steps,
  // even linearly, that is 4e-12 N, 4e-10 of the loads of a 1e-3 strain
  // (measured: 2e-13 N, 2e-11). A bond that misses the rotation part of the
  // relative velocity would instead see K_t dt |w| l_b per step (1e-2 N).
  const double f_ref = p.kt * kLb * 1e-3;
  // Moments: bending of a 1e-3 rad bend, or the lever (l_b/2) x F of the
  // shear force, whichever is larger (the lever one: 3.2e-5 N m).
  const double m_ref = std::max(p.kbend * 1e-3, 0.5 * kLb * f_ref);
  constexpr double kRoundOffBudget = 1e-9;
  double fmax = 0.0, mmax = 0.0;
  for (int n = 1; n <= kSteps; ++n) {
    const Eigen::Matrix3d rot = rotation_at(n * kDt), rot_prev = rotation_at((n - 1) * kDt);
    for (int i = 0; i + 1 < kNodes; ++i) {
      const BondLoad l =
          update_bond(p, kinematics(body, i, rot, rot_prev), s[static_cast<std::size_t>(i)], kDt);
      fmax = std::max(fmax, l.force_j.norm());
      mmax = std::max({mmax, l.moment_i.norm(), l.moment_j.norm()});
    }
  }
  EXPECT_LT(fmax, kRoundOffBudget * f_ref) << "largest bond force " << fmax << " N";
  EXPECT_LT(mmax, kRoundOffBudget * m_ref) << "largest bond moment " << mmax << " N m";
  RecordProperty("fmax_over_fref", test::fmt(fmax / f_ref));
  RecordProperty("mmax_over_mref", test::fmt(mmax / m_ref));
}

struct Drift {
  double shear = 0.0, bend = 0.0, twist = 0.0, magnitude = 0.0, loads = 0.0;
};

// Spin a pre-loaded bent fiber rigidly at `omega` for kSteps and return the
// worst relative change of the stored and returned loads in the body frame.
Drift spin_preloaded(const Vec3& omega) {
  const BondParams p = params();
  const double rho = 0.05;  // bent on a 50 mm radius arc in the xy plane
  const Body body = make_body(rho);
  std::vector<BondState> s(kNodes - 1);
  std::vector<BondLoad> body_load(kNodes - 1);
  for (int i = 0; i + 1 < kNodes; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const Vec3 d = body.x0[iu + 1] - body.x0[iu];
    const Vec3 n = d.normalized();
    const Vec3 in_plane = Vec3::UnitZ().cross(n);
    // Bending moment of the arc's curvature (Eq. 6 with the angle l_b/rho
    // between node frames), plus a shear force and a twist of a loaded state.
    s[iu] = BondState{1e-3 * (1.0 + 0.1 * i) * in_plane, 2e-6 * (i - 5),
                      -p.kbend * (kLb / rho) * Vec3::UnitZ(), n};
    // Loads of that state in the body frame (rigid motion: no increments,
    // no damping): axial from the chord, stored shear, lever at the midpoint.
    const Vec3 f = -p.kn * (d.norm() - kLb) * n + s[iu].shear_force;
    const Vec3 m = s[iu].twist_moment * n + s[iu].bend_moment;
    const Vec3 lever = (-0.5 * d).cross(f);
    body_load[iu] = BondLoad{f, lever - m, lever + m};
  }
  const std::vector<BondState> body_state = s;
  Drift w;
  for (int n = 1; n <= kSteps; ++n) {
    const Eigen::Matrix3d rot =
        Eigen::AngleAxisd(omega.norm() * n * kDt, omega.normalized()).toRotationMatrix();
    const Eigen::Matrix3d rot_prev =
        Eigen::AngleAxisd(omega.norm() * (n - 1) * kDt, omega.normalized()).toRotationMatrix();
    for (int i = 0; i + 1 < kNodes; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      const BondLoad l = update_bond(p, kinematics(body, i, rot, rot_prev, omega), s[iu], kDt);
      if (n % 1000 != 0 && n != kSteps) continue;
      const BondState& b0 = body_state[iu];
      const auto rel = [](const Vec3& a, const Vec3& b) { return (a - b).norm() / b.norm(); };
      w.shear = std::max(w.shear, rel(rot.transpose() * s[iu].shear_force, b0.shear_force));
      w.bend = std::max(w.bend, rel(rot.transpose() * s[iu].bend_moment, b0.bend_moment));
      w.magnitude = std::max(
          {w.magnitude, std::abs(s[iu].bend_moment.norm() / b0.bend_moment.norm() - 1.0),
           std::abs(s[iu].shear_force.norm() / b0.shear_force.norm() - 1.0)});
      w.twist = std::max(w.twist, std::abs(s[iu].twist_moment - b0.twist_moment) /
                                      std::max(std::abs(b0.twist_moment), 1e-6));
      const BondLoad& l0 = body_load[iu];
      w.loads = std::max({w.loads, rel(rot.transpose() * l.force_j, l0.force_j),
                          rel(rot.transpose() * l.moment_j, l0.moment_j),
                          rel(rot.transpose() * l.moment_i, l0.moment_i)});
    }
  }
  return w;
}

// Per step the carried vectors pick up round-off ~1e-16 relative; over 1e5
// steps that stays far below 1e-9.
constexpr double kRelBudget = 1e-9;

TEST(BondObjectivity, PreloadedBentFiberTurnsWithTheBodyAboutItsPlaneNormal) {
  // Spin about the arc's normal: the spin component along every bond axis is
  // zero, the frame update is then a pure minimal rotation (exact).
  const Drift d = spin_preloaded(500.0 * Vec3::UnitZ());
  EXPECT_LT(d.magnitude, kRelBudget) << "stored magnitudes changed";
  EXPECT_LT(d.bend, kRelBudget) << "bend moment body-frame components drifted";
  EXPECT_LT(d.shear, kRelBudget) << "shear force body-frame components drifted";
  EXPECT_LT(d.twist, kRelBudget) << "twist moment changed";
  EXPECT_LT(d.loads, kRelBudget) << "returned loads do not turn with the body";
}

// Third-order bound of the frame update for a generic spin axis. For a step
// rotation by phi = |w| dt about w, the exact spin about the new bond axis n
// (swing-twist decomposition) is psi = 2 atan(tan(phi/2) cos b), cos b =
// w.n/|w| (the same before and after the step); update_bond uses
// phi cos b, which differs by phi^3 cos b (1 - cos^2 b) / 12 + O(phi^5).
// Over N steps the stored vectors turn about n by at most
// N phi^3 max[c (1 - c^2)] / 12 with max = 2 / (3 sqrt 3).
double frame_truncation_bound(double omega) {
  const double phi = omega * kDt;
  return kSteps * std::pow(phi, 3) * (2.0 / (3.0 * std::sqrt(3.0))) / 12.0;
}

TEST(BondObjectivity, PreloadedBentFiberTurnsWithTheBodyAboutAGenericAxis) {
  const Vec3 axis = Vec3(1.0, 2.0, 3.0).normalized();
  const Drift d = spin_preloaded(500.0 * axis);
  // Magnitudes and twist are kept exactly whatever the axis.
  EXPECT_LT(d.magnitude, kRelBudget) << "stored magnitudes changed";
  EXPECT_LT(d.twist, kRelBudget) << "twist moment changed";
  // Body-frame components: within the third-order truncation bound (5 %
  // margin for the O(phi^5) terms and round-off); 8.7e-5 at 500 rad/s.
  const double bound = kTruncationMargin * frame_truncation_bound(500.0);
  EXPECT_LT(d.bend, bound);
  EXPECT_LT(d.shear, bound);
  // With the exact swing-twist spin (update_bond) the drift is round-off at
  // any rate; the bound above is what the earlier phi cos(b) spin reached.
  const Drift h = spin_preloaded(250.0 * axis);
  EXPECT_LT(h.bend, kTruncationMargin * frame_truncation_bound(250.0));
  RecordProperty("drift_500", test::fmt(d.bend));
  RecordProperty("drift_250", test::fmt(h.bend));
}

// The frame update could be exact for a rigid spin: with the half-step mean
// angular velocity w, use psi = 2 atan(tan(|w| dt / 2) w.n / |w|) in
// update_bond instead of (w.n) dt. Enable when that change lands.
TEST(BondObjectivity, PreloadedBentFiberGenericAxisSpinIsExact) {
  const Drift d = spin_preloaded(500.0 * Vec3(1.0, 2.0, 3.0).normalized());
  EXPECT_LT(d.bend, kRelBudget);
  EXPECT_LT(d.shear, kRelBudget);
  EXPECT_LT(d.loads, kRelBudget);
}

}  // namespace
}  // namespace fiberdem
