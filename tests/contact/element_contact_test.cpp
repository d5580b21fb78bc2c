// Contact geometry and type classification: fiber-fiber, plane, inner cylinder.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <functional>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contact/contact_geometry.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;
constexpr double pi = std::numbers::pi;
constexpr double r = 1.2e-3;   // paper Table 1 fiber radius
constexpr double len = 6e-3;   // element length of an 11-node 60 mm fiber
// Round-off of mm-scale coordinates: 1e-15 m is a few ulps of 1e-2.
constexpr double tol = 1e-15;
constexpr double angle_tol = 1e-12;
// O(1) results (curve parameters s, t in [0, 1], unit normals) after a few
// tens of flops: 1e-14.
constexpr double kUnitRoundOff = 1e-14;
// Lengths and overlaps at cm scale (the 4 cm can, lengths summed from 6 mm
// pieces): 1e-14 m, a few ulps of 4e-2.
constexpr double kCmRoundOff = 1e-14;
// Angles in [0, pi/2] from an acos / atan2 of exact-mirror inputs: an ulp.
constexpr double kAngleRoundOff = 1e-15;
// Tilted 0.005 rad (30 um gap variation along the overlap): the contact point
// stays within 1e-3 of the middle (a margin of the test, not derived).
constexpr double kTiltedMiddle = 1e-3;
// The mean overlap against its closed form 2r - (2r - 100 um) cos(tilt): the
// round-off of a difference of mm-scale coordinates (ulps of 8.7e-19 m);
// measured 4.3e-19 m (2026-12-22). 1e-17 m; the gap taken along a's normal
// instead of to b's axis (100 um, 2.9e-8 m less; the former bound 1e-7 m
// against 100 um let it pass) fails it.
constexpr double kTiltedMeanOverlap = 1e-17;
// Partial line contact: the far end's nearest point of b is b's clamped end,
// a little farther than the line: L_c off by 2e-4 relative (2e-6 m), its
// middle by half that (1e-6 m).
constexpr double kClampedEndLength = 2e-6;
constexpr double kClampedEndPoint = 1e-6;
// The overlap at the reported point against the exactly linear closed form:
// 1e-12 m on a 10-25 um overlap (sin/cos products at mm scale).
constexpr double kLinearOverlap = 1e-12;
// Swapped tilted parallel pairs (theta <= 0.01, axis offset h <= 2r): the
// overlap ends differ by O(h theta) = 2.4e-5 m (3e-5), delta by O(theta^2 L)
// = 6e-7 m (1e-6), the normals by O(theta) (0.02); other types mirror exactly.
constexpr double kMirrorParallelEnds = 3e-5;
constexpr double kMirrorParallelDelta = 1e-6;
constexpr double kMirrorParallelNormal = 0.02;
// Exact mirror: n(b, a) = -n(a, b) up to the round-off of a normalisation.
constexpr double kMirrorNormal = 1e-12;

TEST(ElementContact, PerpendicularCrossingIsSkewedWithFullLength) {
  const double delta = 1e-4;
  const double h = 2 * r - delta;
  const Segment a{{-len / 2, 0, 0}, {len / 2, 0, 0}};
  const Segment b{{0, -len / 2, h}, {0, len / 2, h}};
  const auto g = element_contact(a, r, b, r);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::cylinder_skewed);
  EXPECT_NEAR(g->delta, delta, tol);
  EXPECT_NEAR(g->theta, pi / 2, angle_tol);
  EXPECT_TRUE(g->normal.isApprox(Vector3d(0, 0, -1), 1e-14));  // from b to a
  EXPECT_TRUE(g->point.isApprox(Vector3d(0, 0, h / 2), 1e-12));
  EXPECT_NEAR(g->s, 0.5, kUnitRoundOff);
  EXPECT_NEAR(g->t, 0.5, kUnitRoundOff);
  // Turning b about the point parallel to a: both halves overlap fully.
  EXPECT_NEAR(g->contact_length, len, tol);
}

