// Segment-segment distance against closed forms and against an independent
// minimisation (ternary search over s of the exact minimum over t).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fiber_scene.hpp"
#include "neighbor/segment_distance.hpp"

namespace fiberdem::neighbor {
namespace {

using Eigen::Vector3d;

// Closed-form cases are exact in binary or within a few ulps of O(1) values.
constexpr double kExactTol = 1e-14;

TEST(SegmentDistance, PerpendicularCrossingGivesOffset) {
  const double h = 0.3;
  EXPECT_NEAR(segment_distance_squared(Vector3d(-1, 0, 0), Vector3d(1, 0, 0), Vector3d(0, -1, h),
                                       Vector3d(0, 1, h)),
              h * h, kExactTol);
}

TEST(SegmentDistance, ParallelOverlapGivesSeparation) {
  const double d = 0.25;
  EXPECT_NEAR(segment_distance_squared(Vector3d(0, 0, 0), Vector3d(2, 0, 0), Vector3d(1, d, 0),
                                       Vector3d(3, d, 0)),
              d * d, kExactTol);
  // Anti-parallel, same result.
  EXPECT_NEAR(segment_distance_squared(Vector3d(0, 0, 0), Vector3d(2, 0, 0), Vector3d(3, d, 0),
                                       Vector3d(1, d, 0)),
              d * d, kExactTol);
}

TEST(SegmentDistance, CollinearDisjointGivesGap) {
  EXPECT_NEAR(segment_distance_squared(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(3, 0, 0),
                                       Vector3d(4, 0, 0)),
              4.0, kExactTol);
}

TEST(SegmentDistance, EndToInteriorAndEndToEnd) {
  // End of q touches the interior side of p.
  EXPECT_NEAR(segment_distance_squared(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0.5, 1, 0),
                                       Vector3d(0.5, 2, 0)),
              1.0, kExactTol);
  // Skew lines whose closest points lie beyond both segments: end to end.
  EXPECT_NEAR(segment_distance_squared(Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(2, 1, 1),
                                       Vector3d(2, 3, 1)),
              1.0 + 1.0 + 1.0, kExactTol);
}

TEST(SegmentDistance, ZeroLengthSegmentsArePoints) {
  EXPECT_NEAR(segment_distance_squared(Vector3d(1, 1, 1), Vector3d(1, 1, 1), Vector3d(1, 3, 1),
                                       Vector3d(1, 3, 1)),
              4.0, kExactTol);
  EXPECT_NEAR(segment_distance_squared(Vector3d(0.5, 2, 0), Vector3d(0.5, 2, 0), Vector3d(0, 0, 0),
                                       Vector3d(1, 0, 0)),
              4.0, kExactTol);
}

// Independent point-segment distance for the reference (clamped projection).
double ref_point_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  const double len2 = d.dot(d);
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

// Reference: h(s) = min_t |p(s) - q(t)| is convex in s (partial minimum of a
// convex function), and for fixed s the best t is the clamped projection.
double reference_distance(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                          const Vector3d& q1) {
  auto h = [&](double s) { return ref_point_segment(p0 + s * (p1 - p0), q0, q1); };
  double lo = 0.0;
  double hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double m1 = lo + (hi - lo) / 3.0;
    const double m2 = hi - (hi - lo) / 3.0;
    if (h(m1) <= h(m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::min({h(0.5 * (lo + hi)), h(0.0), h(1.0)});
}

TEST(SegmentDistance, RandomPairsMatchIndependentMinimisation) {
  // Ternary search brackets s to ~1e-17 after 200 thirds; the distance error
  // is then round-off, relative to the segment lengths (O(1) here).
  constexpr double kTol = 1e-9;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> log_tilt(-12.0, -1.0);
  for (int k = 0; k < 20000; ++k) {
    const Vector3d p0(u(rng), u(rng), u(rng));
    const Vector3d p1(u(rng), u(rng), u(rng));
    Vector3d q0(u(rng), u(rng), u(rng));
    Vector3d q1(u(rng), u(rng), u(rng));
    if (k % 4 == 1) {  // nearly parallel: q is p shifted, tilted by 1e-12 .. 1e-1
      const Vector3d shift = 0.3 * Vector3d(u(rng), u(rng), u(rng));
      const double tilt = std::pow(10.0, log_tilt(rng));
      q0 = p0 + shift + tilt * Vector3d(u(rng), u(rng), u(rng));
      q1 = p1 + shift + tilt * Vector3d(u(rng), u(rng), u(rng));
    } else if (k % 4 == 2) {  // exactly parallel, different length, offset along axis
      q0 = p0 + 0.2 * Vector3d(u(rng), u(rng), u(rng));
      q1 = q0 + u(rng) * (p1 - p0);
    }
    const double got = std::sqrt(segment_distance_squared(p0, p1, q0, q1));
    const double ref = reference_distance(p0, p1, q0, q1);
    ASSERT_NEAR(got, ref, kTol) << "case " << k;
  }
}

}  // namespace
}  // namespace fiberdem::neighbor
