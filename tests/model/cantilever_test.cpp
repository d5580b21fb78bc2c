// The bonded-fiber cantilever (paper Fig. 2) solved to static equilibrium
// against the elastica reference. About 0.3 s per solve, so it stays in the
// fast set.
#include <gtest/gtest.h>

#include <string>

#include "fiberdem/elastica.hpp"
#include "verify/cantilever.hpp"
#include "test_fiber.hpp"

namespace fiberdem {
namespace {

// Acceptance of the issue: tip deflection within 1 % of the elastica.
constexpr double kCantileverTolerance = 0.01;
// The shortening is second order: 5 % is far above the discretization error of
// a correct clamp (model-notes: a fraction of a percent in y0) and far below a
// clamp or lever bug (5-15 % in y0).
constexpr double kShorteningTolerance = 0.05;

class CantileverAlphaOne : public ::testing::TestWithParam<int> {};

TEST_P(CantileverAlphaOne, TipDeflectionMatchesTheElastica) {
  verify::CantileverSetup c;  // paper fiber: r = 1.2 mm, L = 60 mm, E = 6.35 MPa
  c.nodes = GetParam();
  c.alpha = 1.0;
  const auto res = verify::solve_cantilever(c);
  const auto ref = elastica_tip_load(1.0);
  EXPECT_EQ(res.summary.status, RunStatus::success) << res.summary.message;
  EXPECT_EQ(res.summary.termination, Termination::max_force) << "not converged to equilibrium";
  EXPECT_NEAR(res.y0_over_L, ref.y0_over_L, kCantileverTolerance * ref.y0_over_L);
  // The shortening is a second-order quantity; 5 % is far above the
  // discretization error of a correct clamp (model-notes: a fraction of a
  // percent in y0) and far below a clamp or lever bug (5-15 % in y0).
  EXPECT_NEAR(res.shortening_over_L, ref.shortening_over_L,
              kShorteningTolerance * ref.shortening_over_L);
  RecordProperty("y0_over_L", test::fmt(res.y0_over_L));
  RecordProperty("rel_error", test::fmt(res.y0_over_L / ref.y0_over_L - 1.0));
  RecordProperty("shortening_rel_error", test::fmt(res.shortening_over_L / ref.shortening_over_L - 1.0));
}

INSTANTIATE_TEST_SUITE_P(Nodes, CantileverAlphaOne, ::testing::Values(7, 11, 21));

TEST(Cantilever, SmallLoadMatchesLinearTheory) {
  // alpha = 0.01: y0/L = alpha/3 up to the nonlinearity (O(alpha^2) = 1e-4)
  // and the discretization error.
  verify::CantileverSetup c;
  c.nodes = 11;
  c.alpha = 0.01;
  const auto res = verify::solve_cantilever(c);
  EXPECT_EQ(res.summary.termination, Termination::max_force);
  EXPECT_NEAR(res.y0_over_L, c.alpha / 3.0, kCantileverTolerance * c.alpha / 3.0);
  RecordProperty("rel_error", test::fmt(res.y0_over_L / (c.alpha / 3.0) - 1.0));
}

}  // namespace
}  // namespace fiberdem
