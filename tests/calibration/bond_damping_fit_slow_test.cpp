#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/calibration/cantilever_decay.hpp"
#include "fiberdem/calibration/statistics.hpp"

namespace fc = fiberdem::calibration;

namespace {
constexpr double pi = 3.14159265358979323846;
// v0 = 0.05 m/s is set by the first excursion's amplitude and comes out of the
// same noise-free fit: to 1e-6 m/s (2e-5 relative; Ceres' function tolerance).
constexpr double kTipSpeedTolerance = 1e-6;
}  // namespace

// Noise-free synthetic ring-down from the simulator itself: the fit returns
// beta_b (relative 1e-4: the residual surface is flat in beta_b over a few
// periods, Ceres stops on its function tolerance) and v0.
TEST(BondDampingFit, RecoversBetaBFromSyntheticRingDown) {
  constexpr double beta_tol = 1e-4;
  fc::DecayData d;
  d.source = "synthetic";
  fc::BondDampingFitOptions o;
  const double t_end = 5.0 * 2.0 * pi / o.model.first_mode_omega();  // 5 periods
  for (int i = 1; i <= 200; ++i) d.time_s.push_back(t_end * i / 200);
  const auto truth = fc::simulate_cantilever_decay(o.model, 0.3, 0.05, d.time_s);
  ASSERT_TRUE(truth.ok);
  d.tip_displacement_m = truth.tip_displacement_m;
  o.beta_initial = 0.1;
  const auto r = fc::fit_beta_b(d, o);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(r.beta_b, 0.3, beta_tol * 0.3);
  EXPECT_NEAR(r.tip_speed, 0.05, kTipSpeedTolerance);
  std::printf("beta_b %.8g v0 %.8g sims %lld time %.2f s iterations %d\n", r.beta_b, r.tip_speed,
              static_cast<long long>(r.forward_simulations), r.solve_time_s, r.iterations);
}
