// Segment-segment closest points against an independent brute-force
// reference, in every configuration (crossing, skewed, end-end, end-side,
// collinear, parallel overlapping/disjoint, nearly parallel, zero length).
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contact/segment_distance.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

// Reference: d(s) = distance from a(s) to segment b is convex in s. Dense
// sampling (2001 points) brackets the minimum, golden-section search refines
// it to round-off. Independent of the classification code.
double point_segment(const Vector3d& x, const Segment& b) {
  const Vector3d d = b.p1 - b.p0;
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? (x - b.p0).dot(d) / dd : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (x - (b.p0 + t * d)).norm();
}
double brute_force_distance(const Segment& a, const Segment& b) {
  const auto f = [&](double s) { return point_segment(a.p0 + s * (a.p1 - a.p0), b); };
  constexpr int n = 2000;
  int best = 0;
  double fb = f(0.0);
  for (int i = 1; i <= n; ++i) {
    const double v = f(static_cast<double>(i) / n);
    if (v < fb) { fb = v; best = i; }
  }
  double lo = std::max(0, best - 1) / static_cast<double>(n);
  double hi = std::min(n, best + 1) / static_cast<double>(n);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 200; ++it) {
    const double m1 = hi - g * (hi - lo);
    const double m2 = lo + g * (hi - lo);
    if (f(m1) <= f(m2)) hi = m2; else lo = m1;
  }
  return std::min(fb, f(0.5 * (lo + hi)));
}

// Round-off of the closed forms on O(1) coordinates: a few hundred ulps.
constexpr double round_off = 1e-12;
// In the parallel branch the distance is taken at the middle of the overlap:
// it exceeds the true minimum by at most L sin(angle)/2 <= L tol / 2.
constexpr double parallel_slack = 0.5 * parallel_sin_tolerance;

void expect_consistent(const Segment& a, const Segment& b, const ClosestPoints& c) {
  EXPECT_GE(c.s, 0.0); EXPECT_LE(c.s, 1.0);
  EXPECT_GE(c.t, 0.0); EXPECT_LE(c.t, 1.0);
  EXPECT_LT((c.pa - (a.p0 + c.s * (a.p1 - a.p0))).norm(), round_off);
  EXPECT_LT((c.pb - (b.p0 + c.t * (b.p1 - b.p0))).norm(), round_off);
  EXPECT_NEAR(c.distance, (c.pa - c.pb).norm(), round_off);
  const auto end = [](double u) { return u == 0.0 || u == 1.0; };
  switch (c.kind) {
    case SegmentCase::side_side: EXPECT_FALSE(end(c.s) || end(c.t)); break;
    case SegmentCase::end_side: EXPECT_TRUE(end(c.s) && !end(c.t)); break;
    case SegmentCase::side_end: EXPECT_TRUE(!end(c.s) && end(c.t)); break;
    case SegmentCase::end_end: EXPECT_TRUE(end(c.s) && end(c.t)); break;
    case SegmentCase::parallel: EXPECT_GT(c.parallel_overlap, 0.0); break;
    case SegmentCase::degenerate: break;
  }
  if (c.kind != SegmentCase::parallel) {
    EXPECT_EQ(c.parallel_overlap, 0.0);
  }
}

Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(SegmentSegment, CrossingIsSideSideAtIntersection) {
  const Segment a{{-1, 0, 0}, {1, 0, 0}};
  const Segment b{{0.5, -1, 0.3}, {0.5, 1, 0.3}};
  const auto c = closest_points(a, b);
  EXPECT_EQ(c.kind, SegmentCase::side_side);
  EXPECT_NEAR(c.s, 0.75, round_off);
  EXPECT_NEAR(c.t, 0.5, round_off);
  EXPECT_NEAR(c.distance, 0.3, round_off);
}

