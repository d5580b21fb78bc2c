// The large-deflection cantilever reference (fiberdem/elastica.hpp, RK4
// shooting) against linear theory, the exact first integral of the elastica
// (an independent quadrature), and its own convergence in the step count.
#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/elastica.hpp"

namespace fiberdem {
namespace {

// Small-load shortening alpha^2 / 15 is the leading term; the next is
// O(alpha^2) relative to it: 1e-4 at alpha = 1e-3.
constexpr double kLinearShorteningRel = 1e-4;
// Bisshopp & Drucker's table gives five digits: half a unit in the last.
constexpr double kTableHalfDigit = 5e-6;
// 4000 vs 8000 RK4 steps: at fourth order both are at round-off; 1e-12
// absolute on y0/L = 0.3.
constexpr double kShootingConverged = 1e-12;
// RK4: halving h divides the error by 2^4 = 16; the pre-asymptotic spread is
// 20 % of that.
constexpr double kFourthOrderSpread = 3.2;

// Independent solution from the first integral. theta'' = -alpha cos theta
// with theta'(1) = 0 at the tip angle theta0 gives
//   theta'^2 / 2 = alpha (sin theta0 - sin theta),
// so with w^2 = sin theta0 - sin theta (removes the end singularity):
//   1    = int_0^sqrt(sin theta0) 2 dw / (sqrt(2 alpha) cos theta)
//   y0/L = int_0^sqrt(sin theta0) 2 sin theta dw / (sqrt(2 alpha) cos theta)
//   x0/L = sqrt(2 sin theta0 / alpha)                       (closed form)
struct FirstIntegral {
  double y0, x0, theta0;
};

double simpson(int n, double b, auto&& f) {
  const double h = b / n;
  double s = f(0.0) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return s * h / 3.0;
}

FirstIntegral first_integral(double alpha) {
  constexpr int kNodes = 2000;  // Simpson, smooth integrand: error ~1e-13
  auto arc = [&](double theta0) {
    const double s0 = std::sin(theta0);
    return simpson(kNodes, std::sqrt(s0), [&](double w) {
      const double sn = s0 - w * w;
      return 2.0 / (std::sqrt(2.0 * alpha) * std::sqrt(1.0 - sn * sn));
    });
  };
  // Arc length grows with theta0 on (0, pi/2): bisect arc(theta0) = 1.
  double lo = 0.0, hi = 0.5 * 3.141592653589793 * (1.0 - 1e-12);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (arc(mid) < 1.0 ? lo : hi) = mid;
  }
  const double t0 = 0.5 * (lo + hi), s0 = std::sin(t0);
  const double y0 = simpson(kNodes, std::sqrt(s0), [&](double w) {
    const double sn = s0 - w * w;
    return 2.0 * sn / (std::sqrt(2.0 * alpha) * std::sqrt(1.0 - sn * sn));
  });
  return {y0, std::sqrt(2.0 * s0 / alpha), t0};
}

TEST(Elastica, SmallLoadMatchesLinearBeamTheory) {
  // Linear theory, theta = alpha (s - s^2/2): y0/L = alpha/3, tip angle
  // alpha/2, shortening int theta^2/2 = alpha^2/15. Next-order terms are
  // O(alpha^2) relative: 1e-6 at alpha = 1e-3.
  const double alpha = 1e-3;
  const ElasticaTip t = elastica_tip_load(alpha);
  constexpr double kLinearRel = 1e-5;
  EXPECT_NEAR(t.y0_over_L, alpha / 3.0, kLinearRel * alpha / 3.0);
  EXPECT_NEAR(t.tip_angle, alpha / 2.0, kLinearRel * alpha / 2.0);
  EXPECT_NEAR(t.shortening_over_L, alpha * alpha / 15.0,
              kLinearShorteningRel * alpha * alpha / 15.0);
  EXPECT_NEAR(t.root_curvature, alpha, kLinearRel * alpha);
}

TEST(Elastica, ZeroLoadIsStraight) {
  const ElasticaTip t = elastica_tip_load(0.0);
  EXPECT_EQ(t.y0_over_L, 0.0);
  EXPECT_EQ(t.shortening_over_L, 0.0);
  EXPECT_THROW(elastica_tip_load(-1.0), std::invalid_argument);
}

class ElasticaLarge : public ::testing::TestWithParam<double> {};

TEST_P(ElasticaLarge, MatchesTheFirstIntegral) {
  const double alpha = GetParam();
  const ElasticaTip t = elastica_tip_load(alpha);
  const FirstIntegral f = first_integral(alpha);
  // Both solutions are accurate to ~1e-10 (RK4 h^4, Simpson h^4, bisection).
  constexpr double kTwoSolvers = 1e-8;
  EXPECT_NEAR(t.y0_over_L, f.y0, kTwoSolvers);
  EXPECT_NEAR(1.0 - t.shortening_over_L, f.x0, kTwoSolvers);
  EXPECT_NEAR(t.tip_angle, f.theta0, kTwoSolvers);
  // Root moment balance: theta'(0) = alpha x0 / L (M = F x0).
  EXPECT_NEAR(t.root_curvature, alpha * f.x0, kTwoSolvers * alpha);
}

INSTANTIATE_TEST_SUITE_P(Loads, ElasticaLarge, ::testing::Values(0.5, 1.0, 2.0, 5.0, 10.0));

TEST(Elastica, AlphaOneKnownValue) {
  // alpha = F L^2 / (E I) = 1: y0/L = 0.30172, shortening 0.05643 (the
  // classical table of Bisshopp & Drucker 1945, to its five digits; our
  // first integral above reproduces both).
  const ElasticaTip t = elastica_tip_load(1.0);
  EXPECT_NEAR(t.y0_over_L, 0.30172, kTableHalfDigit);
  EXPECT_NEAR(t.shortening_over_L, 0.05643, kTableHalfDigit);
}

TEST(Elastica, ShootingConvergesAtFourthOrder) {
  const double ref = elastica_tip_load(1.0, 8000).y0_over_L;
  EXPECT_NEAR(elastica_tip_load(1.0, 4000).y0_over_L, ref, kShootingConverged);
  const double e1 = std::abs(elastica_tip_load(1.0, 10).y0_over_L - ref);
  const double e2 = std::abs(elastica_tip_load(1.0, 20).y0_over_L - ref);
  const double e3 = std::abs(elastica_tip_load(1.0, 40).y0_over_L - ref);
  // RK4: halving h divides the error by 2^4 = 16 (pre-asymptotic spread 20 %).
  EXPECT_NEAR(e1 / e2, 16.0, kFourthOrderSpread);
  EXPECT_NEAR(e2 / e3, 16.0, kFourthOrderSpread);
}

}  // namespace
}  // namespace fiberdem
