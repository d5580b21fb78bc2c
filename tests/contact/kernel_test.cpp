// Contact kernel: damping (Eq. 27), clamping, Coulomb (Eq. 24), Mindlin
// (Eqs. 25, 26, 28), history rotation, and force = -dE/dx for the
// conservative part.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contact/kernel.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;
constexpr double pi = std::numbers::pi;
constexpr double r = 1.2e-3;
constexpr double e_c = 6.35e6;
constexpr double nu = 0.3;
constexpr double m_eff = 2.5e-5;  // kg, half an element mass of the paper's fiber
constexpr double dt = 6e-6;
// Products of a few doubles: relative round-off ~1e-15.
constexpr double rel = 1e-12;
// Against the Python values printed to 16 digits (G* = 7.2e5 Pa, K_t = 1.4e3
// N/m): 1e-9 absolute is 1e-15 .. 1e-12 relative, the reference's own digits.
constexpr double kPythonDigits = 1e-9;
// A unit direction from a normalisation: O(1), a few ulps.
constexpr double kUnitRoundOff = 1e-14;
// The sticking spring against the test's K_t (from G* printed to 16 digits,
// ~1e-16 relative) times the summed steps: the kernel adds up to 81
// increments K_t v dt, each rounded once, so at worst 81 ulps (9e-15) of the
// cap; measured 1.1e-15 (2026-12-22). 1e-14 of the cap; a 1e-13 relative
// change of K_t fails it.
constexpr double kStickingSum = 1e-14;
// Stored spring K_t v dt ~ 8e-6 N: 1e-15 N is ~1e-10 of it.
constexpr double kStoredSpringAbs = 1e-15;
// The capped total may exceed mu F_n only by the round-off of the rescaling.
constexpr double kCapRoundOff = 1e-14;
// A rotated history of |F_t| = 0.022 N keeps its magnitude and stays in the
// tangent plane: 1e-15 N, a few ulps of 0.02.
constexpr double kRotatedHistoryAbs = 1e-15;
// Force vs -dE/dx: central differences (h = 1e-8 m vs delta ~ 1e-4 m) and
// Simpson's rule leave ~1e-7 relative: 1e-6 of F_n, plus 1e-12 N for the
// components that vanish.
constexpr double kGradientRel = 1e-6;
constexpr double kGradientAbs = 1e-12;

PairParams fiber_params(TangentialModel model, double mu, double beta) {
  PairParams p;
  p.tangential = model;
  p.e_star = fiber_effective_modulus(e_c, nu);
  p.g_star = shear_effective_modulus(e_c, nu, e_c, nu);
  p.mu = mu;
  p.beta_c = beta;
  return p;
}

ContactGeometry sphere_contact(double delta, const Vector3d& normal = Vector3d::UnitZ()) {
  ContactGeometry g{};
  g.type = ContactType::hemisphere_hemisphere;
  g.delta = delta;
  g.normal = normal;
  g.point = Vector3d::Zero();
  g.s = 1.0;
  g.t = 0.0;
  g.theta = 0.0;
  g.contact_length = 0.0;
  return g;
}

// Hand formulas (paper text), independent of the library code.
double hertz16(double d) {
  return std::sqrt(2 * r) / 3 * e_c / (1 - nu * nu) * std::pow(d, 1.5);
}
double hertz16_stiffness(double d) {
  return 1.5 * std::sqrt(2 * r) / 3 * e_c / (1 - nu * nu) * std::sqrt(d);
}

TEST(Kernel, ShearModulusEq26AndMindlinStiffness) {
  // Python: G = E/(2(1+nu)), 1/G* = 2 (2-nu)/G -> G* = 718325.7918552036.
  EXPECT_NEAR(shear_effective_modulus(e_c, nu, e_c, nu), 718325.7918552036, kPythonDigits);
  EXPECT_NEAR(mindlin_stiffness(718325.7918552036, r, 1e-4), 1407.62532730074, kPythonDigits);
}

TEST(Kernel, StaticContactGivesLawForceAlongNormal) {
  const auto p = fiber_params(TangentialModel::mindlin, 0.5, 0.016);
  ContactHistory h;
  const auto res = evaluate_contact(sphere_contact(1e-4), p, r, m_eff, Vector3d::Zero(), dt, h);
  EXPECT_NEAR(res.normal_force, hertz16(1e-4), rel * hertz16(1e-4));
  EXPECT_TRUE(res.force_on_a.isApprox(Vector3d(0, 0, hertz16(1e-4)), rel));
  EXPECT_EQ(res.tangential_force, 0.0);
}

TEST(Kernel, NormalDampingEq27OpposesApproach) {
  const double beta = 0.016;
  const auto p = fiber_params(TangentialModel::coulomb, 0.0, beta);
  ContactHistory h;
  const double vn = -0.05;  // approaching
  const auto res =
      evaluate_contact(sphere_contact(1e-4), p, r, m_eff, Vector3d(0, 0, vn), dt, h);
  const double damping = -std::sqrt(5.0 / 6.0) * beta *
                         std::sqrt(2 * m_eff * hertz16_stiffness(1e-4)) * vn;
  EXPECT_GT(damping, 0.0);
  EXPECT_NEAR(res.normal_force, hertz16(1e-4) + damping, rel * res.normal_force);
}

