// Nearly parallel fiber pairs from one energy (contact/fiber_line.hpp; issue
// 16, docs/stability.md finding 2). References: Eq. 18 and the stored energy
// of normal_energy.hpp (itself tested against quadrature), central
// differences of the energy, the loop work of a gradient (zero), and the
// Eq. 18 stiffness for the blend band's bound.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdlib>

#include "contact/fiber_line.hpp"
#include "contact/normal_energy.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

constexpr double kR = 1.2e-3, kL = 5.76e-3;
// Tolerances (docs/verification.md, "Nearly parallel fiber pairs from one
// energy"): aligned pairs are Eq. 18 and its energy to 1e-9 relative;
// overlaps near 1e-9 m get a 1e-18 m floor (round-off of 2 r - |a - b| at mm
// scale is ~5e-19).
constexpr double kEq18Agreement = 1e-9;
constexpr double kOverlapFloor = 1e-18;
// Node forces against central differences of U (h = 1e-10 m): 1e-5 of the
// largest node force (FD truncation and cancellation at these overlaps).
constexpr double kGradientTolerance = 1e-5;
// The four node forces sum to zero by construction: 1e-8 of the largest.
constexpr double kThirdLawTolerance = 1e-8;
// Loop work of a gradient is zero: the midpoint rule leaves 1e-4 of the
// energy scale.
constexpr double kLoopWorkTolerance = 1e-4;
// Hessian in the blend band: |eigenvalue| <= 4 k_18 (measured 2.6 k_18).
constexpr double kHessianBound = 4.0;
// Where the point law changes type the node forces stay within 4x the
// point law's force (measured 4.08 N vs 4.45 N; 17,292 N before the fix).
constexpr double kTypeChangeForceBound = 4.0;

FiberLineParams params() {
  FiberLineParams p;
  p.ra = p.rb = kR;
  p.e_star = 2.0 * 6.35e6 / (1.0 - 0.09);
  p.rest_length = kL;
  return p;
}

// b above a (along x), shifted by sx, tilted by tilt in the x-z plane about
// its start, twisted by yaw about z; overlap delta at b's start.
Segment seg_b(double delta, double sx, double tilt, double yaw = 0.0, double len = kL) {
  const Vector3d d(std::cos(tilt) * std::cos(yaw), std::cos(tilt) * std::sin(yaw), std::sin(tilt));
  const Vector3d p0(sx, 0.0, 2 * kR - delta);
  return {p0, p0 + len * d};
}
const Segment kA{Vector3d::Zero(), Vector3d(kL, 0, 0)};

// b crossing a 0.3 mm off a's middle at the angle yaw, overlap delta (at
// s = t the skewed L_c of the point part has a kink, min(s L_a, t L_b): its
// energy is only C0 there).
Segment crossing(double delta, double yaw) {
  const Vector3d c(kL / 2 + 3e-4, 0, 2 * kR - delta), d(std::cos(yaw), std::sin(yaw), 0);
  return {c - 0.5 * kL * d, c + 0.5 * kL * d};
}

std::array<Vector3d, 4> fd_forces(const Segment& a, const Segment& b, const FiberLineParams& p,
                                  double h) {
  std::array<Vector3d, 4> f;
  for (int n = 0; n < 4; ++n)
    for (int k = 0; k < 3; ++k) {
      Segment ap = a, am = a, bp = b, bm = b;
      Vector3d& xp = n == 0 ? ap.p0 : n == 1 ? ap.p1 : n == 2 ? bp.p0 : bp.p1;
      Vector3d& xm = n == 0 ? am.p0 : n == 1 ? am.p1 : n == 2 ? bm.p0 : bm.p1;
      xp[k] += h;
      xm[k] -= h;
      f[static_cast<std::size_t>(n)][k] =
          -(fiber_line_energy(ap, bp, p, true) - fiber_line_energy(am, bm, p, true)) / (2 * h);
    }
  return f;
}

