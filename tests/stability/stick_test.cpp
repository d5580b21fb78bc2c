// Mindlin stick on a slope with undamped bonds (issue 16, item 2): a 5-node
// fiber loaded at 0.65 and 0.9 of the friction angle holds for 3 s, and the
// closed undamped system never gains energy. The fast set (two cases, a few
// seconds) runs here; the whole matrix (beta_c in {0, 0.016, 0.3} x mu in
// {0.3, 0.5, 1.4} x {0.65, 0.9}) is test_stick_slow (label `slow`), where
// two cases hold from a damped ramp only (docs/stability.md, issue 16).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "stick_scenes.hpp"

namespace fiberdem::stab {
namespace {

// Held: the centre of mass moves less than 1 um over 3 s (issue 16). The
// elastic shift of the Mindlin springs under the load happens during the
// ramp; what remains is their oscillation, ~0.3 um with beta_c = 0.
constexpr double creep_limit = 1e-6;
constexpr double hold_time = 3.0;
// Energy: velocity Verlet conserves a shadow energy; the computed energy of
// a mode of frequency w oscillates about it by a fraction (w dt)^2 / 4 /
// (1 - (w dt)^2 / 4) of the mode's energy, <= 1/3 at w dt <= 1 (dt = dt_c / 2,
// dt_c = 2 / w_max). The mode energy is at most the largest kinetic energy
// seen, so a rise above kinetic_max / 3 is a gain no time step error explains.
// Plus round-off: |E| ~ 1e-5 J (load potential), eps |E| ~ 2e-21 J per
// evaluation; 1e-18 J leaves 500 x.
constexpr double verlet_fraction = 1.0 / 3.0;
constexpr double roundoff_energy = 1e-18;
// The first slip time scales as T^(1/5) and is converged in dt: within 5 %
// (measured +0.8 %, -0.9 %; dt / 2 +2.6 %; docs/verification.md).
constexpr double kSlipTimeScaling = 0.05;
// The rigid block's acceleration to 1 %: the residual normal oscillation and
// O(dt) (measured 0.6060 vs 0.6060 m/s^2).
constexpr double kBlockAcceleration = 0.01;

void expect_holds(double mu, double fraction, double beta_c) {
  const StickRun r = stick_run(mu, fraction, beta_c, hold_time);
  const std::string what =
      "mu=" + fmt(mu) + " tilt=" + fmt(fraction) + " atan(mu) beta_c=" + fmt(beta_c);
  EXPECT_EQ(r.status, RunStatus::success) << what;
  EXPECT_LT(r.creep, creep_limit) << what;
  EXPECT_EQ(r.min_contacts, 4) << what << ": a contact opened";
  EXPECT_LE(r.energy_rise, verlet_fraction * r.max_kinetic + roundoff_energy) << what;
  std::printf("%s: creep %.3g m, energy rise %.3g J (max kinetic %.3g J), min contacts %d\n",
              what.c_str(), r.creep, r.energy_rise, r.max_kinetic, r.min_contacts);
}

TEST(MindlinStick, UndampedFiberHoldsAtSixtyFivePercentOfTheFrictionAngle) {
  // Before issue 16 (K_t-ratio scaling on unloading) this slid 0.64 m in 3 s.
  // (At 0.9 atan(mu) it still slides: test_stick_slow, docs/stability.md.)
  expect_holds(0.5, 0.65, 0.0);
}

TEST(MindlinStick, LightlyDampedFiberHoldsOnTheIssueSlope) {
  // Issue 16: 18 deg at mu 0.5 (tan / mu = 0.65), beta_c 0.016, crept 29 um in 1.5 s.
  expect_holds(0.5, (18.0 * std::numbers::pi / 180.0) / std::atan(0.5), 0.016);
}

TEST(MindlinStick, DampedFiberAtNinetyPercentOfTheFrictionAngleDoesNotFlutter) {
  // Issue 16: beta_c 0.3, mu 0.5, 0.9 atan(mu), every element on a full
  // line contact. With the friction at the moving centroid of the normal
  // force the kinetic energy grew e-fold every ~70 ms from the end of the
  // ramp (3.6e-15 J at 0.15-0.2 s, 6.8e-13 J at 0.45-0.5 s, the same at dt/2
  // and dt/4), the fiber later crept uphill and the energy rose by 1e-9 J.
  // Reference: contact and bond damping are passive, so after the ramp the
  // vibration of a sticking fiber can only decay: the largest kinetic energy
  // of the last 0.1 s of a 0.5 s hold must not exceed that of the first.
  const StickRun early = stick_run(0.5, 0.9, 0.3, 0.1);
  const StickRun whole = stick_run(0.5, 0.9, 0.3, 0.5);
  const double late = whole.late_kinetic;
  EXPECT_EQ(whole.status, RunStatus::success);
  EXPECT_LE(late, early.max_kinetic);
  EXPECT_LT(whole.creep, creep_limit);
  std::printf("beta_c 0.3 mu 0.5 0.9 atan(mu): max KE first 0.1 s %.3g J, last 0.1 s %.3g J\n",
              early.max_kinetic, late);
}

TEST(MindlinStickStart, UndampedRampFirstSlipsAtATimeThatScalesAsTheRampToTheOneFifth) {
  // Why mu 1.4 at 0.9 atan(mu) is not a stick from an undamped ramp
  // (test_stick_slow; docs/stability.md, issue 16, "The start"). Reference,
  // independent of the code: one mass m on a spring whose stiffness grows as
  // the square root of the load, K = K0 sqrt(t / T) (Mindlin's K_t ~ a ~
  // sqrt(delta), a line contact's delta ~ F_n), loaded by F0 t / T from rest:
  // m u'' = F - S, S' = K u'. With tau = t / T, s = S / F0 and
  // eps = 1 / (w0 T)^2 it reads eps v'' = tau - s, s' = sqrt(tau) v', and the
  // substitution tau = eps^(2/5) sigma removes eps: the start is one
  // universal transient, S / F peaks at 1.368 at t = 3.65 T (w0 T)^(-4/5)
  // (RK4: stick_closed_forms.py), whatever the ramp length T. So the spring
  // force overshoots the load by 37 %, more than the 1 / 0.822 - 1 = 21.6 %
  // that tan(a) / mu = 0.822 allows, and the first
  // slip comes at a time proportional to T^(1/5): a property of the undamped
  // equations, not of the time step (a spring that starts stiff, e.g. K_t with
  // a floor, slips at a T-independent time ~ 1 / w: 3.2 ms here).
  // Measured: 6.61 / 8.30 / 10.38 ms for T = 0.1 / 0.3 / 1 s (T^(1/5): 8.24,
  // 10.48 from the first), 6.78 ms at half the time step (0.25 x dt_c).
  const double mu = 1.4, frac = 0.9, t_max = 0.05;
  const double t1 = first_slip_time(mu, frac, 0.0, 0.1, 0.5, t_max);
  const double t3 = first_slip_time(mu, frac, 0.0, 0.3, 0.5, t_max);
  const double t10 = first_slip_time(mu, frac, 0.0, 1.0, 0.5, t_max);
  const double t1_fine = first_slip_time(mu, frac, 0.0, 0.1, 0.25, t_max);
  ASSERT_GT(t1, 0.0);
  ASSERT_GT(t3, 0.0);
  ASSERT_GT(t10, 0.0);
  ASSERT_GT(t1_fine, 0.0);
  EXPECT_NEAR(t3 / t1, std::pow(3.0, 0.2), kSlipTimeScaling * std::pow(3.0, 0.2));
  EXPECT_NEAR(t10 / t1, std::pow(10.0, 0.2), kSlipTimeScaling * std::pow(10.0, 0.2));
  EXPECT_NEAR(t1_fine / t1, 1.0, kSlipTimeScaling);  // converged in dt
  std::printf("first slip: %.5f / %.5f / %.5f s for ramps 0.1 / 0.3 / 1 s; %.5f s at dt / 2\n", t1,
              t3, t10, t1_fine);
}

TEST(MindlinSlide, DampedFiberSlidesWithTheRigidBlockAcceleration) {
  // Above the friction angle: a = g (sin a - mu cos a) (rigid block, contact
  // always closed). 34 deg, mu 0.6, beta_c 0.3 (verify's damping): measured
  // 0.6060 vs 0.6060 m/s^2. 1 %: the residual normal oscillation and O(dt).
  // (With beta_c 0.016 and undamped bonds the fiber hops and goes 2-3.5 x
  // faster, the same at dt/2 and dt/4: docs/stability.md, issue 16.)
  const double tilt = 34.0 * std::numbers::pi / 180.0, mu = 0.6;
  const double a_ref = 9.81 * (std::sin(tilt) - mu * std::cos(tilt));
  const double a = slide_acceleration(mu, tilt, 0.3, 0.5);
  EXPECT_NEAR(a, a_ref, kBlockAcceleration * a_ref);
  std::printf("slide at 34 deg, mu 0.6, beta_c 0.3: a = %.5g m/s^2 (g (sin - mu cos) = %.5g)\n", a,
              a_ref);
}

}  // namespace
}  // namespace fiberdem::stab
