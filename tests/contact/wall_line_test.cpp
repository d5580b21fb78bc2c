// The flat-wall contact of contact/wall_line.hpp (Eqs. 22-23 from one
// energy U(p0, p1)). References: Eq. 22 and Eq. 23 written out here from the
// paper; the stored energy against an independent adaptive quadrature of the
// node forces' work along paths (from no contact, and across full <->
// partial); -dU/dp = f by central differences.
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include <gtest/gtest.h>

#include "contact/wall_line.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

constexpr double r = 1.2e-3;
constexpr double l0 = 5.76e-3;  // paper element (60 mm tip to tip, 11 nodes)
const double e_wall = wall_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
const WallLineParams params{r, e_wall, 2.5, l0, 0.02};

// Element of rest length l0 along x with node overlaps p0, p1 on the plane z = 0.
Segment element(double p0, double p1, double length = l0) {
  return Segment{Vector3d(0.0, 0.0, r - p0), Vector3d(length, 0.0, r - p1)};
}
const Plane floor_plane{Vector3d::Zero(), Vector3d::UnitZ()};

// dU/dp0, dU/dp1 (the z-forces on the nodes).
std::array<double, 2> forces(double p0, double p1) {
  const auto c = plane_line_contact(element(p0, p1), floor_plane, params);
  if (!c) return {0.0, 0.0};
  return {c->elastic.f0.z(), c->elastic.f1.z()};
}

// Eq. 22 written out: F = kappa pi E* L delta / (1.8864 + ln(L / (2 b))), b = 2 sqrt(r delta).
double eq22(double delta, double length) {
  return 2.5 * std::numbers::pi * e_wall * length * delta /
         (1.8864 + std::log(length / (4.0 * std::sqrt(r * delta))));
}
// Eq. 23: F = 4/3 sqrt(r) E* delta^1.5.
double eq23(double delta) { return 4.0 / 3.0 * std::sqrt(r) * e_wall * std::pow(delta, 1.5); }

// Adaptive Simpson with Richardson term.
double simpson(const std::function<double(double)>& f, double a, double fa, double m, double fm,
               double b, double fb, double whole, double tol, int depth) {
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double diff = left + right - whole;
  if (depth <= 0 || std::abs(diff) <= 15.0 * tol) return left + right + diff / 15.0;
  return simpson(f, a, fa, lm, flm, m, fm, left, 0.5 * tol, depth - 1) +
         simpson(f, m, fm, rm, frm, b, fb, right, 0.5 * tol, depth - 1);
}
double integrate(const std::function<double(double)>& f, double a, double b, double tol) {
  // Panels so that kinks of the integrand's derivatives fall near panel ends.
  constexpr int panels = 64;
  double sum = 0.0;
  for (int k = 0; k < panels; ++k) {
    const double x0 = a + (b - a) * k / panels, x1 = a + (b - a) * (k + 1) / panels;
    const double xm = 0.5 * (x0 + x1);
    const double f0 = f(x0), fm = f(xm), f1 = f(x1);
    sum += simpson(f, x0, f0, xm, fm, x1, f1, (x1 - x0) / 6.0 * (f0 + 4.0 * fm + f1), tol / panels,
                   40);
  }
  return sum;
}

// Uniform-profile force vs Eq. 22 with L = L0: both laws evaluate the same
// closed form, so round-off only (1e-12 relative).
constexpr double kClosedFormTol = 1e-12;
// The end contact's energy is 2/5 F p1 of Eq. 23: the same 1e-12 (a
// closed form against a closed form).
constexpr double kEq23EnergyTol = 1e-12;

TEST(WallLine, UniformProfileIsEquation22) {
  for (double d : {1e-9, 5e-9, 1e-7, 1e-6, 3e-5, 2e-4}) {
    // The overlap the contact sees from the node height r - d (exact
    // floating-point operations: r - (r - d)).
    const double delta = r - (r - d);
    const auto c = plane_line_contact(element(d, d), floor_plane, params);
    ASSERT_TRUE(c.has_value());
    const double f = eq22(delta, l0);
    EXPECT_NEAR(c->nf.force, f, kClosedFormTol * f) << delta;
    EXPECT_NEAR(c->elastic.f0.z(), 0.5 * f, kClosedFormTol * f) << delta;
    EXPECT_NEAR(c->elastic.f1.z(), 0.5 * f, kClosedFormTol * f) << delta;
    EXPECT_EQ(c->g.type, ContactType::wall_parallel);
    EXPECT_TRUE(c->g.spans_element);
    EXPECT_DOUBLE_EQ(c->g.s, 0.5);
    EXPECT_DOUBLE_EQ(c->g.delta, delta);
    EXPECT_EQ(c->elastic.m0.norm() + c->elastic.m1.norm(), 0.0);
  }
}