TEST(ElementContact, SkewedContactLengthByRotationAboutContactPoint) {
  const double theta = 0.3;
  const double h = 2 * r - 5e-5;
  const Segment a{{0, 0, 0}, {len, 0, 0}};
  const Vector3d c(len / 3, 0, h);
  const Vector3d dir(std::cos(theta), std::sin(theta), 0);
  const Segment b{c - 0.5 * len * dir, c + 0.5 * len * dir};
  const auto g = element_contact(a, r, b, r);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::cylinder_skewed);
  EXPECT_NEAR(g->theta, theta, angle_tol);
  // Rotated b covers [len/3 - len/2, len/3 + len/2] on a = [0, len]:
  // overlap = len/3 + len/2.
  EXPECT_NEAR(g->contact_length, len / 3 + len / 2, kCmRoundOff);
  // Obtuse crossing gives the same acute angle and L_c.
  const Segment b_rev{b.p1, b.p0};
  const auto gr = element_contact(a, r, b_rev, r);
  ASSERT_TRUE(gr);
  EXPECT_NEAR(gr->theta, theta, angle_tol);
  EXPECT_NEAR(gr->contact_length, g->contact_length, kCmRoundOff);
}

TEST(ElementContact, SideBySideParallelUsesOverlapOfCylinderParts) {
  const double delta = 2e-5;
  const Segment a{{0, 0, 0}, {len, 0, 0}};
  const Segment b{{2e-3, 2 * r - delta, 0}, {9e-3, 2 * r - delta, 0}};
  const auto g = element_contact(a, r, b, r);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::cylinder_parallel);
  EXPECT_NEAR(g->contact_length, 4e-3, tol);
  EXPECT_NEAR(g->s, 4.0 / 6.0, kUnitRoundOff);  // middle of the overlap [2, 6] mm
  EXPECT_NEAR(g->delta, delta, tol);
  EXPECT_NEAR(g->theta, 0.0, angle_tol);
  EXPECT_TRUE(g->normal.isApprox(Vector3d(0, -1, 0), 1e-14));
}

TEST(ElementContact, SlightlyTiltedIsAWholeOrPartialLineContact) {
  const double tilt = 0.005;  // gap varies by len * tilt = 30 um along the overlap
  const Segment a{{0, 0, 0}, {len, 0, 0}};
  const Vector3d dir(std::cos(tilt), std::sin(tilt), 0);
  const Vector3d mid(len / 2, 2 * r - 1e-4, 0);  // 100 um at the middle
  const Segment b{mid - 0.5 * len * dir, mid + 0.5 * len * dir};
  const auto g = element_contact(a, r, b, r);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::cylinder_parallel);
  EXPECT_NEAR(g->s, 0.5, kTiltedMiddle);
  // The overlap at the middle (= the mean overlap, the profile is linear):
  // 2r less the distance from a's middle to b's axis, (2r - 100 um) cos(tilt)
  // (as p(x) below), 28.75 nm more than the 100 um of the gap along y.
  const double delta_middle = 2 * r - (2 * r - 1e-4) * std::cos(tilt);
  EXPECT_NEAR(g->delta, delta_middle, kTiltedMeanOverlap);
  // Shallower: the far end of the overlap leaves contact -> partial line
  // contact over the penetrating part. Penetration along a (coplanar axes,
  // exactly linear): p(x) = 2r - ((x - len/2) sin t + (2r - 10 um) cos t),
  // 25 um at the overlap start, zero at x0 = 5.006 mm: L_c = x0 - x_lo, the
  // point at its middle.
  const Vector3d mid2(len / 2, 2 * r - 1e-5, 0);
  const Segment b2{mid2 - 0.5 * len * dir, mid2 + 0.5 * len * dir};
  const auto g2 = element_contact(a, r, b2, r);
  ASSERT_TRUE(g2);
  EXPECT_EQ(g2->type, ContactType::cylinder_parallel);
  const double x_lo = len / 2 - 0.5 * len * std::cos(tilt);
  const double x0 = len / 2 + (2 * r - (2 * r - 1e-5) * std::cos(tilt)) / std::sin(tilt);
  const double x_mid = 0.5 * (x_lo + x0);
  // The engine interpolates the zero from the overlap ends, and at the far
  // end the nearest point of b is b's end (clamped), a little farther than
  // the line: 2e-4 relative here.
  EXPECT_NEAR(g2->contact_length, x0 - x_lo, kClampedEndLength);
  EXPECT_NEAR(g2->s * len, x_mid, kClampedEndPoint);
  const double xs = g2->s * len;  // the overlap there, exactly
  EXPECT_NEAR(g2->delta,
              2 * r - ((xs - len / 2) * std::sin(tilt) + (2 * r - 1e-5) * std::cos(tilt)),
              kLinearOverlap);
  // Beyond the parallel angle: never parallel.
  GeometryOptions narrow;
  narrow.parallel_angle = 0.001;
  const auto g3 = element_contact(a, r, b, r, narrow);
  ASSERT_TRUE(g3);
  EXPECT_NE(g3->type, ContactType::cylinder_parallel);
}

