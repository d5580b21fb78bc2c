#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/calibration/cantilever_decay.hpp"
#include "fiberdem/calibration/statistics.hpp"

namespace fc = fiberdem::calibration;

namespace {
constexpr double pi = 3.14159265358979323846;
// The lumped 11-node model's first period is a few percent off the
// continuum's (discretization of the mass): 5 %.
constexpr double kLumpedPeriodTolerance = 0.05;

std::vector<double> sample_times(const fc::CantileverDecayModel& m, double periods, int points) {
  const double t_end = periods * 2.0 * pi / m.first_mode_omega();
  std::vector<double> t;
  for (int i = 0; i < points; ++i) t.push_back(t_end * (i + 1) / points);
  return t;
}
}  // namespace

// Small-amplitude first-mode start: the tip oscillates at about the continuum
// first frequency. The lumped 11-node model is a few percent off that:
// check the zero-crossing period within 5 % (discretization of the mass).
TEST(CantileverDecay, OscillatesNearContinuumFirstMode) {
  const fc::CantileverDecayModel m;
  const auto t = sample_times(m, 3.0, 3000);
  const auto run = fc::simulate_cantilever_decay(m, 0.0, 0.01, t);
  ASSERT_TRUE(run.ok) << run.message;
  std::vector<double> crossings;  // downward zero crossings
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double a = run.tip_displacement_m[i - 1], b = run.tip_displacement_m[i];
    if (a > 0.0 && b <= 0.0) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * a / (a - b));
  }
  ASSERT_GE(crossings.size(), 2u);
  const double period =
      (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  EXPECT_NEAR(period, 2.0 * pi / m.first_mode_omega(),
              kLumpedPeriodTolerance * 2.0 * pi / m.first_mode_omega());
  // Started at zero displacement with v0 > 0: the first excursion is upward,
  // of amplitude about v0 / omega.
  EXPECT_GT(run.tip_displacement_m[100], 0.0);
}

TEST(CantileverDecay, MoreBondDampingDecaysFaster) {
  const fc::CantileverDecayModel m;
  const auto t = sample_times(m, 5.0, 500);
  double prev_last_peak = 1.0;
  for (double beta : {0.0, 0.1, 0.3}) {
    const auto run = fc::simulate_cantilever_decay(m, beta, 0.05, t);
    ASSERT_TRUE(run.ok);
    double last_peak = 0.0;
    for (std::size_t i = 400; i < t.size(); ++i)
      last_peak = std::max(last_peak, std::abs(run.tip_displacement_m[i]));
    EXPECT_LT(last_peak, prev_last_peak) << "beta " << beta;
    prev_last_peak = last_peak;
  }
}
