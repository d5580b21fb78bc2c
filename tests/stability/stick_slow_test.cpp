// The whole stick matrix of issue 16, item 2 (label `slow`, ~50 s): beta_b = 0,
// beta_c in {0, 0.016, 0.3}, mu in {0.3, 0.5, 1.4}, slope at 0.65 and 0.9 of
// atan(mu); each holds for 3 s (creep < 1 um, no contact opens) and gains no
// energy beyond the Verlet bound (limits and their origin: stick_test.cpp).
// Two cases (mu 1.4, 0.9 atan(mu), beta_c 0 and 0.016) hold from a settled
// start, not from an undamped ramp (StickMatrixDampedRamp, below).
#include <cstdio>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "stick_scenes.hpp"

namespace fiberdem::stab {
namespace {

constexpr double creep_limit = 1e-6;           // issue 16
constexpr double verlet_fraction = 1.0 / 3.0;  // stick_test.cpp
constexpr double roundoff_energy = 1e-18;      // stick_test.cpp

// The acceptance of one stick run (issue 16): success, creep, no contact
// opened, no energy gain beyond the Verlet bound; figures as properties.
void expect_holds(const StickRun& r) {
  EXPECT_EQ(r.status, RunStatus::success);
  EXPECT_LT(r.creep, creep_limit);
  EXPECT_EQ(r.min_contacts, 4) << "a contact opened";
  EXPECT_LE(r.energy_rise, verlet_fraction * r.max_kinetic + roundoff_energy);
  ::testing::Test::RecordProperty("creep_m", fmt(r.creep));
  ::testing::Test::RecordProperty("energy_rise_J", fmt(r.energy_rise));
  ::testing::Test::RecordProperty("max_kinetic_J", fmt(r.max_kinetic));
}

class StickMatrix : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

TEST_P(StickMatrix, HoldsForThreeSecondsWithoutEnergyGain) {
  const auto [beta_c, mu, fraction] = GetParam();
  const StickRun r = stick_run(mu, fraction, beta_c, 3.0);
  expect_holds(r);
  std::printf(
      "beta_c %g mu %g tilt %g atan(mu): creep %.3g m, energy rise %.3g J (max KE %.3g J)\n",
      beta_c, mu, fraction, r.creep, r.energy_rise, r.max_kinetic);
}

using std::make_tuple;
// (beta_c, mu, tilt / atan(mu)). The first 9 held after the stiffness band
// (creep 0.02-0.61 um); the next 6 since the friction acts at its material
// point and the one wall contact of an element keeps its history, the last
// since the line contacts' profile energy is booked (docs/stability.md,
// issue 16, "The flutter").
INSTANTIATE_TEST_SUITE_P(Issue16, StickMatrix,
                         ::testing::Values(make_tuple(0.0, 0.3, 0.65), make_tuple(0.0, 0.5, 0.65),
                                           make_tuple(0.0, 1.4, 0.65), make_tuple(0.016, 0.3, 0.65),
                                           make_tuple(0.016, 0.3, 0.9),
                                           make_tuple(0.016, 0.5, 0.65), make_tuple(0.3, 0.3, 0.65),
                                           make_tuple(0.3, 0.3, 0.9), make_tuple(0.3, 0.5, 0.65),
                                           make_tuple(0.0, 0.5, 0.9), make_tuple(0.016, 0.5, 0.9),
                                           make_tuple(0.016, 1.4, 0.65), make_tuple(0.3, 0.5, 0.9),
                                           make_tuple(0.3, 1.4, 0.65), make_tuple(0.3, 1.4, 0.9),
                                           make_tuple(0.0, 0.3, 0.9)));
// Not a stick with this loading: mu 1.4 at 0.9 atan(mu) with little
// damping, the load ramped from 0. The first contact slips at 6.6 ms (6.6 %
// of the load) at 0.5, 0.25 and 0.125 x dt_c alike, at 8.3 / 10.4 ms with a
// 0.3 / 1 s ramp (the ramp length to the power 1/5: the undamped start of a
// spring whose stiffness grows from zero, MindlinStickStart in
// stick_test.cpp), with the unloading scaling off, and earlier with a K_t
// floor (3.2 ms) or 9 / 17 nodes (5.0 / 3.6 ms); the mu 0.3 / 0.5 and mu 1.4
// at 0.8 / 0.85 cases slip at 6.4-7.5 ms too and re-stick. Here the slip
// does not arrest without normal damping: the runs slide 9.2 m (beta_c 0)
// and 9.8 m (0.016) in 3 s and hop (energy rise 5.9e-5 / 2.6e-5 J, within
// the Verlet bound; max kinetic 4.4e-3 / 4.2e-3 J). Loaded with beta_c 0.3
// the same fiber then holds undamped (StickMatrixDampedRamp below;
// docs/stability.md, issue 16, "The start").
INSTANTIATE_TEST_SUITE_P(DISABLED_Issue16RampFromZero, StickMatrix,
                         ::testing::Values(make_tuple(0.0, 1.4, 0.9), make_tuple(0.016, 1.4, 0.9)));

// The stick itself at mu 1.4, 0.9 atan(mu): the nearest case that is
// physically a stick. The load is ramped over 0.1 s with beta_c 0.3 (the
// slips of the start arrest: largest |F_t| / (mu F_n) at the ramp's end
// 0.95, element 2), then the state, bonds and Mindlin springs are carried
// into the scene with beta_c 0 / 0.016 (as a resume does) and held 3 s from
// the ramp's end, as in StickMatrix: the closed system with (almost) no
// damping must stick, creep < 1 um, no contact opening, no energy gain beyond
// the Verlet bound. (Measured: 0.18 / 0.17 um, largest ratio 0.971 / 0.966.)
class StickMatrixDampedRamp : public ::testing::TestWithParam<std::tuple<double, double, double>> {
};

constexpr double settle_beta_c = 0.3;  // during the ramp: the matrix's damped column, which holds
constexpr double settle_time = 0.0;    // the hold starts at the end of the 0.1 s ramp

TEST_P(StickMatrixDampedRamp, HoldsUndampedForThreeSecondsAfterADampedRamp) {
  const auto [beta_c, mu, fraction] = GetParam();
  const StickRun r = stick_run(mu, fraction, beta_c, 3.0, 0.5, 0.1, settle_beta_c, settle_time);
  expect_holds(r);
  std::printf(
      "damped ramp, then beta_c %g mu %g tilt %g atan(mu): creep %.3g m, energy rise %.3g J (max "
      "KE %.3g "
      "J)\n",
      beta_c, mu, fraction, r.creep, r.energy_rise, r.max_kinetic);
}

INSTANTIATE_TEST_SUITE_P(Issue16, StickMatrixDampedRamp,
                         ::testing::Values(make_tuple(0.0, 1.4, 0.9), make_tuple(0.016, 1.4, 0.9)));

}  // namespace
}  // namespace fiberdem::stab