TEST(ElementContact, EndOnSideIsHemisphereCylinderAndEndOnEndIsHemisphereHemisphere) {
  const Segment a{{0, 0, 0}, {len, 0, 0}};
  const Segment b{{len / 2, 2 * r - 1e-4, 0}, {len / 2, 2 * r - 1e-4 + len, 0}};  // end on side
  const auto g = element_contact(a, r, b, r);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::hemisphere_cylinder);
  EXPECT_EQ(g->t, 0.0);
  EXPECT_NEAR(g->delta, 1e-4, tol);
  const Segment c{{len + 2 * r - 1e-4, 0, 0}, {2 * len, len, 0}};  // end on end
  const auto h = element_contact(a, r, c, r);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->type, ContactType::hemisphere_hemisphere);
  EXPECT_NEAR(h->delta, 1e-4, tol);
  EXPECT_TRUE(h->normal.isApprox(Vector3d(-1, 0, 0), 1e-14));
}

TEST(ElementContact, SeparatedOrTouchingGivesNone) {
  const Segment a{{0, 0, 0}, {len, 0, 0}};
  EXPECT_FALSE(element_contact(a, r, Segment{{0, 3 * r, 0}, {len, 3 * r, 0}}, r));
  EXPECT_FALSE(element_contact(a, r, Segment{{0, 0, 2 * r}, {0, len, 2 * r}}, r));  // delta = 0
}

TEST(ElementContact, CoincidentAxesGiveAUnitNormal) {
  const Segment a{{-len / 2, 0, 0}, {len / 2, 0, 0}};
  const auto g = element_contact(a, r, Segment{{0, -len / 2, 0}, {0, len / 2, 0}}, r);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->normal.norm(), 1.0, kUnitRoundOff);
  EXPECT_NEAR(std::abs(g->normal.z()), 1.0,
              kUnitRoundOff);  // the limit: along the axes' cross product
  EXPECT_NEAR(g->delta, 2 * r, tol);
  const auto c = element_contact(a, r, Segment{{0, 0, 0}, {len, 0, 0}}, r);  // collinear
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->normal.norm(), 1.0, kUnitRoundOff);
  EXPECT_NEAR(c->normal.x(), 0.0, kUnitRoundOff);
  EXPECT_EQ(c->type, ContactType::cylinder_parallel);
}

TEST(ElementContact, ZeroLengthElementIsASphere) {
  const Segment p{{len / 2, 2 * r - 1e-4, 0}, {len / 2, 2 * r - 1e-4, 0}};
  const auto g = element_contact(p, r, Segment{{0, 0, 0}, {len, 0, 0}}, r);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::hemisphere_cylinder);
  EXPECT_NEAR(g->delta, 1e-4, tol);
}

TEST(PlaneContact, LyingFlatIsWallParallelWithCylinderLength) {
  const Plane floor{{0, 0, 0}, {0, 0, 1}};
  const double delta = 3e-5;
  const Segment a{{0, 0, r - delta}, {len, 0, r - delta}};
  const auto g = plane_contact(a, r, floor);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::wall_parallel);
  EXPECT_NEAR(g->delta, delta, tol);
  EXPECT_NEAR(g->contact_length, len, tol);
  EXPECT_EQ(g->s, 0.5);
  EXPECT_TRUE(g->normal.isApprox(Vector3d(0, 0, 1)));
  EXPECT_TRUE(g->point.isApprox(Vector3d(len / 2, 0, -delta / 2), 1e-12));
}