TEST(WallLine, UniformProfileUsesTheRestLengthNotTheStretchedOne) {
  // L0 is a constant of the element, so U depends on p0, p1 only.
  const double delta = 1e-6;
  const auto c = plane_line_contact(element(delta, delta, 1.001 * l0), floor_plane, params);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->nf.force, eq22(delta, l0), kClosedFormTol * eq22(delta, l0));
}

TEST(WallLine, TiltedBeyondTheBandIsEquation23AtTheDeeperEnd) {
  // |p0 - p1| / L0 = 0.05 > sin(0.04): Eq. 23 at node 1 only.
  const double p1 = 20e-6, p0 = p1 - 0.05 * l0;
  const auto c = plane_line_contact(element(p0, p1), floor_plane, params);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->g.type, ContactType::wall_end);
  EXPECT_EQ(c->g.s, 1.0);
  EXPECT_EQ(c->elastic.f0.z(), 0.0);
  EXPECT_NEAR(c->elastic.f1.z(), eq23(p1), kClosedFormTol * eq23(p1));
  EXPECT_NEAR(wall_line_energy(p0, p1, params), 0.4 * eq23(p1) * p1,
              kEq23EnergyTol * eq23(p1) * p1);
}

TEST(WallLine, NoContactWhenNeitherEndPenetrates) {
  EXPECT_FALSE(plane_line_contact(element(-1e-9, 0.0), floor_plane, params).has_value());
  EXPECT_EQ(wall_line_energy(-1e-9, 0.0, params), 0.0);
}

// Stored energy vs the work of the node forces: from no contact along the
// ray t (P0, P1), t in [0, 1] (U(0, 0) = 0), and along p1 from a partial to a
// full contact at fixed p0 (stations entering one after the other).
// Adaptive quadrature to 1e-11 of the energy; 1e-8 leaves room.
constexpr double kWorkTol = 1e-8;

TEST(WallLine, StoredEnergyIsTheWorkFromNoContact) {
  const std::array<std::array<double, 2>, 6> targets = {{{2e-6, 2e-6},
                                                         {3e-6, 1e-6},
                                                         {3e-6, -2e-6},
                                                         {5e-9, -3e-9},
                                                         {200e-6, 20e-6},     // band
                                                         {300e-6, -50e-6}}};  // band, partial
  for (const auto& pt : targets) {
    const double u = wall_line_energy(pt[0], pt[1], params);
    const auto power = [&](double t) {
      const auto f = forces(t * pt[0], t * pt[1]);
      return f[0] * pt[0] + f[1] * pt[1];
    };
    const double w = integrate(power, 0.0, 1.0, 1e-11 * u);
    EXPECT_NEAR(w, u, kWorkTol * u) << pt[0] << " " << pt[1];
  }
}

TEST(WallLine, StoredEnergyChangeIsTheWorkAcrossFullAndPartial) {
  for (const auto& path : {std::array<double, 3>{2e-6, -3e-6, 2e-6},         // line
                           std::array<double, 3>{250e-6, -60e-6, 60e-6}}) {  // band
    const double p0 = path[0];
    const double du = wall_line_energy(p0, path[2], params) - wall_line_energy(p0, path[1], params);
    const double w =
        integrate([&](double p1) { return forces(p0, p1)[1]; }, path[1], path[2], 1e-11 * du);
    EXPECT_NEAR(w, du, kWorkTol * std::abs(du)) << p0;
  }
}

// -dU/dp by central differences: step 1e-5 of the overlap scale, error
// O(h^2) ~ 1e-10 relative plus round-off 1e-16 / 1e-5; 1e-6 leaves room.
constexpr double kGradientTol = 1e-6;
// Continuity at partial <-> full: eps / p0 = 5e-8, so changes of that order
// and nothing of order 1: 1e-6 (docs/verification.md, "continuity 1e-6").
constexpr double kContinuityTol = 1e-6;

TEST(WallLine, NodeForcesAreTheGradientOfTheEnergy) {
  for (const auto& pt : {std::array<double, 2>{2e-6, 1.5e-6}, std::array<double, 2>{3e-6, -1e-6},
                         std::array<double, 2>{-1e-6, 4e-6}, std::array<double, 2>{180e-6, 20e-6},
                         std::array<double, 2>{20e-6, 200e-6}}) {
    const double scale = std::max(std::abs(pt[0]), std::abs(pt[1]));
    const double h = 1e-5 * scale;
    const auto f = forces(pt[0], pt[1]);
    const double g0 =
        (wall_line_energy(pt[0] + h, pt[1], params) - wall_line_energy(pt[0] - h, pt[1], params)) /
        (2.0 * h);
    const double g1 =
        (wall_line_energy(pt[0], pt[1] + h, params) - wall_line_energy(pt[0], pt[1] - h, params)) /
        (2.0 * h);
    const double fs = std::abs(f[0]) + std::abs(f[1]);
    EXPECT_NEAR(f[0], g0, kGradientTol * fs) << pt[0] << " " << pt[1];
    EXPECT_NEAR(f[1], g1, kGradientTol * fs) << pt[0] << " " << pt[1];
  }
}

