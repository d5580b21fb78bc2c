// Mindlin stick on a slope with undamped bonds (issue 16, item 2): a 5-node
// fiber loaded at 0.65 and 0.9 of the friction angle holds for 3 s, and the
// closed undamped system never gains energy. The fast set (two cases, a few
// seconds) runs here; the whole matrix (beta_c in {0, 0.016, 0.3} x mu in
// {0.3, 0.5, 1.4} x {0.65, 0.9}) is test_stick_slow (label `slow`).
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

void expect_holds(double mu, double fraction, double beta_c) {
  const StickRun r = stick_run(mu, fraction, beta_c, hold_time);
  const std::string what = "mu=" + fmt(mu) + " tilt=" + fmt(fraction) + " atan(mu) beta_c=" + fmt(beta_c);
  EXPECT_EQ(r.status, RunStatus::success) << what;
  EXPECT_LT(r.creep, creep_limit) << what;
  EXPECT_EQ(r.min_contacts, 4) << what << ": a contact opened";
  EXPECT_LE(r.energy_rise, verlet_fraction * r.max_kinetic + roundoff_energy) << what;
  std::printf("%s: creep %.3g m, energy rise %.3g J (max kinetic %.3g J), min contacts %d\n",
              what.c_str(), r.creep, r.energy_rise, r.max_kinetic, r.min_contacts);
}

TEST(MindlinStick, UndampedFiberHoldsAtNinetyPercentOfTheFrictionAngle) {
  expect_holds(0.5, 0.9, 0.0);
}

TEST(MindlinStick, LightlyDampedFiberHoldsOnTheIssueSlope) {
  // Issue 16: 18 deg at mu 0.5 (tan / mu = 0.65), beta_c 0.016, crept 29 um in 1.5 s.
  expect_holds(0.5, (18.0 * std::numbers::pi / 180.0) / std::atan(0.5), 0.016);
}

}  // namespace
}  // namespace fiberdem::stab