TEST(PlaneContact, TiltClassification) {
  const Plane floor{{0, 0, 0}, {0, 0, 1}};
  // Tilt 0.01 rad <= 0.02 with both ends penetrating: parallel, mean overlap.
  const double tilt = 0.01;
  const double dz = len * std::sin(tilt);
  const Segment a{{0, 0, r - 1e-4}, {len * std::cos(tilt), 0, r - 1e-4 + dz}};
  const auto g = plane_contact(a, r, floor);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::wall_parallel);
  EXPECT_NEAR(g->delta, 1e-4 - dz / 2, tol);
  EXPECT_NEAR(g->theta, tilt, angle_tol);
  // Tilt 0.1 rad: end contact at the lower end.
  const Segment b{{0, 0, r - 1e-4}, {len * std::cos(0.1), 0, r - 1e-4 + len * std::sin(0.1)}};
  const auto h = plane_contact(b, r, floor);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->type, ContactType::wall_end);
  EXPECT_EQ(h->s, 0.0);
  EXPECT_NEAR(h->delta, 1e-4, tol);
  const auto hr = plane_contact(Segment{b.p1, b.p0}, r, floor);
  ASSERT_TRUE(hr);
  EXPECT_EQ(hr->s, 1.0);
  // Above the wall: none. Pushed through: finite overlap beyond r.
  EXPECT_FALSE(plane_contact(Segment{{0, 0, r}, {len, 0, 2 * r}}, r, floor));
  const auto deep = plane_contact(Segment{{0, 0, -r}, {len, 0, -r}}, r, floor);
  ASSERT_TRUE(deep);
  EXPECT_NEAR(deep->delta, 2 * r, tol);
  // Piston: normal pointing down.
  const Plane piston{{0, 0, 0.05}, {0, 0, -1}};
  const auto p = plane_contact(Segment{{0, 0, 0.05 - r + 1e-5}, {0, 0.001, 0.04}}, r, piston);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->type, ContactType::wall_end);
  EXPECT_NEAR(p->delta, 1e-5, kCmRoundOff);
}

TEST(InnerCylinderContact, VerticalElementAtTheWallIsParallel) {
  const InnerCylinder c{{0, 0, 0}, {0, 0, 1}, 0.04};
  const double delta = 2e-5;
  const double rho = 0.04 - r + delta;
  const Vector3d radial = Vector3d(1, 1, 0).normalized();
  const Segment a{rho * radial, rho * radial + Vector3d(0, 0, len)};
  const auto g = inner_cylinder_contact(a, r, c);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::wall_parallel);
  EXPECT_NEAR(g->delta, delta, kCmRoundOff);
  EXPECT_NEAR(g->contact_length, len, tol);
  EXPECT_TRUE(g->normal.isApprox(-radial, 1e-12));  // from the wall into the fiber
  // Middle of the overlap zone: radius R + delta/2, at mid height.
  EXPECT_TRUE(g->point.isApprox((0.04 + delta / 2) * radial + Vector3d(0, 0, len / 2), 1e-12));
}

TEST(InnerCylinderContact, HorizontalChordTouchesWithItsOuterEnd) {
  const InnerCylinder c{{0, 0, 0}, {0, 0, 1}, 0.04};
  // Radial element pointing outwards: the outer end is deepest.
  const double rho1 = 0.04 - r + 5e-5;
  const Segment a{{rho1 - len, 0, 0.01}, {rho1, 0, 0.01}};
  const auto g = inner_cylinder_contact(a, r, c);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->type, ContactType::wall_end);
  EXPECT_EQ(g->s, 1.0);
  EXPECT_NEAR(g->delta, 5e-5, kCmRoundOff);
  EXPECT_TRUE(g->normal.isApprox(Vector3d(-1, 0, 0), 1e-12));
  EXPECT_NEAR(g->theta, pi / 2, angle_tol);
  // Well inside: none.
  EXPECT_FALSE(inner_cylinder_contact(Segment{{0, 0, 0}, {0.01, 0, 0}}, r, c));
}

