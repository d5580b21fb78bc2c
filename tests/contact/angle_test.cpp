// contact::acute_angle (table + Taylor atan) against libm's std::atan2, an
// independent implementation: the error in ulps over random and edge inputs.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "contact/angle.hpp"

namespace fiberdem::contact {
namespace {

// Distance in units in the last place of the reference (both finite, >= 0).
double ulps(double got, double ref) {
  if (got == ref) return 0.0;
  const double ulp = std::nextafter(ref, std::numeric_limits<double>::infinity()) - ref;
  return std::abs(got - ref) / ulp;
}

TEST(AcuteAngle, WithinTwoUlpsOfAtan2OverTheQuadrant) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_real_distribution<double> e(-30.0, 30.0);
  double worst = 0.0;
  for (int k = 0; k < 2'000'000; ++k) {
    // Half the samples uniform in angle, half with the ratio spread over
    // decades (nearly parallel and nearly perpendicular axes).
    double y, x;
    if (k % 2 == 0) {
      const double a = u(rng) * 1.5707963267948966;
      y = std::sin(a) * std::exp2(e(rng));
      x = std::cos(a) * std::exp2(e(rng) * 0.0);
    } else {
      y = std::exp2(e(rng));
      x = std::exp2(e(rng));
    }
    worst = std::max(worst, ulps(acute_angle(y, x), std::atan2(y, x)));
  }
  // Every interval boundary r = (j +- 1/2) / 16 and the table points.
  for (int j = 0; j <= 32; ++j) {
    const double r = j / 32.0;
    for (double rr : {std::nextafter(r, 0.0), r, std::nextafter(r, 2.0)}) {
      if (rr < 0.0 || rr > 1.0) continue;
      worst = std::max(worst, ulps(acute_angle(rr, 1.0), std::atan2(rr, 1.0)));
      worst = std::max(worst, ulps(acute_angle(1.0, rr), std::atan2(1.0, rr)));
    }
  }
  EXPECT_LE(worst, 2.0);
  RecordProperty("max_ulps", std::to_string(worst));
}

TEST(AcuteAngle, EdgesAreExact) {
  EXPECT_EQ(acute_angle(0.0, 1.0), 0.0);
  EXPECT_EQ(acute_angle(0.0, 0.0), 0.0);
  EXPECT_EQ(acute_angle(1.0, 0.0), std::atan2(1.0, 0.0));
  EXPECT_EQ(acute_angle(1.0, 1.0), std::atan2(1.0, 1.0));
  EXPECT_EQ(acute_angle(1e-300, 1.0), std::atan2(1e-300, 1.0));
  EXPECT_EQ(acute_angle(std::numeric_limits<double>::infinity(), 1.0), std::atan2(1.0, 0.0));
  EXPECT_TRUE(std::isnan(acute_angle(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  EXPECT_TRUE(std::isnan(acute_angle(1.0, std::numeric_limits<double>::quiet_NaN())));
}

TEST(AcuteAngle, MonotoneAcrossTheTableIntervals) {
  // Steps of the ratio across every interval boundary: the angle never
  // decreases (a non-monotone angle would make the Eq. 21 weight jump back).
  for (int j = 1; j <= 16; ++j) {
    double r = (j - 0.5) / 16.0;
    for (int k = 0; k < 64; ++k) r = std::nextafter(r, 0.0);
    double prev = acute_angle(r, 1.0);
    for (int k = 0; k < 128; ++k) {
      r = std::nextafter(r, 2.0);
      const double now = acute_angle(r, 1.0);
      EXPECT_GE(now, prev) << "r = " << r;
      prev = now;
    }
  }
}

}  // namespace
}  // namespace fiberdem::contact
