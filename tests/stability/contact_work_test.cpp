// Is the frictionless wall contact force a conservative field? The work of
// the node forces of one element against a plane around a closed loop of
// node heights must vanish (a conservative force is the gradient of a
// potential; a non-zero loop work is energy a vibrating fiber can gain every
// cycle). Independent reference: the loop work of any gradient field is 0.
//
// The element: two nodes at heights h0, h1 above the plane (penetrations
// p = r - h), no friction, no damping. The node forces come from
// plane_contact -> evaluate_contact -> distribute, exactly as in the engine.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "fiberdem/contact/contact.hpp"
#include "stability_scenes.hpp"

namespace fiberdem::stab {
namespace {

using Eigen::Vector3d;

constexpr double kLb = (kL - 2.0 * kR) / 10.0;  // paper element, 5.76 mm

// z-forces on node 0 and node 1 at penetrations (p0, p1).
std::array<double, 2> node_forces(double p0, double p1) {
  const contact::Segment seg{Vector3d(0.0, 0.0, kR - p0), Vector3d(kLb, 0.0, kR - p1)};
  const auto g = contact::plane_contact(seg, kR, contact::Plane{Vector3d::Zero(), Vector3d::UnitZ()});
  if (!g) return {0.0, 0.0};
  contact::PairParams p;
  p.e_star = contact::wall_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  p.g_star = contact::shear_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  p.mu = 0.0;
  p.beta_c = 0.0;
  contact::ContactHistory h;
  const auto res = contact::evaluate_contact(*g, p, kR, 1e-4, Vector3d::Zero(), 1e-6, h);
  const auto l = contact::distribute(seg, g->s, g->point, res.force_on_a);
  return {l.f0.z(), l.f1.z()};
}

// Work done BY the contact on the nodes around the rectangle
// (a0, b0) -> (a1, b0) -> (a1, b1) -> (a0, b1) -> (a0, b0) in (p0, p1),
// midpoint rule with n steps per side. dh = -dp.
double loop_work(double a0, double a1, double b0, double b1, int n = 4000) {
  const std::array<std::array<double, 4>, 4> sides = {{{a0, b0, a1, b0},
                                                       {a1, b0, a1, b1},
                                                       {a1, b1, a0, b1},
                                                       {a0, b1, a0, b0}}};
  double w = 0.0;
  for (const auto& s : sides) {
    const double d0 = (s[2] - s[0]) / n, d1 = (s[3] - s[1]) / n;
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n;
      const auto f = node_forces(s[0] + t * (s[2] - s[0]), s[1] + t * (s[3] - s[1]));
      w += -(f[0] * d0 + f[1] * d1);
    }
  }
  return w;
}

// The scale of the work: force at the deepest corner times the loop's side.
double work_scale(double a1, double b1, double side) {
  const auto f = node_forces(a1, b1);
  return (std::abs(f[0]) + std::abs(f[1])) * side;
}

// Midpoint-rule error of a smooth field with 4000 steps per side: ~1e-7 of
// the scale; 1e-4 leaves room and still detects a non-conservative field.
constexpr double kLoopTolerance = 1e-4;

TEST(WallContactWork, LoopWithBothEndsInsideDoesNoWork) {
  // Both ends penetrate (wall_parallel over the whole element).
  const double a0 = 1e-6, a1 = 3e-6, b0 = 1e-6, b1 = 3e-6;
  const double w = loop_work(a0, a1, b0, b1);
  const double scale = work_scale(a1, b1, a1 - a0);
  RecordProperty("loop_work_over_scale", fmt(w / scale));
  EXPECT_LT(std::abs(w), kLoopTolerance * scale) << "loop work " << w << " J, scale " << scale << " J";
}

TEST(WallContactWork, DISABLED_LoopWithOneEndInsideDoesNoWork) {
  // Exposes a model bug (dem/src/contact, partial line contact of
  // docs/contact.md): with one end in (p0 > 0 > p1) Eq. 22 acts over the
  // penetrating part L_c = L p0 / (p0 - p1) at the mean overlap p0 / 2, with
  // the resultant at the MIDDLE of that part. A linear line law integrated
  // over the triangular penetration profile has the same resultant but at
  // its CENTROID, L_c / 3 from the deep end; at the middle the node forces
  // are not the gradient of any potential (mixed partials differ by
  // c L p0^2 / (4 (p0 - p1)^2)), so the loop work is not zero. Measured: the
  // loop below does -2.16e-8 J = -15.6 % of the scale (run the other way
  // round it gives the element +2.16e-8 J per cycle), and a fiber pressed on
  // the floor without friction gains energy steadily
  // (DISABLED_PressedFiberOnFrictionlessFloorKeepsItsEnergy). Fix: put the
  // resultant at the centroid of the penetration profile (for both ends in,
  // the trapezoid's centroid) and keep the magnitude.
  const double a0 = 1e-6, a1 = 3e-6, b0 = -3e-6, b1 = -1e-6;
  const double w = loop_work(a0, a1, b0, b1);
  const double scale = work_scale(a1, b1, a1 - a0);
  RecordProperty("loop_work_over_scale", fmt(w / scale));
  EXPECT_LT(std::abs(w), kLoopTolerance * scale) << "loop work " << w << " J, scale " << scale << " J";
}

}  // namespace
}  // namespace fiberdem::stab