// Brute force: the overlap is the largest over the axis of (reach - distance
// to the partner). Dense sampling (2001 points, both ends included) brackets
// the smallest distance; golden-section search refines it (exact for the
// convex fiber-fiber and plane distances; for the concave cylinder distance the
// extremum is an end, which the samples contain).
double sampled_max_overlap(const Segment& a, double reach,
                           const std::function<double(const Vector3d&)>& dist) {
  const auto f = [&](double s) { return dist(a.p0 + s * (a.p1 - a.p0)); };
  constexpr int n = 2000;
  int best = 0;
  double fb = f(0.0);
  for (int i = 1; i <= n; ++i) {
    const double v = f(static_cast<double>(i) / n);
    if (v < fb) { fb = v; best = i; }
  }
  double lo = std::max(0, best - 1) / static_cast<double>(n);
  double hi = std::min(n, best + 1) / static_cast<double>(n);
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100; ++it) {
    const double m1 = hi - gr * (hi - lo);
    const double m2 = lo + gr * (hi - lo);
    if (f(m1) <= f(m2)) hi = m2; else lo = m1;
  }
  return reach - std::min(fb, f(0.5 * (lo + hi)));
}

TEST(ElementContact, RandomNearPairsAgreeWithSampledOverlap) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int types[contact_type_count] = {};
  for (int i = 0; i < 3000; ++i) {
    const auto seg = [&](const Vector3d& c, double l) {
      const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized() * (0.5 * l);
      return Segment{c - d, c + d};
    };
    const Segment a = seg(Vector3d::Zero(), len);
    Segment b = seg(Vector3d(u(rng), u(rng), u(rng)) * 4e-3, len * (0.5 + 0.5 * (u(rng) + 1)));
    if (i % 4 == 1) {  // nearly parallel neighbours
      const Vector3d off = Vector3d(u(rng), u(rng), u(rng)) * 2.5e-3;
      const double tilt = 0.03 * (u(rng) + 1.0) / 2.0;
      const Vector3d d = (a.p1 - a.p0).normalized();
      const Vector3d dir = Eigen::AngleAxisd(tilt, detail::any_perpendicular(d)) * d;
      b = {off - 0.4 * len * dir, off + 0.6 * len * dir};
    }
    const auto g = element_contact(a, r, b, r);
    const auto dist = [&](const Vector3d& x) {
      const double t = closest_parameter(b, x);
      return (x - (b.p0 + t * (b.p1 - b.p0))).norm();
    };
    const double ref = sampled_max_overlap(a, 2 * r, dist);
    // Golden-section refinement converges to round-off (1e-15 m at mm scale);
    // 1e-13 m leaves room for the flat minimum of nearly parallel pairs.
    constexpr double sample_tol = 1e-13;
    if (!g) {
      EXPECT_LT(ref, sample_tol) << i;
      continue;
    }
    ++types[static_cast<int>(g->type)];
    EXPECT_NEAR(g->normal.norm(), 1.0, kUnitRoundOff);
    EXPECT_GT(g->delta, 0.0);
    EXPECT_GE(g->theta, 0.0);
    EXPECT_LE(g->theta, pi / 2 + kAngleRoundOff);
    // The geometry is the one at (s, t): delta = reach - |a(s) - b(t)|.
    const Vector3d pa = a.p0 + g->s * (a.p1 - a.p0);
    const Vector3d pb = b.p0 + g->t * (b.p1 - b.p0);
    EXPECT_NEAR(g->delta, 2 * r - (pa - pb).norm(), tol) << i;
    if (g->type == ContactType::cylinder_parallel) {
      // Mean overlap: never more than the maximum overlap.
      EXPECT_LE(g->delta, ref + sample_tol) << i;
    } else {
      EXPECT_NEAR(g->delta, ref, sample_tol) << i;
      EXPECT_NEAR(g->normal.dot(pa - pb), (pa - pb).norm(), tol) << i;  // from b to a
    }
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(types[k], 0) << to_string(static_cast<ContactType>(k));
}

