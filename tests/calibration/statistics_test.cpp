#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/calibration/statistics.hpp"

namespace fc = fiberdem::calibration;

namespace {
// t_{0.975}(1e7 dof) differs from the normal 1.959963985 by ~(z^3 + z) / (4 nu)
// = 2.4e-7 (Cornish-Fisher): 1e-6.
constexpr double kNormalLimitTolerance = 1e-6;
// Moments of 200000 normals: 5 standard errors (a false alarm at ~6e-7).
constexpr double kMomentStdErrors = 5.0;
}  // namespace

// Tabulated two-sided 95 % t quantiles (Abramowitz & Stegun Table 26.10 /
// any statistics table, 9 digits) and the normal limit 1.959963985.
TEST(StudentT, QuantilesMatchTables) {
  constexpr double table_tol = 1e-8;  // tables are given to 9-10 significant digits
  EXPECT_NEAR(fc::student_t_quantile(0.975, 1), 12.706204736, table_tol * 12.7);
  EXPECT_NEAR(fc::student_t_quantile(0.975, 2), 4.302652730, table_tol * 4.3);
  EXPECT_NEAR(fc::student_t_quantile(0.975, 10), 2.228138852, table_tol * 2.2);
  EXPECT_NEAR(fc::student_t_quantile(0.975, 29), 2.045229642, table_tol * 2.0);
  EXPECT_NEAR(fc::student_t_quantile(0.975, 100), 1.983971519, table_tol * 2.0);
  EXPECT_NEAR(fc::student_t_quantile(0.975, 1e7), 1.959963985, kNormalLimitTolerance);
  EXPECT_NEAR(fc::student_t_quantile(0.025, 10), -2.228138852, table_tol * 2.2);
}

TEST(StudentT, CdfClosedFormsForOneAndTwoDof) {
  constexpr double tol = 1e-13;  // continued fraction converges to ~1e-16
  for (double t : {-3.0, -0.5, 0.0, 0.7, 2.0, 10.0}) {
    // dof 1 is Cauchy: 1/2 + atan(t)/pi; dof 2: 1/2 + t / (2 sqrt(2 + t^2)).
    EXPECT_NEAR(fc::student_t_cdf(t, 1), 0.5 + std::atan(t) / 3.14159265358979323846, tol);
    EXPECT_NEAR(fc::student_t_cdf(t, 2), 0.5 + t / (2.0 * std::sqrt(2.0 + t * t)), tol);
  }
}

TEST(IncompleteBeta, ClosedForms) {
  constexpr double tol = 1e-13;
  for (double x : {0.0, 0.1, 0.5, 0.93, 1.0}) {
    EXPECT_NEAR(fc::incomplete_beta(1.0, 1.0, x), x, tol);
    EXPECT_NEAR(fc::incomplete_beta(3.0, 1.0, x), x * x * x, tol);                // I_x(a,1) = x^a
    EXPECT_NEAR(fc::incomplete_beta(1.0, 2.0, x), 1.0 - (1 - x) * (1 - x), tol);  // 1-(1-x)^b
  }
}

TEST(RobustSigma, MadOfKnownSet) {
  // median 3, |deviations| {2,1,0,1,97} -> MAD 1.
  EXPECT_DOUBLE_EQ(fc::robust_sigma({1, 2, 3, 4, 100}), 1.4826);
  EXPECT_DOUBLE_EQ(fc::robust_sigma({1, 2, 3, 4}), 1.4826);  // median 2.5, MAD 1
}

TEST(NormalGenerator, MomentsAndDeterminism) {
  fc::NormalGenerator a(7), b(7);
  constexpr int n = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double z = a();
    ASSERT_EQ(z, b());
    sum += z;
    sum2 += z * z;
  }
  // 5 standard errors: mean se = 1/sqrt(n), variance se = sqrt(2/n).
  EXPECT_NEAR(sum / n, 0.0, kMomentStdErrors / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, kMomentStdErrors * std::sqrt(2.0 / n));
}