TEST(SegmentSegment, SkewedEndSideAndSideEnd) {
  const Segment a{{0, 0, 0}, {1, 0, 0}};
  const Segment b{{1.5, -1, 0.2}, {1.5, 1, 0.2}};  // beyond a's end p1
  const auto c = closest_points(a, b);
  EXPECT_EQ(c.kind, SegmentCase::end_side);
  EXPECT_EQ(c.s, 1.0);
  EXPECT_NEAR(c.t, 0.5, round_off);
  EXPECT_NEAR(c.distance, std::hypot(0.5, 0.2), round_off);
  const auto r = closest_points(b, a);
  EXPECT_EQ(r.kind, SegmentCase::side_end);
  EXPECT_EQ(r.t, 1.0);
  EXPECT_NEAR(r.distance, c.distance, round_off);
}

TEST(SegmentSegment, EndEnd) {
  const Segment a{{0, 0, 0}, {1, 0, 0}};
  const Segment b{{2, 1, 0}, {3, 2, 1}};
  const auto c = closest_points(a, b);
  EXPECT_EQ(c.kind, SegmentCase::end_end);
  EXPECT_EQ(c.s, 1.0);
  EXPECT_EQ(c.t, 0.0);
  EXPECT_NEAR(c.distance, std::sqrt(2.0), round_off);
}

TEST(SegmentSegment, ParallelOverlapUsesOverlapMidpoint) {
  const Segment a{{0, 0, 0}, {4, 0, 0}};
  const Segment b{{3, 0.5, 0}, {1, 0.5, 0}};  // reversed direction, overlap [1, 3]
  const auto c = closest_points(a, b);
  EXPECT_EQ(c.kind, SegmentCase::parallel);
  EXPECT_NEAR(c.s, 0.5, round_off);  // x = 2, middle of [1, 3]
  EXPECT_NEAR(c.t, 0.5, round_off);
  EXPECT_NEAR(c.parallel_overlap, 2.0, round_off);
  EXPECT_NEAR(c.distance, 0.5, round_off);
}

TEST(SegmentSegment, CollinearOverlapAndDisjoint) {
  const Segment a{{0, 0, 0}, {2, 0, 0}};
  const auto c = closest_points(a, Segment{{1, 0, 0}, {5, 0, 0}});
  EXPECT_EQ(c.kind, SegmentCase::parallel);
  EXPECT_NEAR(c.s, 0.75, round_off);
  EXPECT_NEAR(c.distance, 0.0, round_off);
  EXPECT_NEAR(c.parallel_overlap, 1.0, round_off);
  const auto d = closest_points(a, Segment{{3, 0, 0}, {5, 0, 0}});
  EXPECT_EQ(d.kind, SegmentCase::end_end);
  EXPECT_EQ(d.s, 1.0);
  EXPECT_EQ(d.t, 0.0);
  EXPECT_NEAR(d.distance, 1.0, round_off);
}

TEST(SegmentSegment, ParallelDisjointIsEndEnd) {
  const Segment a{{0, 0, 0}, {1, 0, 0}};
  const Segment b{{1.5, 0.2, 0}, {3, 0.2, 0}};
  const auto c = closest_points(a, b);
  EXPECT_EQ(c.kind, SegmentCase::end_end);
  EXPECT_NEAR(c.distance, std::hypot(0.5, 0.2), round_off);
}

TEST(SegmentSegment, ZeroLengthSegments) {
  const Segment a{{0.3, 1, 0}, {0.3, 1, 0}};
  const Segment b{{0, 0, 0}, {1, 0, 0}};
  const auto c = closest_points(a, b);
  EXPECT_EQ(c.kind, SegmentCase::degenerate);
  EXPECT_NEAR(c.t, 0.3, round_off);
  EXPECT_NEAR(c.distance, 1.0, round_off);
  const auto d = closest_points(a, Segment{{2, 1, 0}, {2, 1, 0}});
  EXPECT_EQ(d.kind, SegmentCase::degenerate);
  EXPECT_NEAR(d.distance, 1.7, round_off);
  const auto e = closest_points(a, a);
  EXPECT_EQ(e.distance, 0.0);
}