TEST(FiberLine, AlignedEqualElementsAreEquation18) {
  const FiberLineParams p = params();
  for (double delta : {1e-9, 1e-7, 1e-5, 1e-4}) {
    const Segment b = seg_b(delta, 0.0, 0.0);
    ASSERT_EQ(fiber_line_share(kA, b, p), 1.0);
    const auto c = fiber_line_contact(kA, b, p, true);
    ASSERT_TRUE(c.has_value());
    const double r = kR;
    const double f18 = parallel_cylinders<double>(r, p.e_star, delta, kL, 2.5, 0.974).force;
    const double e18 = parallel_cylinders_energy<double>(r, p.e_star, delta, kL, 2.5, 0.974);
    EXPECT_NEAR(c->nf.force, f18, kEq18Agreement * f18) << delta;
    EXPECT_NEAR(c->energy, e18, kEq18Agreement * e18) << delta;
    EXPECT_NEAR(c->g.s, 0.5, kEq18Agreement);
    EXPECT_NEAR(c->g.delta, delta, kEq18Agreement * delta + kOverlapFloor);
    EXPECT_EQ(c->g.type, ContactType::cylinder_parallel);
  }
}

TEST(FiberLine, CrossedPairsKeepThePointLaw) {
  const FiberLineParams p = params();
  for (double yaw : {0.05, 0.3, 0.7853981633974483, 1.5707963267948966}) {
    // b crossing a's middle at yaw.
    const Vector3d c(kL / 2, 0, 2 * kR - 1e-5), d(std::cos(yaw), std::sin(yaw), 0);
    const Segment b{c - 0.5 * kL * d, c + 0.5 * kL * d};
    EXPECT_EQ(fiber_line_share(kA, b, p), 0.0) << yaw;
    EXPECT_FALSE(fiber_line_contact(kA, b, p, true).has_value());
  }
  // End to end on one axis: no axial overlap, the hemispheres' Eq. 16.
  const Segment b{Vector3d(kL + 2 * kR - 1e-5, 0, 0), Vector3d(2 * kL + 2 * kR, 0, 0)};
  EXPECT_EQ(fiber_line_share(kA, b, p), 0.0);
}

TEST(FiberLine, NodeForcesAreMinusTheGradient) {
  const FiberLineParams p = params();
  // full, partial (b's start out), half overlap, blend band (yaw; b's end
  // hemisphere on a's side: one point law throughout the stencil), short
  // axial overlap, both
  const Segment cases[] = {seg_b(2e-6, 0.0, 0.0),        seg_b(-1e-6, 0.0, -0.001),
                           seg_b(1e-6, 0.5 * kL, 0.0),   crossing(3e-6, 0.03),
                           crossing(3e-6, 0.025), seg_b(2e-6, kL - 1.0e-3, 0.0),
                           seg_b(4e-6, 0.2 * kL, -0.0005, 0.035)};
  for (const Segment& b : cases) {
    const auto c = fiber_line_contact(kA, b, p, true);
    ASSERT_TRUE(c.has_value());
    const auto fd = fd_forces(kA, b, p, 1e-10);
    double scale = 0.0;
    for (const auto& v : c->f) scale = std::max(scale, v.norm());
    for (int n = 0; n < 4; ++n) {
      if (std::getenv("FL_DEBUG"))
        std::printf("share %g node %d df %g\n", c->share, n,
                    (c->f[static_cast<std::size_t>(n)] - fd[static_cast<std::size_t>(n)]).norm() / scale);
      EXPECT_LT((c->f[static_cast<std::size_t>(n)] - fd[static_cast<std::size_t>(n)]).norm(),
                kGradientTolerance * scale)
          << "node " << n << " share " << c->share;
    }
    // Newton's third law: the four node forces sum to zero.
    EXPECT_LT((c->f[0] + c->f[1] + c->f[2] + c->f[3]).norm(), kThirdLawTolerance * scale);
  }
}