TEST(Kernel, NetNormalForceNeverAttracts) {
  const auto p = fiber_params(TangentialModel::mindlin, 1.4, 0.5);
  ContactHistory h;
  h.tangential_force = Vector3d(1e-3, 0, 0);
  const auto res =
      evaluate_contact(sphere_contact(1e-7), p, r, m_eff, Vector3d(0.3, 0, 50.0), dt, h);
  EXPECT_EQ(res.normal_force, 0.0);
  EXPECT_EQ(res.force_on_a.z(), 0.0);
  EXPECT_EQ(res.tangential_force, 0.0);  // cap mu F_n = 0
  EXPECT_TRUE(res.force_on_a.allFinite());
  EXPECT_EQ(h.tangential_force.norm(), 0.0);
}

TEST(Kernel, CoulombZeroVelocityGivesZeroForce) {
  const auto p = fiber_params(TangentialModel::coulomb, 1.4, 0.016);
  ContactHistory h;
  for (const Vector3d& v : {Vector3d(0, 0, 0), Vector3d(0, 0, -0.01), Vector3d(1e-320, 0, 0)}) {
    const auto res = evaluate_contact(sphere_contact(1e-4), p, r, m_eff, v, dt, h);
    EXPECT_TRUE(res.force_on_a.allFinite());
    EXPECT_EQ(res.tangential_force, 0.0);
    EXPECT_EQ(res.force_on_a.x(), 0.0);
  }
}

TEST(Kernel, CoulombSlidingOpposesMotionWithMuFn) {
  const double mu = 0.6;
  const auto p = fiber_params(TangentialModel::coulomb, mu, 0.0);
  ContactHistory h;
  const Vector3d v(0.01, -0.02, 0.0);
  const auto res = evaluate_contact(sphere_contact(1e-4), p, r, m_eff, v, dt, h);
  const Vector3d ft = res.force_on_a - res.normal_force * Vector3d::UnitZ();
  EXPECT_NEAR(ft.norm(), mu * hertz16(1e-4), rel * hertz16(1e-4));
  EXPECT_NEAR(ft.normalized().dot(-v.normalized()), 1.0, kUnitRoundOff);
  EXPECT_FALSE(res.sticking);
}

TEST(Kernel, MindlinAccumulatesElasticallyThenSlidesAtCap) {
  const double mu = 0.6;
  const auto p = fiber_params(TangentialModel::mindlin, mu, 0.0);
  const double kt = 8 * 718325.7918552036 * std::sqrt(2 * r * 1e-4) / 2;  // Eq. 25 K_t
  ContactHistory h;
  const Vector3d v(0.0, 0.1, 0.0);  // 4.2e-4 N per step: the cap is reached after ~81 steps
  const double cap = mu * hertz16(1e-4);
  int steps_sticking = 0;
  for (int i = 1; i <= 200; ++i) {
    const auto res = evaluate_contact(sphere_contact(1e-4), p, r, m_eff, v, dt, h);
    const double elastic = kt * v.norm() * dt * i;
    if (elastic < cap) {
      ++steps_sticking;
      EXPECT_TRUE(res.sticking) << i;
      EXPECT_NEAR(res.force_on_a.y(), -elastic, kStickingSum * cap) << i;
    } else {
      EXPECT_FALSE(res.sticking) << i;
      EXPECT_NEAR(res.tangential_force, cap, rel * cap) << i;
      EXPECT_LT(res.force_on_a.y(), 0.0);
    }
  }
  EXPECT_GT(steps_sticking, 5);
  EXPECT_LT(steps_sticking, 200);
  // Static friction: with zero velocity the stored force stays (Coulomb would drop it).
  const auto still = evaluate_contact(sphere_contact(1e-4), p, r, m_eff, Vector3d::Zero(), dt, h);
  EXPECT_NEAR(still.tangential_force, cap, rel * cap);
}

TEST(Kernel, MindlinDampingEq28WhileStickingAndCapped) {
  const double beta = 0.016;
  const auto p = fiber_params(TangentialModel::mindlin, 1.4, beta);
  const double kt = 8 * 718325.7918552036 * std::sqrt(2 * r * 1e-4) / 2;
  ContactHistory h;
  const Vector3d v(1e-3, 0, 0);
  const auto res = evaluate_contact(sphere_contact(1e-4), p, r, m_eff, v, dt, h);
  const double want = kt * 1e-3 * dt + beta * std::sqrt(2 * m_eff * kt) * 1e-3;
  EXPECT_NEAR(res.force_on_a.x(), -want, rel * want);
  EXPECT_NEAR(h.tangential_force.x(), -kt * 1e-3 * dt, kStoredSpringAbs);  // spring only is stored
  // A large velocity: damping would exceed the cap; total capped at mu F_n.
  ContactHistory h2;
  const auto big = evaluate_contact(sphere_contact(1e-4), p, r, m_eff, Vector3d(50, 0, 0), dt, h2);
  EXPECT_LE(big.tangential_force, 1.4 * big.normal_force * (1 + kCapRoundOff));
  EXPECT_FALSE(big.sticking);
}

