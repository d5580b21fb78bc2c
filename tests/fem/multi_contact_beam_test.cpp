// Multi-contact beam (fem_reference/multi_contact_beam.md) on its refine-0
// mesh against independent references: Timoshenko three-point bending in the
// large-span limit, the tangency of the beam on the curved support rod, and
// 2D Hertz for the indenter's and the support's contact patches.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fiberdem_fem/multi_contact_beam.hpp"

namespace fiberdem::fem {
namespace {

MultiContactBeamParameters beam(double span, std::vector<double> travels) {
  MultiContactBeamParameters p;  // the shipped multi_contact_beam.prm defaults
  p.span = span;
  p.travels = std::move(travels);
  p.write_vtu = false;
  return p;
}

double shear_area_rectangle(const MultiContactBeamParameters& p) {
  return (5.0 / 6.0) * p.width() * 2 * p.radius;  // k = 5/6, A = b h
}

// lambda = 48 mm (lambda / h = 20), w / lambda = 0.001: the beam-theory
// limit. Measured F / Timoshenko = 0.99911 (refine 0; refine 1: 0.99909); the contact indentation
// is 0.17 % of w (axis deflection / w = 0.99827). Euler-Bernoulli is 0.78 % away (the shear term
// 3.12 (h / lambda)^2), so 0.4 % passes Timoshenko and fails a lost shear
// term, plane strain for plane stress (+10 %), a wrong width or a half-model
// force not doubled (-50 %).
constexpr double kLargeSpanTolerance = 0.004;
// Axis deflection / travel: measured 0.99827 (the three contacts take 0.17 %
// of the travel); above 0.99 and below 1 = mostly bending, some indentation.
constexpr double kMinBendingShare = 0.99;

TEST(FemMultiContactBeam, LargeSpanMatchesTimoshenkoThreePointBending) {
  const auto p = beam(48e-3, {0.001});
  const auto r = run_multi_contact_beam(p, 0, "");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 1u);
  const auto& pt = r.points[0];
  const double e = p.youngs_modulus, nu = p.poisson_ratio, i = p.second_moment_of_area();
  const double timoshenko =
      three_point_bending_force(p.span, e, nu, i, shear_area_rectangle(p), pt.travel);
  const double euler_bernoulli = 48 * e * i * pt.travel / std::pow(p.span, 3);
  EXPECT_NEAR(pt.force / timoshenko, 1.0, kLargeSpanTolerance);
  EXPECT_GT(std::abs(pt.force / euler_bernoulli - 1.0), kLargeSpanTolerance);
  // Most of the travel is bending; the rest is the three contacts' indentation.
  EXPECT_GT(pt.axis_deflection / pt.travel, kMinBendingShare);
  EXPECT_LT(pt.axis_deflection / pt.travel, 1.0);
}

// At w / lambda = 0.02 the beam rotates by theta at the support and touches
// the rod where the rod's slope equals the beam's: the support patch sits at
// -R_rod tan(theta) from lambda / 2, theta = F lambda^2 / (16 E I) +
// F / (2 k G A) (Timoshenko slope at the support). Measured offset / that =
// 0.950 at refine 0 (0.992 at refine 1); 10 % covers the node spacing of the patch (18.75 um of ~70
// um) and fails a gap without the rod's curvature (offset 0) or of the wrong sign.
constexpr double kSupportShiftTolerance = 0.10;

TEST(FemMultiContactBeam, SupportContactMovesAlongTheCurvedRod) {
  const auto p = beam(48e-3, {0.02});
  const auto r = run_multi_contact_beam(p, 0, "");
  ASSERT_TRUE(r.success) << r.message;
  const auto& pt = r.points[0];
  const double e = p.youngs_modulus, g = e / (2 * (1 + p.poisson_ratio));
  const double theta = pt.force * p.span * p.span / (16 * e * p.second_moment_of_area()) +
                       pt.force / (2 * g * shear_area_rectangle(p));
  const double expected = -p.rod_radius * std::tan(theta);
  EXPECT_NEAR(pt.support_centre / expected, 1.0, kSupportShiftTolerance)
      << "offset " << pt.support_centre << " m, tangency " << expected << " m";
}

// lambda = 6 mm, w / lambda = 0.02 (F ~ 0.14 N): the patches are small against
// the depth (b / h ~ 0.06), so 2D Hertz for a rigid cylinder on a plane-stress
// half-plane, b = sqrt(4 F' R / (pi E)) with F' = F / width (indenter) and
// F / (2 width) (support), holds. The half-width is read from the outermost
// loaded node: 1 node spacing (18.75 um at refine 0) plus 3 % of b. Measured
// at refine 0: 0.967 (indenter) and 0.94 (support); a force not doubled is
// 0.71, plane strain's E / (1 - nu^2) 1.05.
constexpr double kNodeSpacing = 2 * 1.2e-3 / 4 / 16 / 2;  // m, refine 0, inner disc, Q2
// ... plus 3 % of b (measured 0.967 and 0.94 of b with the spacing's slack).
constexpr double kHalfWidthRelativeSlack = 0.03;
// The gap is a constraint of the contact solve: penetration below 1e-9 of the
// travel (solver round-off, not a penalty depth).
constexpr double kBeamPenetrationFraction = 1e-9;

TEST(FemMultiContactBeam, ShortSpanPatchesMatch2DHertz) {
  const auto p = beam(6e-3, {0.02});
  const auto r = run_multi_contact_beam(p, 0, "");
  ASSERT_TRUE(r.success) << r.message;
  const auto& pt = r.points[0];
  auto hertz = [&](double force_per_width) {
    return std::sqrt(4 * force_per_width * p.rod_radius / (std::numbers::pi * p.youngs_modulus));
  };
  const double b_ind = hertz(pt.force / p.width()), b_sup = hertz(0.5 * pt.force / p.width());
  EXPECT_NEAR(pt.indenter_half_width, b_ind, kNodeSpacing + kHalfWidthRelativeSlack * b_ind);
  EXPECT_NEAR(pt.support_half_width, b_sup, kNodeSpacing + kHalfWidthRelativeSlack * b_sup);
  // The 2D contacts are compliant at this span: F is below Timoshenko.
  const double timoshenko =
      three_point_bending_force(p.span, p.youngs_modulus, p.poisson_ratio,
                                p.second_moment_of_area(), shear_area_rectangle(p), pt.travel);
  EXPECT_LT(pt.force, timoshenko);
  EXPECT_LT(pt.max_penetration, kBeamPenetrationFraction * pt.travel);
}

}  // namespace
}  // namespace fiberdem::fem
