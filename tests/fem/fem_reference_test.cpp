// FEM reference checks on coarse meshes against independent references:
// Euler-Bernoulli linear beam theory, the elastica (shooting method of
// fiberdem/elastica.hpp), Hertz for crossed cylinders and 2D
// Hertz for parallel cylinders (plane strain).
#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/elastica.hpp"
#include "fiberdem_fem/cantilever.hpp"
#include "fiberdem_fem/crossed_cylinders.hpp"
#include "fiberdem_fem/parallel_cylinders.hpp"
#include "tolerances.hpp"

namespace fiberdem::fem {
namespace {

// Coarse cantilever: 20-cell disk x 8 axial Q2 cells. Measured errors of this
// mesh in y0/L (docs/verification.md, FEM reference): -1.28 % at alpha = 0.01,
// -1.53 % at alpha = 5 (shortening -2.3 % and -3.1 %); the 3D continuum adds
// about +0.1 % of shear deflection, 3 E I / (k G A L^2), at aspect ratio 25. 2.5 % bounds the coarse-mesh error with margin and still
// fails for a clamp or load-scaling bug (which shows up as 5-30 %).
constexpr double kCoarseCantileverTolerance = 0.025;
// Shortening is second order (the difference of two near-equal lengths); the
// coarse mesh measures -2.3 % (alpha = 0.01) and -3.1 % (alpha = 5): 5 %.
constexpr double kCoarseShorteningTolerance = 0.05;

CantileverParameters coarse_cantilever(std::vector<double> loads) {
  CantileverParameters p;
  p.axial_cells = 8;
  p.cross_section_refinements = 1;
  p.output_loads = std::move(loads);
  p.write_vtu = false;
  return p;
}

TEST(FemCantilever, SmallLoadMatchesLinearBeamTheory) {
  const auto r = run_cantilever(coarse_cantilever({0.01}), 0, "");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 1u);
  const double linear = 0.01 / 3.0;  // y0/L = alpha/3 for F L^3 / (3 E I)
  EXPECT_NEAR(r.points[0].y0_over_L / linear, 1.0, kCoarseCantileverTolerance);
  // Shortening is second order: (1/2) int theta^2 ds = alpha^2 / 15 for small
  // alpha (theta = alpha (s - s^2/2)); 5 % covers the coarse mesh's -2.3 %.
  EXPECT_NEAR(r.points[0].shortening_over_L / (0.01 * 0.01 / 15.0), 1.0,
              kCoarseShorteningTolerance);
}

TEST(FemCantilever, Alpha5MatchesElastica) {
  const auto r = run_cantilever(coarse_cantilever({5.0}), 0, "");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 1u);
  const auto e = elastica_tip_load(5.0);
  EXPECT_NEAR(r.points[0].y0_over_L / e.y0_over_L, 1.0, kCoarseCantileverTolerance);
  // Shortening: 5 % of its value; it is the difference of two near-equal lengths.
  EXPECT_NEAR(r.points[0].shortening_over_L / e.shortening_over_L, 1.0, kCoarseShorteningTolerance);
}

// 2D plane-stress cantilever (h = 2 r, L/h = 25, Saint Venant-Kirchhoff) on
// the shipped refine-0 mesh: 2 x 10 Q2 cells, 210 DoFs, well under 1 s.
CantileverParameters coarse_plane_stress_cantilever(std::vector<double> loads) {
  CantileverParameters p;
  p.section = "plane stress rectangle";
  p.material = "Saint Venant-Kirchhoff";
  p.axial_cells = 10;
  p.cross_section_refinements = 1;  // 2 cells through the height
  p.output_loads = std::move(loads);
  p.write_vtu = false;
  return p;
}

// Timoshenko's shear term for the rectangle, 3 E I / (k G A L^2) with
// k = 5/6, A = h, I = h^3/12: E h^2 / (4 k G L^2) = +0.125 % at L/h = 25.
double plane_stress_shear_correction(const CantileverParameters& p) {
  const double h = 2 * p.radius;
  const double g = p.youngs_modulus / (2 * (1 + p.poisson_ratio));
  return p.youngs_modulus * h * h / (4 * (5.0 / 6.0) * g * p.length * p.length);
}

