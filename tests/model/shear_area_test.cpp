// materials.shear_coefficient (kappa_s of Eq. 4). Reference: the Timoshenko
// cantilever in closed form, tip deflection P L^3 / (3 E I) + P L / (kappa_s G A),
// for a stubby fiber (span 3 r, shear 22 % / kappa_s of the bending part), with
// MacNeal's correction on (contact.element_shape = "curved" turns it on),
// which makes the chain exact for loads at the nodes (docs/model.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fiberdem/model/bond.hpp"
#include "fiberdem/simulation.hpp"
#include "test_fiber.hpp"
#include "verify/cantilever.hpp"

namespace fiberdem {
namespace {

constexpr double kExact = 1e-15;        // relative: one product
constexpr double kTimoshenko = 0.01;    // linear small-load solve, converged statics
constexpr double kSqrtRoundOff = 1e-14;  // relative: a product and a square root

TEST(ShearCoefficient, ScalesTheBondShearSpringOnly) {
  const BondParams a = make_bond_params(6.35e6, 0.3, 1.2e-3, 5e-3, 0.03, 1e-5, 1e-11);
  const BondParams b = make_bond_params(6.35e6, 0.3, 1.2e-3, 5e-3, 0.03, 1e-5, 1e-11, 0.886);
  EXPECT_NEAR(b.kt, 0.886 * a.kt, kExact * a.kt);
  EXPECT_NEAR(b.ct, std::sqrt(0.886) * a.ct, kSqrtRoundOff * a.ct);  // Eq. 8: sqrt(2 m K_t)
  EXPECT_EQ(b.kn, a.kn);
  EXPECT_EQ(b.kbend, a.kbend);
  EXPECT_EQ(b.ktwist, a.ktwist);
}

double tip_deflection(double kappa) {
  verify::CantileverSetup c;
  c.length = 6.0e-3;  // span L - 2 r = 3.6 mm = 3 r
  c.nodes = 7;
  c.alpha = 1e-3;     // linear
  Scene s = verify::cantilever_scene(c);
  s.materials[0].shear_coefficient = kappa;
  s.contact.curved_elements = true;  // MacNeal's correction of the bond's shear spring
  Simulation probe(s);
  s.dt = 0.5 * probe.critical_time_step();
  Simulation sim(s);
  sim.run();
  return -(sim.nodes().x[sim.node_index(0, -1)].y() - sim.nodes().x[sim.node_index(0, 0)].y());
}

TEST(ShearCoefficient, StubbyCantileverMatchesTimoshenko) {
  const double r = 1.2e-3, e = 6.35e6, nu = 0.3, span = 6.0e-3 - 2 * r;
  const double ei = e * std::numbers::pi * std::pow(r, 4) / 4;
  const double ga = e / (2 * (1 + nu)) * std::numbers::pi * r * r;
  const double p = 1e-3 * ei / (span * span);
  for (const double kappa : {1.0, 0.886, 0.5}) {
    const double want = p * std::pow(span, 3) / (3 * ei) + p * span / (kappa * ga);
    const double got = tip_deflection(kappa);
    EXPECT_NEAR(got, want, kTimoshenko * want) << "kappa_s " << kappa;
    RecordProperty("rel_error_kappa_" + test::fmt(kappa), test::fmt(got / want - 1));
  }
}

}  // namespace
}  // namespace fiberdem
