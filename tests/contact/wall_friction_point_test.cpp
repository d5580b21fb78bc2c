// Where the friction of a wall contact acts (contact::wall_friction_point,
// issue 16 item 2). The normal force of a line contact sits at the centroid
// of its overlap profile, which moves along the element when it pitches. A
// Mindlin spring that integrates the velocity of the material point under a
// moving point is not a function of the configuration: after a closed loop
// of pitch and stretch its stored force has drifted by K_t times the loop
// integral of s de (e = stretch of the element), and a preloaded contact
// (a fiber held on a slope) then acts as a follower force and flutters. The
// spring anchored at a material point returns to its force after any loop.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

constexpr double kR = 1.2e-3;
constexpr double kLb = 4.4e-3;  // an element of verify's 20 mm, 5-node incline fiber
const Plane kFloor{Vector3d::Zero(), Vector3d::UnitZ()};

PairParams wall_params(double mu) {
  PairParams p;
  p.e_star = wall_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
  p.g_star = shear_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
  p.mu = mu;
  p.beta_c = 0.0;
  return p;
}

// Node 0 at x0, node 1 at x0 + kLb + e, penetrations p0, p1 (> 0 = in).
Segment element(double x0, double e, double p0, double p1) {
  return Segment{Vector3d(x0, 0.0, kR - p0), Vector3d(x0 + kLb + e, 0.0, kR - p1)};
}

// Drives one sticking contact (mu = 10: it never slides) through a path of
// element states, step by step as the engine does: geometry, friction
// point, v_rel of that material point, kernel. `anchored` = the model;
// false = the rule before issue 16 (friction at the normal force's point).
struct Driver {
  ContactHistory h;
  PairParams p = wall_params(10.0);
  double dt = 1e-5;
  Segment prev = element(0.0, 0.0, 2e-8, 2e-8);
  bool anchored = true;
  double last_s = 0.0;

  void step_to(const Segment& next) {
    const auto g = plane_contact(next, kR, kFloor);
    ASSERT_TRUE(g.has_value());
    const double st = anchored ? wall_friction_point(*g, (next.p1 - next.p0).norm(), h) : g->s;
    const Vector3d v0 = (next.p0 - prev.p0) / dt, v1 = (next.p1 - prev.p1) / dt;
    const auto res = evaluate_contact(*g, p, kR, 2.5e-5, (1.0 - st) * v0 + st * v1, dt, h);
    ASSERT_TRUE(res.sticking);
    if (anchored) h.anchor_s = st;
    last_s = st;
    prev = next;
  }
  // Linear path to (x0, e, p0, p1) in n steps.
  void go(double x0, double e, double p0, double p1, int n = 200) {
    const Segment from = prev;
    const Segment to = element(x0, e, p0, p1);
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      step_to(Segment{(1.0 - t) * from.p0 + t * to.p0, (1.0 - t) * from.p1 + t * to.p1});
    }
  }
};

// Overlaps of the loop: both ends 2e-8 m in (the static overlap of verify's
// fiber is ~1e-8 m), node 1 between 1.6e-8 and 2.4e-8 m: the mean overlap
// stays within 10 % of the preload's, K_t within its stiffness band (the
// spring keeps one stiffness). Stretch 1 um.
constexpr double kP = 2e-8, kPa = 1.6e-8, kPb = 2.4e-8, kE = 1e-6, kPreload = 2e-6;
// Control (friction at the moving centroid): its loop drift against the
// closed form, round-off only (piecewise linear path, s constant on the
// stretch legs): 1e-9 relative; and it must be real: > 1 % of the preload
// (measured 1.7 % per loop). docs/verification.md, "Wall friction point".
constexpr double kControlClosedForm = 1e-9;
constexpr double kControlMinDrift = 0.01;
// The kernel's force = normal part + tangential part, a few ulps of |F|.
constexpr double kSplitRoundOff = 1e-15;

// Preload (both nodes 2 um along x), then the loop p1: kP -> kPa, e: 0 -> kE,
// p1: kPa -> kPb, e: kE -> 0, p1: kPb -> kP. Returns the stored force's
// change over the loop (x component) and the preload force.
std::pair<double, double> loop_drift(Driver& d) {
  d.go(kPreload, 0.0, kP, kP);
  const double f0 = d.h.tangential_force.x();
  d.go(kPreload, 0.0, kP, kPa);
  d.go(kPreload, kE, kP, kPa);
  d.go(kPreload, kE, kP, kPb);
  d.go(kPreload, 0.0, kP, kPb);
  d.go(kPreload, 0.0, kP, kP);
  return {d.h.tangential_force.x() - f0, f0};
}

double centroid(double p0, double p1) { return (p0 + 2.0 * p1) / (3.0 * (p0 + p1)); }

TEST(WallFrictionPoint, AnchoredSpringReturnsToItsForceAfterALoopOfPitchAndStretch) {
  Driver d;
  const auto [drift, f0] = loop_drift(d);
  ASSERT_LT(f0, 0.0);  // the spring pulls node motion back along -x
  // Reference: a spring attached to one material point is a function of
  // that point's position, which the loop returns: zero drift, up to
  // round-off of ~1000 increments of K_t v dt (1e-16 relative each).
  constexpr double kRoundOff = 1e-12;
  EXPECT_LT(std::abs(drift), kRoundOff * std::abs(f0)) << "drift " << drift << " N of " << f0;
  EXPECT_DOUBLE_EQ(d.last_s, 0.5);  // the anchor stayed where the preload put it
}