// Measured errors of the 2 x 10 mesh in y0/L: -0.41 % at alpha = 0.01 against
// alpha/3 (1 + shear term), -0.32 % at alpha = 5 against the elastica
// (shortening -0.47 % and -0.71 %); refine 2 is within 0.11 % / 0.16 %. 1 %
// bounds the coarse mesh with 2.5x margin and fails for the plane-strain
// lambda in place of lambda* (checked: -9.7 % at alpha = 0.01, -3.0 % at 5),
// a wrong I or a load along the axis. Shortening: 2 % (the same bug: -18 %, -7 %).
constexpr double kCoarsePlaneStressTolerance = 0.01;
constexpr double kCoarsePlaneStressShorteningTolerance = 0.02;

TEST(FemCantilever2D, SmallLoadMatchesLinearBeamTheory) {
  const auto p = coarse_plane_stress_cantilever({0.01});
  const auto r = run_cantilever(p, 0, "");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.n_cells, 20u);
  const double linear = 0.01 / 3.0 * (1 + plane_stress_shear_correction(p));
  EXPECT_NEAR(r.points[0].y0_over_L / linear, 1.0, kCoarsePlaneStressTolerance);
  EXPECT_NEAR(r.points[0].shortening_over_L / (0.01 * 0.01 / 15.0), 1.0,
              kCoarsePlaneStressShorteningTolerance);
}

TEST(FemCantilever2D, Alpha5MatchesElastica) {
  const auto r = run_cantilever(coarse_plane_stress_cantilever({5.0}), 0, "");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 1u);
  const auto e = elastica_tip_load(5.0);
  EXPECT_NEAR(r.points[0].y0_over_L / e.y0_over_L, 1.0, kCoarsePlaneStressTolerance);
  EXPECT_NEAR(r.points[0].shortening_over_L / e.shortening_over_L, 1.0,
              kCoarsePlaneStressShorteningTolerance);
}

// Newton's round-off floor on the 2 x 10 mesh: |R| stalls at 3.9-6.5e-10 N/m
// at alpha = 1 and 7.0e-10-1.0e-9 at 2 (measured), above a tolerance of 1e-10
// x max(alpha, 1) F(alpha = 1) = 2.0e-10 / 4.1e-10 N/m, which no iteration can
// reach. Before the floor acceptance of solve_load_step (full step with
// |du| <= 100 eps |u|, |R| <= 10 x tolerance) this run failed ("Newton failed
// at alpha = 0.53 after 6 cutbacks"); now it converges, to the same curve as
// with the default tolerance.
// Both runs are converged to round-off: 1e-10 relative leaves room for the
// default tolerance's residual (1e-9 F), which moves y0 by ~1e-11.
constexpr double kRoundOffFloorAgreement = 1e-10;

TEST(FemCantilever2D, ConvergesAtTheRoundOffFloor) {
  auto p = coarse_plane_stress_cantilever({1.0, 2.0});
  p.residual_tolerance = 1e-10;
  const auto r = run_cantilever(p, 0, "");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 2u);
  const auto loose = run_cantilever(coarse_plane_stress_cantilever({1.0, 2.0}), 0, "");
  ASSERT_TRUE(loose.success) << loose.message;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto e = elastica_tip_load(r.points[i].alpha);
    EXPECT_NEAR(r.points[i].y0_over_L / e.y0_over_L, 1.0, kCoarsePlaneStressTolerance);
    EXPECT_NEAR(r.points[i].shortening_over_L / e.shortening_over_L, 1.0,
                kCoarsePlaneStressShorteningTolerance);
    EXPECT_NEAR(r.points[i].y0_over_L / loose.points[i].y0_over_L, 1.0, kRoundOffFloorAgreement);
  }
}