// The work of the node forces around a closed loop of b's pose (overlap,
// shift along a, tilt, yaw) is zero for a gradient: midpoint rule along the
// four legs of a box, through full <-> partial contact and through the
// blend band.
double loop_work(double d_lo, double d_hi, double x_lo, double x_hi, double yaw_lo, double yaw_hi,
                 double tilt, double* scale) {
  const FiberLineParams p = params();
  const auto pose = [&](double u) {  // u in [0, 4]: the box's perimeter, 4 = 0
    if (u >= 4.0) u = 0.0;
    double d, x, yaw;
    const double f = u - std::floor(u);
    switch (static_cast<int>(u)) {
      case 0: d = d_lo + f * (d_hi - d_lo), x = x_lo, yaw = yaw_lo; break;
      case 1: d = d_hi, x = x_lo + f * (x_hi - x_lo), yaw = yaw_lo + f * (yaw_hi - yaw_lo); break;
      case 2: d = d_hi - f * (d_hi - d_lo), x = x_hi, yaw = yaw_hi; break;
      default: d = d_lo, x = x_hi - f * (x_hi - x_lo), yaw = yaw_hi - f * (yaw_hi - yaw_lo);
    }
    if (tilt < 0.0) {  // a crossing (side to side throughout), moved by x along a
      Segment b = crossing(d, yaw);
      b.p0.x() += x;
      b.p1.x() += x;
      return b;
    }
    return seg_b(d, x, tilt, yaw);
  };
  const int n = 20000;
  double w = 0.0;
  *scale = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u0 = 4.0 * i / n, u1 = 4.0 * (i + 1) / n;
    const Segment b0 = pose(u0), b1 = pose(u1), bm = pose(0.5 * (u0 + u1));
    const auto c = fiber_line_contact(kA, bm, p, true);
    if (!c) continue;
    w += c->f[2].dot(b1.p0 - b0.p0) + c->f[3].dot(b1.p1 - b0.p1);
    *scale = std::max(*scale, c->energy);
  }
  return w;
}

TEST(FiberLine, ClosedLoopOfRelativeMotionsDoesNoWork) {
  double scale = 0.0;
  // Full <-> partial (b's far end lifts out: tilt 0.002 rad over 5.76 mm = 11.5 um).
  double w = loop_work(-5e-6, 8e-6, 0.0, 2e-3, 0.0, 0.004, 0.002, &scale);
  EXPECT_LT(std::abs(w), kLoopWorkTolerance * scale) << w << " of " << scale;
  // A crossing through the blend band in yaw (0.015 .. 0.038 rad: lambda > 0
  // throughout; at lambda = 0 the point force F n of Eq. 21 is not the
  // gradient of its theta-dependent energy, as before), moved 1 mm
  // along a. (A loop in which the point part changes type, e.g. b's end
  // hemisphere passing onto a's side, is not conservative: the point laws
  // jump at type changes, paper Section 3; in the band by (1 - lambda) of it.)
  w = loop_work(1e-6, 6e-6, 0.0, 1e-3, 0.015, 0.038, -1.0, &scale);
  EXPECT_LT(std::abs(w), kLoopWorkTolerance * scale) << w << " of " << scale;
}