TEST(WallFrictionPoint, FrictionAtTheNormalForcePointDriftsByKTimesTheLoopIntegralOfSde) {
  // Control (the rule before issue 16): the same loop with the friction at
  // the moving centroid s(p0, p1). Closed form: the spring integrates
  // s de = s(kP, kPa) kE on the outward stretch leg and -s(kP, kPb) kE on the
  // return leg (the pitch legs move node 1 only vertically), so its force
  // changes by -K_t kE (s(kP, kPa) - s(kP, kPb)).
  Driver d;
  d.anchored = false;
  const auto [drift, f0] = loop_drift(d);
  const double k_ref = d.h.stiffness;
  const double expected = -k_ref * kE * (centroid(kP, kPa) - centroid(kP, kPb));
  // Round-off only (the path is piecewise linear and s is constant on the
  // stretch legs): 1e-9 relative.
  EXPECT_NEAR(drift, expected, kControlClosedForm * std::abs(expected));
  EXPECT_GT(std::abs(drift), kControlMinDrift * std::abs(f0));  // 1.7 % of the preload per loop
}

TEST(WallFrictionPoint, NewSpringActsAtTheNormalForcePoint) {
  const auto g = plane_contact(element(0.0, 0.0, 1e-8, 3e-8), kR, kFloor);
  ASSERT_TRUE(g.has_value());
  EXPECT_DOUBLE_EQ(wall_friction_point(*g, kLb, ContactHistory{}), g->s);
  ContactHistory coulomb;  // Coulomb friction stores no spring (stiffness 0)
  coulomb.anchor_s = 0.2;
  EXPECT_DOUBLE_EQ(wall_friction_point(*g, kLb, coulomb), g->s);
}

TEST(WallFrictionPoint, StickingSpringKeepsItsMaterialPointOnALineContact) {
  const auto g = plane_contact(element(0.0, 0.0, 1e-8, 3e-8), kR, kFloor);
  ASSERT_TRUE(g.has_value() && g->spans_element);
  ContactHistory h;
  h.stiffness = 20.0;
  h.tangential_force = Vector3d(-1e-5, 0.0, 0.0);
  for (const double a : {0.0, 0.3, 0.5, 0.9, 1.0}) {
    h.anchor_s = a;
    EXPECT_DOUBLE_EQ(wall_friction_point(*g, kLb, h), a);
  }
}

TEST(WallFrictionPoint, PartialLineContactClampsTheAnchorIntoItsPenetratingPart) {
  // Node 1 in by 3e-8 m, node 0 out by 1e-8 m: the contact covers the last
  // 3/4 of the element, s in [0.25, 1].
  const Segment a = element(0.0, 0.0, -1e-8, 3e-8);
  const double length = (a.p1 - a.p0).norm();  // as the engine passes it
  const auto g = plane_contact(a, kR, kFloor);
  ASSERT_TRUE(g.has_value());
  ASSERT_EQ(g->type, ContactType::wall_parallel);
  ASSERT_FALSE(g->spans_element);
  // The overlaps are differences of heights ~r: relative round-off
  // eps r / p ~ 3e-11 each, so the part's ends are known to ~1e-10.
  constexpr double kOverlapRoundOff = 1e-9;
  ContactHistory h;
  h.stiffness = 20.0;
  h.anchor_s = 0.1;
  EXPECT_NEAR(wall_friction_point(*g, length, h), 0.25, kOverlapRoundOff);
  h.anchor_s = 0.6;
  EXPECT_DOUBLE_EQ(wall_friction_point(*g, length, h), 0.6);
  // The other way round: node 0 in, the contact covers s in [0, 0.75].
  const auto g0 = plane_contact(element(0.0, 0.0, 3e-8, -1e-8), kR, kFloor);
  ASSERT_TRUE(g0.has_value());
  h.anchor_s = 0.9;
  EXPECT_NEAR(wall_friction_point(*g0, length, h), 0.75, kOverlapRoundOff);
}

TEST(WallFrictionPoint, WallEndContactActsAtItsEnd) {
  // Tilted beyond wall_parallel_angle (0.02 rad): Eq. 23 at the deeper end.
  const Segment a{Vector3d(0.0, 0.0, kR - 1e-7), Vector3d(kLb, 0.0, kR + 0.1 * kLb)};
  const auto g = plane_contact(a, kR, kFloor);
  ASSERT_TRUE(g.has_value());
  ASSERT_EQ(g->type, ContactType::wall_end);
  ContactHistory h;
  h.stiffness = 20.0;
  h.anchor_s = 0.5;
  EXPECT_DOUBLE_EQ(wall_friction_point(*g, kLb, h), 0.0);
}

TEST(WallFrictionPoint, KernelReturnsTheTangentialPartOfItsForce) {
  const auto g = plane_contact(element(0.0, 0.0, 1e-8, 3e-8), kR, kFloor);
  ASSERT_TRUE(g.has_value());
  ContactHistory h;
  const auto res =
      evaluate_contact(*g, wall_params(0.6), kR, 2.5e-5, Vector3d(1e-3, 2e-4, -1e-4), 1e-5, h);
  EXPECT_DOUBLE_EQ(res.tangential.dot(g->normal), 0.0);
  EXPECT_LT((res.force_on_a - res.normal_force * g->normal - res.tangential).norm(),
            kSplitRoundOff * res.force_on_a.norm());
}

}  // namespace
}  // namespace fiberdem::contact