// Coarse crossed cylinders (90 deg, 4 graded levels, 8 s). delta here is the
// approach of the axial planes at depth r, Hertz's is that of distant points
// in half-spaces: delta = delta_H(F) + C F with C < 0 (fiberdem_fem's
// finite_body_check, from a prescribed-pressure solve without contact). The
// finest meshes give F/Hertz = 1 + 0.9 sqrt(delta/r) (+4.5 % at 0.0025, +6.5 % at
// 0.005) and F/Hertz(finite body) within 0.5 %; this mesh adds up to ~2 %.
// 10 % on raw Hertz catches a factor error in the effective modulus (2x) or
// in the gap (a sqrt(2) in radius); 3 % on the finite-body Hertz catches an
// error of the contact solve itself (penetration, image map, active set).
constexpr double kCoarseHertzTolerance = 0.10;
constexpr double kCoarseFiniteBodyTolerance = 0.03;
// C E r (bulk compliance, scaled): the half-space value at depth r below a
// point load (Boussinesq, both bodies) is -2 (1+nu)(3-2nu)/(2 pi) = -0.99, the
// cylinder with free sides gives about -0.73; a lost factor 2 or sign leaves
// this bracket.
constexpr double kBulkComplianceMin = -1.0;
constexpr double kBulkComplianceMax = -0.5;
// Hertz patch a = sqrt(r delta): node-based extents on this mesh (node spacing
// ~ a / 2) are good to 30 %.
constexpr double kCoarsePatchRadiusTolerance = 0.3;
// The node-based area (the tributary areas of the nodes with positive force)
// moves in steps of a ring of nodes: Q2 node spacing h ~ 1.9e-4 m (the
// smallest cell is 6.7e-4 m across, nodes at half an edge) against a = 0.50 /
// 0.71 mm, so (1 +- h / 2a)^2 spans about 0.65-1.43 at delta/r = 0.0025 and
// 0.75-1.29 at 0.005. Measured +11.2 % and -6.4 % (2026-12-22). 40 % (that
// quantization, 3.6x the larger); a stray factor 1.3 on the area (+45 %,
// +22 %; the former 50 % let it pass) fails it.
constexpr double kCoarsePatchAreaTolerance = 0.4;
// The gap is a constraint of the contact solve (not a penalty): no node
// penetrates by more than this fraction of the overlap.
constexpr double kCrossedPenetrationFraction = 1e-6;

TEST(FemCrossedCylinders, SmallOverlapMatchesHertz) {
  CrossedCylindersParameters p;
  p.contact_refinements = 4;
  p.overlaps = {0.0025, 0.005};
  p.write_vtu = false;
  const auto r = run_crossed_cylinders(p, 0, "");
  ASSERT_TRUE(r.success) << r.message;
  for (const auto& pt : r.points) {
    const double h = hertz_crossed_cylinders(p.radius, p.youngs_modulus, p.poisson_ratio,
                                             pt.overlap);
    // The finite body is stiffer than the half-spaces: F above Hertz.
    EXPECT_GT(pt.force / h, 1.0) << "delta = " << pt.overlap;
    EXPECT_NEAR(pt.force / h, 1.0, kCoarseHertzTolerance) << "delta = " << pt.overlap;
    EXPECT_NEAR(pt.force / pt.hertz_finite_body, 1.0, kCoarseFiniteBodyTolerance)
        << "delta = " << pt.overlap;
    // C E r: the half-space value at depth r below a point load (Boussinesq,
    // both bodies) is -2 (1+nu)(3-2nu)/(2 pi) = -0.99; the cylinder with its
    // free sides gives about -0.73. A lost factor 2 or sign leaves [-1, -0.5].
    const double cer = pt.bulk_compliance * p.youngs_modulus * p.radius;
    EXPECT_GT(cer, kBulkComplianceMin) << "delta = " << pt.overlap;
    EXPECT_LT(cer, kBulkComplianceMax) << "delta = " << pt.overlap;
    // Hertz patch: a circle of radius a = sqrt(r delta) at 90 deg; node-based
    // extents are coarse (node spacing ~ a / 2 here), areas coarser still.
    const double a = std::sqrt(p.radius * pt.overlap);
    EXPECT_NEAR(pt.patch_radius_x / a, 1.0, kCoarsePatchRadiusTolerance)
        << "delta = " << pt.overlap;
    // The 90 deg mesh is symmetric in x and y: the two extents agree to round-off.
    EXPECT_NEAR(pt.patch_radius_y / pt.patch_radius_x, 1.0, test::kRelRoundOff)
        << "circular at 90 deg";
    EXPECT_NEAR(pt.patch_area / (M_PI * p.radius * pt.overlap), 1.0, kCoarsePatchAreaTolerance);
    EXPECT_LT(pt.max_penetration, kCrossedPenetrationFraction * pt.overlap);
  }
}