// The blend band's couple must not make the contact much stiffer than Eq. 18
// (the flat wall's fixed band reached 72 x): the Hessian of U in b's six
// coordinates (central differences of the node forces), its extreme
// eigenvalues against k_18 = dF_18/d(delta), over yaws through the band.
TEST(FiberLine, StiffnessStaysBoundedInTheBlendBand) {
  const FiberLineParams p = params();
  double worst = 0.0;
  for (double delta_r : {1e-3, 1e-2, 0.1, 0.3}) {
    const double delta = delta_r * kR;
    const double k18 = parallel_cylinders<double>(kR, p.e_star, delta, kL, 2.5, 0.974).stiffness;
    for (int i = 0; i <= 200; ++i) {
      const double yaw = 0.01 + 0.2 * i / 200.0;
      // b crossing a 0.3 mm off a's middle (at s = t the skewed L_c of the
      // point part has a kink, min(s L_a, t L_b): its energy is only C0 there).
      const Vector3d c(kL / 2 + 3e-4, 0, 2 * kR - delta), d(std::cos(yaw), std::sin(yaw), 0);
      const Segment b{c - 0.5 * kL * d, c + 0.5 * kL * d};
      if (!(fiber_line_share(kA, b, p) > 0.0)) continue;
      const double h = 1e-4 * delta;
      Eigen::Matrix<double, 6, 6> hess;
      for (int j = 0; j < 6; ++j) {
        Segment bp = b, bm = b;
        (j < 3 ? bp.p0 : bp.p1)[j % 3] += h;
        (j < 3 ? bm.p0 : bm.p1)[j % 3] -= h;
        const auto cp = fiber_line_contact(kA, bp, p, true), cm = fiber_line_contact(kA, bm, p, true);
        ASSERT_TRUE(cp && cm);
        Eigen::Matrix<double, 6, 1> fp, fm;
        fp << cp->f[2], cp->f[3];
        fm << cm->f[2], cm->f[3];
        hess.col(j) = -(fp - fm) / (2 * h);
      }
      const Eigen::Matrix<double, 6, 6> sym = 0.5 * (hess + hess.transpose());
      const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(sym).eigenvalues();
      worst = std::max({worst, ev.maxCoeff() / k18, -ev.minCoeff() / k18});
    }
  }
  RecordProperty("max_abs_eigenvalue_over_k18", std::to_string(worst));
  std::printf("largest |eigenvalue| / k_18 in the band: %.3g\n", worst);
  EXPECT_LT(worst, kHessianBound);
}

// The pair that made the demo's quick compression go non-finite with
// contact.parallel_line_energy (t = 1.365 s; step 77,526 of the run from the
// demo's pour: elements 2019 and 2459, delta 0.054 r, theta 0.0595 rad,
// lambda 0.015, |F| 5015 N where the laws give ~5 N): the closest points of
// b's crossing sit at a's free end, so within the central differences' step
// h = 1e-4 p the point law changes type (Eq. 21 on a's cylinder, Eq. 17 on
// its end hemisphere, 36 x less energy) and the difference was the jump /
// 2h. Swept through the switch (+-1e-8 m, h = 6.5e-9 m): the node forces
// must stay of the size of the laws' (the gradient of U on either side).
TEST(FiberLine, NodeForcesStayBoundedWhereThePointLawChangesType) {
  FiberLineParams p = params();
  p.ends = FreeEnds{false, true, false, true};  // a1 and b1 free fiber ends
  const double delta = 0.054 * kR, yaw = 0.0595;
  const double r = kR;
  double worst = 0.0, scale = 0.0;
  bool skewed = false, end = false;
  for (int i = -40; i <= 40; ++i) {
    const Vector3d c(kL + i * 2.5e-10, 0, 2 * kR - delta), d(std::cos(yaw), std::sin(yaw), 0);
    const Segment b{c - 0.5 * kL * d, c + 0.5 * kL * d};
    const double lam = fiber_line_share(kA, b, p);
    ASSERT_GT(lam, 0.0);
    ASSERT_LT(lam, 1.0);
    const auto g = fiber_point_contact(kA, b, p);
    ASSERT_TRUE(g);
    skewed = skewed || g->type == ContactType::cylinder_skewed;
    end = end || g->type == ContactType::hemisphere_cylinder;
    scale = std::max(scale, normal_force<double>(g->type, p.law, r, p.e_star, g->delta, g->theta,
                                                 g->contact_length)
                                .force);
    const auto lc = fiber_line_contact(kA, b, p, true);
    ASSERT_TRUE(lc);
    for (const Vector3d& f : lc->f) worst = std::max(worst, f.norm());
  }
  EXPECT_TRUE(skewed && end) << "the sweep must cross the type change";
  RecordProperty("max_node_force_over_law", std::to_string(worst / scale));
  std::printf("type change: largest node force %.4g N, point law %.4g N\n", worst, scale);
  EXPECT_LT(worst, kTypeChangeForceBound * scale);
}

}  // namespace
}  // namespace fiberdem::contact
