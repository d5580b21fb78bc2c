// FEM reference checks on coarse meshes against independent references:
// Euler-Bernoulli linear beam theory, the elastica (shooting method of
// fiberdem/elastica.hpp) and Hertz for crossed cylinders.
#include <gtest/gtest.h>

#include <cmath>

#include "fiberdem/elastica.hpp"
#include "fiberdem_fem/cantilever.hpp"
#include "fiberdem_fem/crossed_cylinders.hpp"

namespace fiberdem::fem {
namespace {

// Coarse cantilever: 20-cell disk x 8 axial Q2 cells. Measured errors of this
// mesh in y0/L (docs/verification.md, FEM reference): -1.28 % at alpha = 0.01,
// -1.53 % at alpha = 5 (shortening -2.3 % and -3.1 %); the 3D continuum adds
// about +0.1 % of shear deflection, 3 E I / (k G A L^2), at aspect ratio 25. 2.5 % bounds the coarse-mesh error with margin and still
// fails for a clamp or load-scaling bug (which shows up as 5-30 %).
constexpr double kCoarseCantileverTolerance = 0.025;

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
  EXPECT_NEAR(r.points[0].shortening_over_L / (0.01 * 0.01 / 15.0), 1.0, 0.05);
}

TEST(FemCantilever, Alpha5MatchesElastica) {
  const auto r = run_cantilever(coarse_cantilever({5.0}), 0, "");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.points.size(), 1u);
  const auto e = elastica_tip_load(5.0);
  EXPECT_NEAR(r.points[0].y0_over_L / e.y0_over_L, 1.0, kCoarseCantileverTolerance);
  // Shortening: 5 % of its value; it is the difference of two near-equal lengths.
  EXPECT_NEAR(r.points[0].shortening_over_L / e.shortening_over_L, 1.0, 0.05);
}

// Coarse crossed cylinders (90 deg, 4 graded levels). At delta/r = 0.0025 the
// finite-body correction of the rigid-axial-plane loading is about +4 % on the
// finest meshes and the coarse mesh adds a few %; 10 % still catches a factor
// error in the effective modulus (2x) or in the gap (a sqrt(2) in radius).
constexpr double kCoarseHertzTolerance = 0.10;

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
    EXPECT_NEAR(pt.force / h, 1.0, kCoarseHertzTolerance) << "delta = " << pt.overlap;
    // Hertz patch area pi a^2 with a^2 = r delta; node-based areas are coarse.
    EXPECT_NEAR(pt.patch_area / (M_PI * p.radius * pt.overlap), 1.0, 0.5);
    EXPECT_LT(pt.max_penetration, 1e-6 * pt.overlap);
  }
}

TEST(FemParameters, ValidateNamesTheBrokenEntry) {
  CrossedCylindersParameters p;
  p.poisson_ratio = 0.5;
  EXPECT_NE(p.validate().find("Poisson's ratio"), std::string::npos);
  CantileverParameters c;
  c.output_loads = {1.0, 0.5};
  EXPECT_NE(c.validate().find("Output loads"), std::string::npos);
}

}  // namespace
}  // namespace fiberdem::fem