// Elliptical Hertz (Johnson 4.2) against the circular closed form at 90 deg
// and, at 60 and 30 deg, against Johnson's approximation b/a ~ (A/B)^(2/3)
// (0.4 % / 4.5 % off at 60 / 30 deg) and the equivalent radius:
// a b = R_e delta with R_e = r / sin(theta) (1.6 % / 7 % off).
// 1e-4 rad from 90 deg the elliptic-integral branch must join the circular
// closed form: the force moves by O(1e-4) at most, not by a branch jump.
constexpr double kNear90Continuity = 1e-4;
// Johnson's b/a ~ (A/B)^(2/3) is itself 0.4 % / 4.5 % off (60 / 30 deg): 6 %.
constexpr double kJohnsonAspectTolerance = 0.06;
// The equivalent radius a b = R_e delta is 1.6 % / 7 % off: 10 %.
constexpr double kEquivalentRadiusTolerance = 0.1;

TEST(FemCrossedCylinders, EllipticalHertz) {
  const double r = 0.01, e = 6.35e6, nu = 0.3, d = 1e-4;
  const auto c = hertz_crossed_cylinders_angle(r, e, nu, M_PI / 2, d);
  EXPECT_NEAR(c.force / hertz_crossed_cylinders(r, e, nu, d), 1.0, test::kRelRoundOff);
  EXPECT_NEAR(c.semi_axis_a / std::sqrt(r * d), 1.0, test::kRelRoundOff);
  const auto near90 = hertz_crossed_cylinders_angle(r, e, nu, M_PI / 2 - 1e-4, d);
  EXPECT_NEAR(near90.force / c.force, 1.0, kNear90Continuity);
  for (const double deg : {60.0, 30.0}) {
    const double th = deg * M_PI / 180;
    const auto h = hertz_crossed_cylinders_angle(r, e, nu, th, d);
    const double ab = std::pow(std::tan(0.5 * th), 2);  // A / B
    EXPECT_GT(h.semi_axis_a, h.semi_axis_b) << deg;
    EXPECT_NEAR(h.semi_axis_b / h.semi_axis_a / std::pow(ab, 2.0 / 3.0), 1.0,
                kJohnsonAspectTolerance)
        << deg;
    EXPECT_NEAR(h.semi_axis_a * h.semi_axis_b / (r / std::sin(th) * d), 1.0,
                kEquivalentRadiusTolerance)
        << deg;
    // F = (2/3) pi a b p0 is an identity of the Hertz ellipse: round-off.
    EXPECT_NEAR(h.force / (2.0 / 3.0 * M_PI * h.semi_axis_a * h.semi_axis_b * h.p0), 1.0,
                test::kRelRoundOff);
    EXPECT_GT(h.force, c.force) << "a smaller angle is stiffer";
  }
}

// Parallel cylinders, plane strain, the shipped refine-0 mesh (975 Q2 cells,
// 8,522 DoFs, 88 candidates, 0.7 s). The pressure-moment half-width
// 2 sqrt(sum f x^2 / sum f) agrees with 2D Hertz sqrt(4 F' R / (pi E*)),
// R = r/2, E* = E / (2 (1 - nu^2)), within 0.11 % for delta/r <= 0.005 on this
// mesh (0.01 % on refine 2). 1 % has 9x margin and fails for a factor 2 in E*
// or R (41 %) or a half-model force not doubled (29 %). The node bracket:
// the next node outwards is free beyond b_H, the last loaded node is at most
// 2 % beyond it (measured: up to +0.63 %, a node just past the edge picks up
// a small force from the discrete square-root edge; spacing ~ 4 % of b).
constexpr double kCoarseHalfWidthTolerance = 0.01;
constexpr double kCoarseEdgeSlack = 0.02;
// The 2D contact solve enforces the gap as a constraint: penetration below
// 1e-9 of the overlap (solver round-off, not a penalty depth).
constexpr double kParallelPenetrationFraction = 1e-9;
// kappa fitted to Eq. 18 on this solver: measured 0.66-0.85 for delta/r in
// [0.001, 0.05] on all meshes; the bracket fails a mesh or BC error.
constexpr double kEq18KappaMin = 0.5;
constexpr double kEq18KappaMax = 1.2;