TEST(SegmentSegment, NearlyParallelDownTo1e9Radians) {
  const Segment a{{0, 0, 0}, {1, 0, 0}};
  for (double angle : {1e-2, 1e-4, 1e-6, 1e-7, 2e-7, 1e-8, 1e-9}) {
    // b: length 1.2, centred over a's middle, tilted by angle, offset 0.1.
    const Vector3d dir(std::cos(angle), std::sin(angle), 0.0);
    const Vector3d mid(0.5, 0.0, 0.1);
    const Segment b{mid - 0.6 * dir, mid + 0.6 * dir};
    const auto c = closest_points(a, b);
    expect_consistent(a, b, c);
    const double ref = brute_force_distance(a, b);
    EXPECT_GE(c.distance, ref - round_off) << angle;
    EXPECT_LE(c.distance, ref + round_off + parallel_slack * 1.2) << angle;
  }
}

TEST(SegmentSegment, RandomSweepMatchesBruteForce) {
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int counts[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) {
    const Vector3d p0(u(rng), u(rng), u(rng));
    const Vector3d da = random_unit(rng) * (0.1 + unit(rng));
    Segment a{p0, p0 + da};
    Vector3d db = random_unit(rng) * (0.1 + unit(rng));
    const int family = i % 6;
    if (family == 1) db = da * (u(rng) * 2.0);                           // parallel / anti
    if (family == 2) db = (da + da.cross(random_unit(rng)) * std::pow(10.0, -9.0 * unit(rng))) *
                          (0.5 + unit(rng));                               // nearly parallel
    Vector3d q0(u(rng), u(rng), u(rng));
    if (family == 3) q0 = a.p0 + da * u(rng) * 1.5;                        // collinear
    if (family == 4) q0 = a.p1;                                            // shared node
    if (family == 5 && i % 12 == 5) db.setZero();                          // zero length
    if (family == 5 && i % 12 == 11) a.p1 = a.p0;
    const Segment b{q0, q0 + db};
    const auto c = closest_points(a, b);
    ++counts[static_cast<int>(c.kind)];
    expect_consistent(a, b, c);
    const double ref = brute_force_distance(a, b);
    const double len = std::max((a.p1 - a.p0).norm(), db.norm());
    EXPECT_GE(c.distance, ref - round_off) << i;
    EXPECT_LE(c.distance, ref + round_off + parallel_slack * len) << i;
  }
  for (int k = 0; k < 6; ++k) EXPECT_GT(counts[k], 0) << to_string(static_cast<SegmentCase>(k));
}

TEST(SegmentSegment, DistanceContinuousUnderRotationThroughParallel) {
  // b rotates about its centre through the parallel position; its points move
  // by at most (L_b / 2) dphi per step, so the distance (1-Lipschitz in the
  // motion of the set) changes by at most that, plus the documented parallel
  // slack where the classification switches.
  const Segment a{{0, 0, 0}, {1, 0, 0}};
  const double lb = 1.3;
  const Vector3d mid(0.7, 0.2, 0.05);
  for (const Vector3d& axis : {Vector3d(0, 0, 1), Vector3d(0, 1, 0), Vector3d(0, 1, 1).normalized()}) {
    constexpr int n = 4001;
    constexpr double span = 4e-7;  // crosses the 1e-7 parallel tolerance on both sides
    const double step = 2.0 * span / (n - 1);
    double prev = -1.0;
    for (int k = 0; k < n; ++k) {
      const double phi = -span + k * step;
      const Vector3d dir = Eigen::AngleAxisd(phi, axis) * Vector3d::UnitX();
      const Segment b{mid - 0.5 * lb * dir, mid + 0.5 * lb * dir};
      const double d = closest_points(a, b).distance;
      if (prev >= 0.0) {
        EXPECT_LE(std::abs(d - prev), 0.5 * lb * step + parallel_slack * lb + round_off) << k;
      }
      prev = d;
    }
  }
}

}  // namespace
}  // namespace fiberdem::contact
