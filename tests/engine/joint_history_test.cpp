// A contact point that slides over a joint onto the next element of the same
// fiber (issue "Contact mechanics" 3): with contact.history_across_joints the
// new element-pair takes over the stored Mindlin force, so a sliding contact
// keeps F_t = mu F_n through the joint; without it (the paper) the stored
// force is dropped and F_t collapses to one step's increment k_t dt v_t.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/contact_engine.hpp"
#include "scene_builder.hpp"

namespace fiberdem {
namespace {

// Sliding throughout: F_t = mu F_n to round-off (1e-9), the crossing step
// included.
constexpr double kSlidingRatioRoundOff = 1e-9;
// Paper mode: the new element pair starts from k_t dt v_t, a small fraction
// of mu F_n (below 1 %).
constexpr double kRestartedFraction = 0.01;

struct Trace {
  double min_ratio = 1e300;  // min over the crossing window of F_t / (mu F_n)
  double max_ratio = 0.0;
  int switches = 0;          // steps at which the active element pair changed
  std::int64_t carried = 0;
  bool always_one_contact = true;
};

// Fiber 0: two elements along x, clamped, joint node at x = 0. Fiber 1: one
// element along y crossing it 20 um deep, driven along +x at 5 cm/s from
// x = -45 um to +10 um, so its contact crosses the joint at x = 0 after the
// Mindlin spring has reached the sliding cap (at x = -26 um).
Trace slide_over_joint(bool carry) {
  const double r = FiberSpec{}.radius;
  test::SceneBuilder sb;
  sb.fiber_contacts()
      .fixed_rod(Eigen::Vector3d(-(0.005 + r), 0.0, 0.0), Eigen::Vector3d::UnitX(), 3,
                 0.0124)  // l_b = 5 mm
      .straight_fiber(Eigen::Vector3d(-45e-6, -0.0062, 2.0 * r - 20e-6), Eigen::Vector3d::UnitY(),
                      2, 0.0124)
      .dt(1e-7);
  sb.scene().contact.mu_ff = 0.3;
  sb.scene().contact.history_across_joints = carry;
  const Scene s = sb.build();
  Simulation sim(s);
  auto& engine = *sim.contacts();
  auto& nd = sim.nodes();
  const double v = 0.05;
  Trace tr;
  std::int64_t last_pair = -1;
  for (int k = 0; k < 11000; ++k) {
    for (std::uint32_t i = 3; i < 5; ++i) {
      nd.v[i] = Eigen::Vector3d(v, 0.0, 0.0);
      nd.w[i].setZero();
    }
    sim.step();
    int active = 0;
    for (std::size_t p = 0; p < engine.pairs().size(); ++p) {
      const auto& slot = engine.pairs()[p];
      if (!slot.active) continue;
      ++active;
      const auto id = static_cast<std::int64_t>(slot.i) * 1000 + slot.j;
      if (last_pair >= 0 && id != last_pair) ++tr.switches;
      last_pair = id;
      // Window: after the spring saturated (x > -15 um) to the end.
      const double x = nd.x[3].x();
      if (x > -15e-6) {
        const double ratio = slot.ft / (s.contact.mu_ff * slot.fn);
        tr.min_ratio = std::min(tr.min_ratio, ratio);
        tr.max_ratio = std::max(tr.max_ratio, ratio);
      }
    }
    if (active != 1) tr.always_one_contact = false;
  }
  tr.carried = engine.joint_carry_overs();
  return tr;
}

TEST(JointHistory, SlidingContactKeepsItsForceAcrossAJoint) {
  const Trace t = slide_over_joint(true);
  EXPECT_TRUE(t.always_one_contact);  // the joint rule: one contact, never two or none
  EXPECT_EQ(t.switches, 1) << "the contact must move from element 0 to element 1 once";
  EXPECT_EQ(t.carried, 1);
  // Sliding throughout: F_t = mu F_n to round-off, including the crossing step.
  EXPECT_GT(t.min_ratio, 1.0 - kSlidingRatioRoundOff);
  EXPECT_LT(t.max_ratio, 1.0 + kSlidingRatioRoundOff);
}

TEST(JointHistory, PaperModeDropsTheStoredForceAtTheJoint) {
  const Trace t = slide_over_joint(false);
  EXPECT_TRUE(t.always_one_contact);
  EXPECT_EQ(t.switches, 1);
  EXPECT_EQ(t.carried, 0);
  // The new element-pair starts from k_t dt v_t: a small fraction of mu F_n.
  EXPECT_LT(t.min_ratio, kRestartedFraction);
}

}  // namespace
}  // namespace fiberdem