TEST(FemParallelCylinders, CoarseHalfWidthMatches2DHertz) {
  ParallelCylindersParameters p;
  p.overlaps = {0.001, 0.002, 0.005};
  const auto r = run_parallel_cylinders(p, 0);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 3u);
  for (const auto& pt : r.points) {
    const double bh = hertz_2d_half_width(p.radius, p.youngs_modulus, p.poisson_ratio,
                                          pt.force_per_length);
    EXPECT_NEAR(pt.half_width / bh, 1.0, kCoarseHalfWidthTolerance) << "delta = " << pt.overlap;
    EXPECT_LE(pt.last_active_x, (1 + kCoarseEdgeSlack) * bh) << "delta = " << pt.overlap;
    EXPECT_GE(pt.first_free_x, bh) << "delta = " << pt.overlap;
    EXPECT_LT(pt.max_penetration, kParallelPenetrationFraction * pt.overlap);
  }
}

// Shape of F'(delta): positive, increasing, and stiffening like Eq. 18's log
// term (secant F'/delta grows with delta), with the kappa fitted to Eq. 18
// inside [0.5, 1.2] (measured 0.66-0.85 for delta/r in [0.001, 0.05], all
// meshes): the log term's constant is what a mesh or BC error would move.
TEST(FemParallelCylinders, ForcePositiveMonotoneAndStiffening) {
  ParallelCylindersParameters p;
  const auto r = run_parallel_cylinders(p, 0);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), p.overlaps.size());
  double prev_f = 0, prev_secant = 0;
  for (const auto& pt : r.points) {
    EXPECT_GT(pt.force_per_length, prev_f) << "delta = " << pt.overlap;
    const double secant = pt.force_per_length / pt.overlap;
    EXPECT_GT(secant, prev_secant) << "delta = " << pt.overlap;
    const double kappa = pt.force_per_length /
                         eq18_force_per_length(p.radius, p.youngs_modulus, p.poisson_ratio,
                                               p.eq18_contact_length, 1.0, pt.overlap);
    EXPECT_GT(kappa, kEq18KappaMin) << "delta = " << pt.overlap;
    EXPECT_LT(kappa, kEq18KappaMax) << "delta = " << pt.overlap;
    prev_f = pt.force_per_length;
    prev_secant = secant;
  }
  p.overlaps = {0.002, 0.001};
  EXPECT_NE(p.validate().find("Load/Overlaps"), std::string::npos);
  EXPECT_FALSE(run_parallel_cylinders(p, 0).success);
}

TEST(FemParameters, ValidateNamesTheBrokenEntry) {
  CrossedCylindersParameters p;
  p.poisson_ratio = 0.5;
  EXPECT_NE(p.validate().find("Poisson's ratio"), std::string::npos);
  CantileverParameters c;
  c.output_loads = {1.0, 0.5};
  EXPECT_NE(c.validate().find("Output loads"), std::string::npos);
}

// Plane-stress neo-Hookean is not implemented: refused, naming the entries
// (the CLI's exit code 2 is the ctest fem_cli_refuses_plane_stress_neo_hookean).
TEST(FemParameters, PlaneStressNeedsSaintVenantKirchhoff) {
  CantileverParameters c;
  EXPECT_EQ(c.section, "circle");
  EXPECT_EQ(c.validate(), "");
  c.section = "plane stress rectangle";
  c.material = "neo-Hookean";
  const std::string msg = c.validate();
  EXPECT_NE(msg.find("Geometry/Section"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Material/Model"), std::string::npos) << msg;
  EXPECT_FALSE(run_cantilever(c, 0, "").success);
  c.material = "Saint Venant-Kirchhoff";
  EXPECT_EQ(c.validate(), "");
  c.section = "square";
  EXPECT_NE(c.validate().find("Geometry/Section = square"), std::string::npos);
}

TEST(FemParameters, OutputStemNamesTheSection) {
  CantileverParameters c;
  EXPECT_EQ(cantilever_stem(c, 2), "cantilever_refine2");
  c.section = "plane stress rectangle";
  EXPECT_EQ(cantilever_stem(c, 2), "cantilever_2d_refine2");
  // I = h^3 / 12 ~ 1.2e-9 (SI) at h = 2.4 mm: 1e-24 is ~1e-15 of it, round-off.
  constexpr double kSecondMomentRoundOff = 1e-24;
  EXPECT_NEAR(c.second_moment_of_area(), std::pow(2 * c.radius, 3) / 12, kSecondMomentRoundOff);
}

}  // namespace
}  // namespace fiberdem::fem
