// Regression: an element nearly parallel to the container axis, both ends
// just inside the wall, bulges outwards in the middle (rho is convex along a
// chord). The overlap at the middle was negative there and the laws took the
// square root of it (NaN in a compression run at step 32596, 2026-12-14).
// Positions copied from that run.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact.hpp"

namespace fiberdem::contact {
namespace {

TEST(InnerCylinderChord, ParallelChordHasPositiveOverlapAndFiniteForce) {
  const Segment a{Eigen::Vector3d(-0.017304282127979659, 0.034727587016082501, 0.01554117521849805),
                  Eigen::Vector3d(-0.017152277527066207, 0.034802895133164896, 0.027060456863773345)};
  const double r = 1.2e-3;
  const InnerCylinder c{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.04};
  const WallContacts wc = inner_cylinder_contacts(a, r, c);
  ASSERT_GE(wc.count, 1);
  for (int q = 0; q < wc.count; ++q) {
    const ContactGeometry& g = wc.items[static_cast<std::size_t>(q)];
    EXPECT_GT(g.delta, 0.0);
    PairParams p;
    p.e_star = wall_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
    p.g_star = shear_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
    p.mu = 0.6;
    p.beta_c = 0.016;
    ContactHistory h;
    const auto res = evaluate_contact(g, p, r, 6e-5, Eigen::Vector3d(0.0, 0.0, -0.05), 2.5e-5, h);
    EXPECT_TRUE(res.force_on_a.allFinite());
    EXPECT_GT(res.normal_force, 0.0);
  }
}

}  // namespace
}  // namespace fiberdem::contact
