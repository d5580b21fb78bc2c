// A block (one zero-length element = a sphere without rotation) on an
// inclined flat wall, integrated with the contact kernel alone: the paper's
// central friction claim at kernel level. Mindlin holds the block when
// tan(tilt) < mu (static friction); Coulomb cannot (zero force at zero
// velocity); above tan(tilt) = mu both slide with the closed-form
// acceleration g (sin a - mu cos a).
#include <cmath>

#include <gtest/gtest.h>

#include "contact/kernel.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;
constexpr double r = 1.2e-3;
constexpr double mass = 1e-5;  // kg
constexpr double g = 9.81;
constexpr double dt = 1e-6;    // ~1000 steps per normal contact period (1.1 ms)
// Mindlin hold: the static elastic shift m g sin(a) / K_t ~ 2e-7 m (K_t ~ 190
// N/m) bounded by 5e-7 m; it does not grow between 0.1 and 0.2 s (1e-9 m) and
// the block is at rest (1e-6 m/s).
constexpr double kStaticShiftBound = 5e-7;
constexpr double kShiftGrowth = 1e-9;
constexpr double kRestSpeed = 1e-6;
// Coulomb creep: ~g sin(a) dt / 2 per unit time; demand half of that, and
// 1.5x the displacement for twice the time (steady creep gives 2x).
constexpr double kMinCreepFraction = 0.25;
constexpr double kMinCreepGrowth = 1.5;
// Sliding acceleration: 1 % covers the residual normal oscillation and the
// O(dt) integrator error.
constexpr double kSlideAcceleration = 0.01;

struct SlideRun {
  double slope_displacement;  // along the downhill direction [m]
  double v_mid, v_end;        // downhill velocity at t/2 and t [m/s]
};

SlideRun slide(double tilt, double mu, TangentialModel model, double duration) {
  const Plane w{{0, 0, 0}, {-std::sin(tilt), 0, std::cos(tilt)}};
  const Vector3d downhill(-std::cos(tilt), 0, -std::sin(tilt));
  const Vector3d gravity(0, 0, -g);
  PairParams p;
  p.tangential = model;
  p.e_star = wall_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
  p.g_star = shear_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
  p.mu = mu;
  p.beta_c = 0.3;
  // Start at the static normal overlap (Eq. 23 inverted), at rest.
  const double fn = mass * g * std::cos(tilt);
  const double delta0 = std::pow(fn / (4.0 * std::sqrt(r) / 3.0 * p.e_star), 2.0 / 3.0);
  const Vector3d x0 = w.normal * (r - delta0);
  Vector3d x = x0;
  Vector3d v = Vector3d::Zero();
  ContactHistory h;
  const long steps = std::lround(duration / dt);
  SlideRun out{};
  for (long i = 1; i <= steps; ++i) {
    Vector3d f = mass * gravity;
    if (const auto c = plane_contact(Segment{x, x}, r, w)) {
      f += evaluate_contact(*c, p, r, mass, v, dt, h).force_on_a;
    } else {
      h = ContactHistory{};
    }
    v += f / mass * dt;  // semi-implicit Euler
    x += v * dt;
    if (i == steps / 2) out.v_mid = v.dot(downhill);
  }
  out.v_end = v.dot(downhill);
  out.slope_displacement = (x - x0).dot(downhill);
  return out;
}

TEST(Incline, MindlinHoldsBelowFrictionAngleCoulombCreeps) {
  const double tilt = std::atan(0.4);  // tan = 0.4 < mu = 0.6
  const SlideRun m1 = slide(tilt, 0.6, TangentialModel::mindlin, 0.1);
  const SlideRun m2 = slide(tilt, 0.6, TangentialModel::mindlin, 0.2);
  const SlideRun c1 = slide(tilt, 0.6, TangentialModel::coulomb, 0.1);
  const SlideRun c2 = slide(tilt, 0.6, TangentialModel::coulomb, 0.2);
  // Mindlin: a static elastic shift m g sin(a) / K_t (K_t = 8 G* a ~ 190 N/m:
  // ~2e-7 m) that does not grow: the block is held.
  EXPECT_LT(std::abs(m1.slope_displacement), kStaticShiftBound);
  EXPECT_NEAR(m2.slope_displacement, m1.slope_displacement, kShiftGrowth);
  EXPECT_LT(std::abs(m2.v_end), kRestSpeed);
  // Coulomb: zero force whenever v_t = 0, so gravity wins every such step and
  // the block creeps downhill at a steady rate (~g sin(a) dt / 2).
  EXPECT_GT(c1.slope_displacement, 0.0);
  const double creep_rate = (c2.slope_displacement - c1.slope_displacement) / 0.1;
  EXPECT_GT(creep_rate, kMinCreepFraction * g * std::sin(tilt) * dt);
  EXPECT_GT(c2.slope_displacement, kMinCreepGrowth * c1.slope_displacement);
}

TEST(Incline, AboveFrictionAngleBothSlideWithClosedFormAcceleration) {
  const double mu = 0.6;
  const double tilt = std::atan(0.8);
  const double a = g * (std::sin(tilt) - mu * std::cos(tilt));  // 1.53 m/s^2
  for (TangentialModel model : {TangentialModel::mindlin, TangentialModel::coulomb}) {
    const SlideRun run = slide(tilt, mu, model, 0.1);
    // Acceleration from the velocity gain over the second half (transients of
    // the ~1 ms contact period have decayed): 1 % covers the residual
    // normal oscillation and the O(dt) integrator error.
    const double a_num = (run.v_end - run.v_mid) / 0.05;
    EXPECT_NEAR(a_num, a, kSlideAcceleration * a)
        << (model == TangentialModel::mindlin ? "mindlin" : "coulomb");
  }
}

}  // namespace
}  // namespace fiberdem::contact