TEST(Kernel, MindlinHistoryRotatesIntoNewTangentPlaneKeepingMagnitude) {
  const auto p = fiber_params(TangentialModel::mindlin, 1.4, 0.0);
  ContactHistory h;
  h.tangential_force = Vector3d(0.01, 0.02, 0.0);  // tangent to the old normal z
  const Vector3d n = Eigen::AngleAxisd(0.2, Vector3d(1, 1, 0).normalized()) * Vector3d::UnitZ();
  const auto res = evaluate_contact(sphere_contact(1e-4, n), p, r, m_eff, Vector3d::Zero(), dt, h);
  const Vector3d ft = res.force_on_a - res.normal_force * n;
  EXPECT_NEAR(ft.norm(), std::hypot(0.01, 0.02), kRotatedHistoryAbs);
  EXPECT_NEAR(ft.dot(n), 0.0, kRotatedHistoryAbs);
  EXPECT_NEAR(h.tangential_force.norm(), std::hypot(0.01, 0.02), kRotatedHistoryAbs);
  EXPECT_NEAR(h.tangential_force.dot(n), 0.0, kRotatedHistoryAbs);
}

// Force = -dE/dx: translate a, take E(delta(x)) with E = integral of the law in
// delta (composite Simpson, 2000 intervals), and compare the central
// difference with the kernel's force (no damping, no friction).
double law_energy(const ContactGeometry& g, const PairParams& p, double d) {
  const int n = 2000;
  const auto f = [&](double x) {
    return normal_force<double>(g.type, p.normal, r, p.e_star, x, g.theta, g.contact_length).force;
  };
  double sum = f(0.0) + f(d);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(d * i / n);
  return sum * d / (3.0 * n);
}

TEST(Kernel, NormalForceIsMinusEnergyGradient) {
  const auto p = fiber_params(TangentialModel::coulomb, 0.0, 0.0);
  const double len = 6e-3;
  const Segment b{{0, -len / 2, 0}, {0, len / 2, 0}};
  struct Case { Segment a; const char* name; std::array<bool, 3> dirs; };
  const double z = 2 * r - 8e-5;
  const Case cases[] = {
      {{{-len / 2, 0.3e-3, z}, {len / 2, 0.3e-3, z}}, "crossing pi/2", {true, true, true}},
      {{{0.3e-3, len / 2 + 0.5e-3, 2.2e-3}, {0.3e-3 + len, len / 2 + 2.5e-3, 3.2e-3}}, "end-end",
       {true, true, true}},
      {{{0.4e-3, 1e-3, z}, {0.4e-3, 1e-3, z + len}}, "end-side", {true, true, true}},
      {{{0.3e-3, -2e-3, z}, {0.3e-3, 4e-3, z}}, "parallel (perpendicular moves)",
       {true, false, true}},
  };
  for (const Case& c : cases) {
    const auto g0 = element_contact(c.a, r, b, r);
    ASSERT_TRUE(g0) << c.name;
    ContactHistory h;
    const auto res = evaluate_contact(*g0, p, r, m_eff, Vector3d::Zero(), dt, h);
    const double hstep = 1e-8;
    for (int k = 0; k < 3; ++k) {
      if (!c.dirs[static_cast<std::size_t>(k)]) continue;
      const Vector3d e = hstep * Vector3d::Unit(k);
      const auto gp = element_contact(Segment{c.a.p0 + e, c.a.p1 + e}, r, b, r);
      const auto gm = element_contact(Segment{c.a.p0 - e, c.a.p1 - e}, r, b, r);
      ASSERT_TRUE(gp && gm);
      ASSERT_EQ(gp->type, g0->type);
      const double grad = (law_energy(*g0, p, gp->delta) - law_energy(*g0, p, gm->delta)) /
                          (2 * hstep);
      // FD (h = 1e-8 m vs delta ~ 1e-4 m) and Simpson errors: ~1e-7 relative.
      EXPECT_NEAR(res.force_on_a[k], -grad, kGradientRel * res.normal_force + kGradientAbs)
          << c.name << " dir " << k;
    }
  }
}

TEST(PairParams, ValidateNamesKeyAndRule) {
  auto p = fiber_params(TangentialModel::mindlin, 0.6, 0.016);
  EXPECT_TRUE(p.validate().empty());
  p.mu = -0.1;
  EXPECT_EQ(p.validate(), "contact.mu = -0.1: must be >= 0");
}

}  // namespace
}  // namespace fiberdem::contact
