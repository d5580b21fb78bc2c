// Mass lumping (docs/model.md): the nodes carry the fiber's real mass,
// density x sphero-cylinder volume, with L tip to tip.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fiberdem/simulation.hpp"
#include "test_fiber.hpp"

namespace fiberdem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.2e-3, kL = 0.06, kRho = 1157.5;
// Sum of a handful of doubles.
constexpr double kSumRoundOff = 1e-13;
// The model-notes volume 267.8 mm^3 is rounded to 0.1 mm^3: half of that.
constexpr double kQuotedVolumeRounding = 0.05;
// Node masses: rho V split over N_n nodes, sums of up to 21 terms against the
// closed form to 10 digits (267.8144905e-9): 1e-9 relative.
constexpr double kMassClosedForm = 1e-9;
// Inertia closed forms m (l^2/12 + r^2/4) and 2/5 m r^2: a few flops, 1e-12
// of the leading term.
constexpr double kInertiaRoundOff = 1e-12;

TEST(Lumping, SpheroCylinderVolumeOfThePaperFiber) {
  // pi r^2 (L - 2r) + 4/3 pi r^3 = 260.58 + 7.24 = 267.81 mm^3 (model-notes).
  const double v = kPi * kR * kR * (kL - 2 * kR) + 4.0 / 3.0 * kPi * kR * kR * kR;
  EXPECT_NEAR(fiber_volume(kL, kR), v, kSumRoundOff * v);
  EXPECT_NEAR(fiber_volume(kL, kR) * 1e9, 267.8,
              kQuotedVolumeRounding);  // mm^3, value rounded to 0.1
}

class LumpingByNodes : public ::testing::TestWithParam<int> {};

TEST_P(LumpingByNodes, NodeMassesSumToDensityTimesVolume) {
  const int nodes = GetParam();
  const Simulation sim(test::paper_fiber_scene(nodes));
  double total = 0.0, moment = 0.0;
  const auto& nd = sim.nodes();
  ASSERT_EQ(nd.size(), static_cast<std::size_t>(nodes));
  for (std::size_t i = 0; i < nd.size(); ++i) {
    total += nd.mass[i];
    moment += nd.mass[i] * nd.x[i].x();
  }
  const double ref = kRho * 267.8144905e-9;  // kg, closed form above
  EXPECT_NEAR(total, ref, kMassClosedForm * ref);
  // Node spacing l_b = (L - 2 r) / (N_n - 1); end nodes at the hemisphere
  // centres r from the tips.
  const double lb = (kL - 2 * kR) / (nodes - 1);
  EXPECT_NEAR(sim.fibers()[0].rest_length, lb, kSumRoundOff * lb);
  EXPECT_NEAR(nd.x.front().x(), kR, kSumRoundOff);
  EXPECT_NEAR(nd.x.back().x(), kL - kR, kSumRoundOff);
  // Symmetric lumping: the centre of mass is the fiber's middle.
  EXPECT_NEAR(moment / total, 0.5 * kL, kSumRoundOff);
  // Interior nodes stand for l_b of rod, end nodes for l_b/2 + r.
  if (nodes > 2) {
    EXPECT_NEAR(nd.mass[1], ref * lb / kL, kMassClosedForm * ref);
  }
  EXPECT_NEAR(nd.mass[0], ref * (0.5 * lb + kR) / kL, kMassClosedForm * ref);
}

INSTANTIATE_TEST_SUITE_P(PaperFiber, LumpingByNodes, ::testing::Values(2, 7, 11, 21));

TEST(Lumping, RodInertiaOfAnInteriorNode) {
  // rod convention: m (l^2 / 12 + r^2 / 4), transverse inertia of the rod
  // piece of length l_b the node stands for; sphere: 2/5 m r^2.
  Scene s = test::paper_fiber_scene(11);
  const Simulation rod(s);
  const double m = rod.nodes().mass[3], lb = rod.fibers()[0].rest_length;
  EXPECT_NEAR(rod.nodes().inertia[3], m * (lb * lb / 12.0 + kR * kR / 4.0),
              kInertiaRoundOff * m * lb * lb);
  s.node_inertia = NodeInertia::sphere;
  const Simulation sphere(s);
  EXPECT_NEAR(sphere.nodes().inertia[3], 0.4 * m * kR * kR, kInertiaRoundOff * m * kR * kR);
}

}  // namespace
}  // namespace fiberdem
