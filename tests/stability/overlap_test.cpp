// Deep overlaps and a pinched fiber. The normal laws (Eqs. 16-23, with the
// log guard of docs/contact.md) must stay finite, repulsive and stiffening
// up to overlaps near 2 r; two fibers started deeply interpenetrated must be
// pushed apart with no more energy than the law stores; a fiber squeezed
// between the piston and the floor must either stop the piston (until_force)
// or stop the run with a diagnostic naming the wall, never produce NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "contact/contact.hpp"
#include "stability_scenes.hpp"
#include "tolerances.hpp"

namespace fiberdem::stab {
namespace {

using contact::ContactType;

constexpr double kLb = (kL - 2.0 * kR) / 10.0;
// Deep-overlap geometry: delta = 2 r - distance of mm-scale coordinates, to
// 1e-12 m; the normal of a above b is +z, and 0.999 (2.6 deg) tells it from
// any other direction.
constexpr double kDeepDeltaRoundOff = 1e-12;
constexpr double kUpwardNormalMin = 0.999;
// After the separation kinetic + bond energy is at most what the law stored,
// plus 2 % for the integrator.
constexpr double kSeparationEnergySlack = 1.02;
// The piston's until_force (N) of the pinch.
constexpr double kPinchUntilForce = 2.0;

// ---------------------------------------------------------------------------
// Every law from 0.01 r to 1.95 r: finite, F > 0, K > 0, F increasing.
TEST(DeepOverlapLaws, FiniteRepulsiveAndStiffeningUpToTwoRadii) {
  const double e_ff = contact::fiber_effective_modulus(6.35e6, 0.3);
  const double e_fw = contact::wall_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  struct Case {
    ContactType type;
    double e_star, theta, lc;
  };
  const Case cases[] = {{ContactType::hemisphere_hemisphere, e_ff, 0.0, 0.0},
                        {ContactType::hemisphere_cylinder, e_ff, 0.0, 0.0},
                        {ContactType::cylinder_parallel, e_ff, 0.0, kLb},
                        {ContactType::cylinder_parallel, e_ff, 0.0, 0.05 * kLb},
                        {ContactType::cylinder_skewed, e_ff, 0.05, kLb},
                        {ContactType::cylinder_skewed, e_ff, 1.2, kLb},
                        {ContactType::wall_end, e_fw, 0.0, 0.0},
                        {ContactType::wall_parallel, e_fw, 0.0, kLb},
                        {ContactType::wall_parallel, e_fw, 0.0, 0.05 * kLb}};
  const contact::NormalLawParams p;
  for (const auto& c : cases) {
    double f_prev = 0.0;
    for (double x = 0.01; x <= 1.95; x += 0.01) {
      const auto nf = contact::normal_force<double>(c.type, p, kR, c.e_star, x * kR, c.theta, c.lc);
      const std::string what = std::string(contact::to_string(c.type)) + " L_c " + fmt(c.lc) +
                               " at delta " + fmt(x) + " r";
      ASSERT_TRUE(std::isfinite(nf.force) && std::isfinite(nf.stiffness)) << what;
      ASSERT_GT(nf.force, 0.0) << what;
      ASSERT_GT(nf.stiffness, 0.0) << what;
      ASSERT_GT(nf.force, f_prev) << what;
      f_prev = nf.force;
    }
  }
}

// The geometry at deep overlaps: crossed elements whose axes are 2 r - delta
// apart, down to coincident axes. The normal must be finite, unit, and point
// from b to a (repulsive: a pushed away from b), delta = 2 r - distance.
TEST(DeepOverlapGeometry, CrossedElementsKeepARepulsiveNormalDownToCoincidentAxes) {
  for (double x : {0.1, 0.5, 1.0, 1.5, 1.9, 1.99, 2.0}) {
    const double gap = (2.0 - x) * kR;
    const contact::Segment a{Eigen::Vector3d(-kLb / 2, 0, gap), Eigen::Vector3d(kLb / 2, 0, gap)};
    const contact::Segment b{Eigen::Vector3d(0, -kLb / 2, 0), Eigen::Vector3d(0, kLb / 2, 0)};
    const auto g = contact::element_contact(a, kR, b, kR, contact::GeometryOptions{});
    ASSERT_TRUE(g.has_value()) << x;
    EXPECT_TRUE(g->normal.allFinite()) << x;
    EXPECT_NEAR(g->normal.norm(), 1.0, test::kRelRoundOff) << x;
    EXPECT_NEAR(g->delta, x * kR, kDeepDeltaRoundOff) << x;
    if (gap > 0.0) {
      EXPECT_GT(g->normal.z(), kUpwardNormalMin)
          << "normal of a (above) must point up at " << x << " r";
    } else {
      // Coincident axes: the normal is the cross product of the axes (docs/contact.md).
      EXPECT_NEAR(std::abs(g->normal.z()), 1.0, test::kRelRoundOff);
    }
  }
}

// ---------------------------------------------------------------------------
// Two paper fibers crossed at right angles through the middles of their
// elements, started with an overlap of delta0 (the guard raised to 2 r), no
// gravity, damping or friction. Independent reference: the energy the law
// stores at delta0, W = integral_0^delta0 F(d) dd (Eq. 19 via normal_force,
// midpoint rule). Expectations: the run succeeds, the state stays finite,
// the contact opens, and afterwards kinetic + bond energy <= 1.02 W (the
// contact can only give back what it stored; 2 % for the integrator).
struct Separation {
  RunSummary summary;
  bool opened = false;
  double energy_after = 0.0, stored = 0.0;
};

Separation crossed_deep(double delta0_over_r) {
  const double gap = (2.0 - delta0_over_r) * kR;
  test::SceneBuilder b = stability_scene();
  b.fiber_contacts()
      .fiber(fiber({-kL / 2 - kLb / 2, 0, 0}, {1, 0, 0}))
      .fiber(fiber({0, -kL / 2 - kLb / 2, gap}, {0, 1, 0}));
  b.scene().contact.mu_ff = 0.0;
  b.scene().contact.max_overlap_ratio = 2.0;
  Scene s = b.dt_fraction(0.25).build();
  s.duration = 3e-3;
  Separation r;
  const contact::NormalLawParams p;
  const double e_ff = contact::fiber_effective_modulus(6.35e6, 0.3);
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double d = (k + 0.5) / n * delta0_over_r * kR;
    r.stored += contact::normal_force<double>(ContactType::cylinder_skewed, p, kR, e_ff, d,
                                              std::numbers::pi / 2, kLb)
                    .force *
                delta0_over_r * kR / n;
  }
  Simulation sim(s);
  bool was_in = false;
  r.summary = sim.run([&](const Simulation& x) {
    const bool in = engine(x).stats().fiber_fiber > 0;
    was_in = was_in || in;
    if (was_in && !in) r.opened = true;
    if (r.opened) {
      const Energies e = x.energies();
      r.energy_after = std::max(r.energy_after, e.kinetic() + e.bond_elastic);
    }
    return true;
  });
  EXPECT_TRUE(state_finite(sim));
  return r;
}

class DeepOverlapSeparation : public ::testing::TestWithParam<double> {};

TEST_P(DeepOverlapSeparation, FibersArePushedApartWithNoMoreEnergyThanTheLawStores) {
  const Separation r = crossed_deep(GetParam());
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  EXPECT_TRUE(r.opened) << "the contact never opened";
  EXPECT_GT(r.energy_after, 0.0);
  EXPECT_LE(r.energy_after, kSeparationEnergySlack * r.stored) << "stored " << r.stored << " J";
  RecordProperty("energy_after_over_stored", fmt(r.energy_after / r.stored));
  std::printf("crossed, delta0 = %.2f r: stored %.4g J, kinetic + bond after %.4g J (ratio %.4f)\n",
              GetParam(), r.stored, r.energy_after, r.energy_after / r.stored);
}

INSTANTIATE_TEST_SUITE_P(Overlaps, DeepOverlapSeparation, ::testing::Values(0.3, 0.8, 1.5));

// ---------------------------------------------------------------------------
// Pinch: the paper fiber lies on the floor; the piston (a plane facing
// down, paper wall modulus) starts 0.5 mm above it and moves down.
Scene pinch(double speed, std::optional<double> until_force) {
  Wall piston = plane("piston", 2 * kR + 0.5e-3, -1.0);
  piston.travel_axis = Eigen::Vector3d::UnitZ();
  MotionSegment m;
  m.velocity = -speed;
  m.duration = 0.0;
  m.until_force = until_force;
  m.until_position = until_force ? std::nullopt : std::optional<double>(-1.0);  // never reached
  piston.motion = {m};
  Material mat = fiber_material();
  mat.contact_damping = 0.1;
  mat.bond_damping = 0.05;
  Scene s = stability_scene(mat)
                .fiber(fiber({-kL / 2, 0, kR}, {1, 0, 0}))
                .wall(plane("floor", 0.0, 1.0))
                .wall(piston)
                .gravity(Eigen::Vector3d(0, 0, -9.81))
                .dt(6e-6)  // the paper's
                .build();
  s.duration = 0.5e-3 / speed + 2.0 * kR / speed;  // reach the fiber, then one diameter
  return s;
}

class PinchSpeed : public ::testing::TestWithParam<double> {};

TEST_P(PinchSpeed, RunStopsWithADiagnosticNamingThePistonAndNoNaN) {
  // No stop: the piston would pass through the fiber; the overlap guard
  // (0.5 r) must end the run first. The fiber is squeezed equally from both
  // sides, so the diagnostic names whichever wall it checks first (measured:
  // "wall 'floor' overlap 0.50-0.54 r exceeds contact.max_overlap_ratio =
  // 0.5 at step N: element 0 (fiber 0); likely cause: wall too fast or time
  // step too large"); the test asks for a wall overlap message.
  Simulation sim(pinch(GetParam(), std::nullopt));
  const RunSummary s = sim.run();
  EXPECT_EQ(s.status, RunStatus::failure);
  EXPECT_EQ(s.termination, Termination::blow_up);
  EXPECT_NE(s.message.find("wall '"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("overlap"), std::string::npos) << s.message;
  EXPECT_TRUE(state_finite(sim)) << s.message;
  RecordProperty("message", s.message);
}

TEST_P(PinchSpeed, UntilForceStopsThePistonWithFiniteState) {
  // until_force = 2 N: the piston stops at the first step past 2 N; the run
  // ends with motion_done, the state finite, the overlap under the guard.
  Simulation sim(pinch(GetParam(), kPinchUntilForce));
  double max_force = 0.0;
  const RunSummary s = sim.run([&](const Simulation& x) {
    max_force = std::max(max_force, engine(x).walls()[1].normal_force);
    return true;
  });
  EXPECT_EQ(s.status, RunStatus::success) << s.message;
  EXPECT_EQ(s.termination, Termination::motion_done) << s.message;
  EXPECT_GE(max_force, kPinchUntilForce);
  EXPECT_TRUE(state_finite(sim));
  RecordProperty("max_piston_force_N", fmt(max_force));
}

INSTANTIATE_TEST_SUITE_P(Speeds, PinchSpeed, ::testing::Values(0.01, 0.1, 1.0));

}  // namespace
}  // namespace fiberdem::stab