TEST(WallLine, ForceIsContinuousWhereTheShallowEndLeaves) {
  // p1 from +eps to -eps at p0 = 2 um: the force changes by O(eps) (the
  // station at node 1 carries F_22(p1) -> 0), the resultant's place too.
  const double p0 = 2e-6, eps = 1e-13;
  const auto in = plane_line_contact(element(p0, eps), floor_plane, params);
  const auto out = plane_line_contact(element(p0, -eps), floor_plane, params);
  ASSERT_TRUE(in && out);
  EXPECT_TRUE(in->g.spans_element);
  EXPECT_FALSE(out->g.spans_element);
  // eps / p0 = 5e-8: changes of that order, nothing of order 1.
  EXPECT_NEAR(in->nf.force, out->nf.force, kContinuityTol * in->nf.force);
  EXPECT_NEAR(in->g.s, out->g.s, kContinuityTol);
  EXPECT_NEAR(in->g.delta, out->g.delta, 2.0 * eps);
}


// Stiffness of the contact: the largest eigenvalue of the Hessian
// d2U/dp_j dp_k (central differences of the node forces, which are the exact
// gradient: NodeForcesAreTheGradientOfTheEnergy) against the Eq. 22 normal
// stiffness dF_22/d(delta) at the same (deeper) overlap with L = L0, written
// out here from eq22. An explicit step that is stable for the Eq. 22 contact
// stays stable if no tilt adds more than a few times that stiffness
// (docs/stability.md, "Flat-wall contact stiffness"). Grid: deep overlaps
// 1e-3 r .. 0.5 r, tilts |p0 - p1| / L0 from 0 through the blend band to
// past its end (partial contacts included), both orientations.
double eq22_stiffness(double delta) {
  const double h = 1e-6 * delta;
  return (eq22(delta + h, l0) - eq22(delta - h, l0)) / (2.0 * h);
}
// The two eigenvalues of the symmetrised Hessian, largest first.
std::array<double, 2> hessian_eigenvalues(double p0, double p1, double h) {
  const auto fp0 = forces(p0 + h, p1), fm0 = forces(p0 - h, p1);
  const auto fp1 = forces(p0, p1 + h), fm1 = forces(p0, p1 - h);
  const double k00 = (fp0[0] - fm0[0]) / (2.0 * h), k11 = (fp1[1] - fm1[1]) / (2.0 * h);
  const double k01 = 0.5 * ((fp1[0] - fm1[0]) + (fp0[1] - fm0[1])) / (2.0 * h);
  const double m = 0.5 * (k00 + k11), q = 0.5 * (k00 - k11);
  const double rad = std::sqrt(q * q + k01 * k01);
  return {m + rad, m - rad};
}
// Stated bound: 4 x the Eq. 22 normal stiffness (the uniform profile's own
// largest eigenvalue is k_22 / 2: the trapezoid's [1/3 1/6; 1/6 1/3] k_22).
constexpr double kStiffnessBound = 4.0;
// The grid is not vacuous: it reaches the uniform profile's k22 / 2.
constexpr double kMinReachedStiffness = 0.3;

TEST(WallLine, StiffnessStaysWithinAFewTimesTheNormalStiffness) {
  const double u_end_band = 0.2;  // past the band's end for every overlap
  double worst = 0.0;
  for (double frac : {1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.2, 0.3, 0.5}) {
    const double pd = frac * r;
    const double k22 = eq22_stiffness(pd);
    double hi = 0.0, lo = 0.0, u_hi = 0.0, u_lo = 0.0;
    for (int i = 0; i <= 2000; ++i) {
      const double u = u_end_band * i / 2000.0;
      for (const bool deep0 : {true, false}) {
        const double ps = pd - u * l0;
        const double p0 = deep0 ? pd : ps, p1 = deep0 ? ps : pd;
        const auto ev = hessian_eigenvalues(p0, p1, 1e-4 * pd);
        if (ev[0] / k22 > hi) {
          hi = ev[0] / k22;
          u_hi = u;
        }
        if (ev[1] / k22 < lo) {
          lo = ev[1] / k22;
          u_lo = u;
        }
      }
    }
    std::printf("p_deep/r %-6g  eig(H)/k22: max %-9.4g (u %.4f)  min %-9.4g (u %.4f)\n", frac, hi,
                u_hi, lo, u_lo);
    // Neither a stiffer spring nor a softening one of more than the bound.
    EXPECT_LE(hi, kStiffnessBound) << "p_deep/r " << frac << " u " << u_hi;
    EXPECT_GE(lo, -kStiffnessBound) << "p_deep/r " << frac << " u " << u_lo;
    worst = std::max(worst, hi);
  }
  EXPECT_GT(worst, kMinReachedStiffness);  // the grid reaches the uniform profile's k22/2
}

}  // namespace
}  // namespace fiberdem::contact