TEST(WallContact, RandomElementsAgreeWithSampledOverlap) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Plane floor{{0, 0, 0}, Vector3d(0.1, -0.2, 1).normalized()};
  const InnerCylinder can{{0, 0, 0}, {0, 0, 1}, 0.04};
  for (int i = 0; i < 2000; ++i) {
    const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized() * (0.5 * len);
    const Vector3d c1 = floor.normal * (2e-3 * u(rng));
    const Segment a{c1 - d, c1 + d};
    const auto g = plane_contact(a, r, floor);
    const double ref = sampled_max_overlap(a, r, [&](const Vector3d& x) {
      return (x - floor.point).dot(floor.normal);
    });
    if (!g) {
      EXPECT_LE(ref, 0.0) << i;
    } else if (g->type == ContactType::wall_end) {
      EXPECT_NEAR(g->delta, ref, tol) << i;  // extremes of a linear function: exact ends
    } else {
      EXPECT_LE(g->delta, ref + tol);
    }
    const Vector3d c2(0.04 * (0.9 + 0.1 * u(rng)), 0, 0.02 * u(rng));
    const Segment b{c2 - d, c2 + d};
    const auto gc = inner_cylinder_contact(b, r, can);
    const double refc = sampled_max_overlap(b, r, [&](const Vector3d& x) {
      return can.radius - std::hypot(x.x(), x.y());
    });
    if (!gc) {
      EXPECT_LE(refc, 0.0) << i;
    } else {
      EXPECT_NEAR(gc->normal.norm(), 1.0, kUnitRoundOff);
      if (gc->type == ContactType::wall_end) {
        EXPECT_NEAR(gc->delta, refc, tol) << i;  // convex rho^2: maximum at an end
      } else {
        EXPECT_LE(gc->delta, refc + tol);
      }
    }
  }
}

TEST(ElementContact, SwappingTheElementsMirrorsTheGeometry) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int parallel = 0;
  for (int i = 0; i < 4000; ++i) {
    const auto seg = [&](const Vector3d& c, const Vector3d& d) {
      return Segment{c - 0.5 * len * d, c + 0.5 * len * d};
    };
    const Vector3d da = Vector3d(n(rng), n(rng), n(rng)).normalized();
    Vector3d db = Vector3d(n(rng), n(rng), n(rng)).normalized();
    if (i % 2) db = (da + 0.01 * u(rng) * detail::any_perpendicular(da)).normalized();
    const Segment a = seg(Vector3d::Zero(), da);
    const Segment b = seg(Vector3d(u(rng), u(rng), u(rng)) * 3e-3, db);
    const auto g = element_contact(a, r, b, r);
    const auto h = element_contact(b, r, a, r);
    ASSERT_EQ(g.has_value(), h.has_value()) << i;
    if (!g) continue;
    EXPECT_EQ(g->type, h->type) << i;
    // Tilted parallel pairs take the overlap on the first element's axis: the
    // two orders differ by O(h theta) in the overlap ends (h <= 2r = 2.4 mm
    // axis offset, theta <= 0.01 here: 2.4e-5 m), by O(theta) in the normal
    // and by O(theta^2 L) in delta. Exact mirror otherwise.
    const bool par = g->type == ContactType::cylinder_parallel;
    parallel += par;
    const double ends_tol = par ? kMirrorParallelEnds : tol;
    EXPECT_NEAR(g->delta, h->delta, par ? kMirrorParallelDelta : tol) << i;
    EXPECT_LT((g->normal + h->normal).norm(), par ? kMirrorParallelNormal : kMirrorNormal) << i;
    EXPECT_NEAR(g->s, h->t, ends_tol / len) << i;
    EXPECT_NEAR(g->t, h->s, ends_tol / len) << i;
    EXPECT_NEAR(g->contact_length, h->contact_length, ends_tol) << i;
    EXPECT_NEAR(g->theta, h->theta, kAngleRoundOff) << i;
  }
  EXPECT_GT(parallel, 20);
}

TEST(GeometryOptions, ValidateNamesKeyAndRule) {
  GeometryOptions o;
  EXPECT_TRUE(o.validate().empty());
  o.parallel_angle = -0.1;
  EXPECT_NE(o.validate().find("contact.parallel_angle = -0.1"), std::string::npos);
}

}  // namespace
}  // namespace fiberdem::contact
