// Regression for an engine finding: an element nearly parallel to the axis
// of the container cylinder, both ends penetrating but its midpoint not
// (rho is convex along a chord), is classified wall_parallel with a
// non-positive midpoint overlap. Eq. 22 then takes sqrt(r delta) of a
// negative number and the node forces become NaN (seen in a 60-fiber pour at
// step 8330). Fixed in dem/src/contact/wall_contact.cpp (the parallel
// overlap is the mean of the two end overlaps, always > 0 in that branch).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact.hpp"

namespace fiberdem {
namespace {

// A 5e-8 m overlap of a chord 1.1 cm from the axis: 1e-15 m is a few ulps
// of the 1.2e-2 m radius.
constexpr double kOverlapRoundOff = 1e-15;

TEST(CylinderChord, BothEndsInMidpointOutIsNotAParallelContactWithNegativeOverlap) {
  constexpr double big_r = 0.012, r = 0.001;
  const double rho = big_r - r + 5e-8;  // both ends penetrate by 50 nm
  // Ends at the same radius, 0.1 mm apart in azimuth, 6 mm apart along the
  // axis: angle to the axis 0.0167 rad < wall_parallel_angle = 0.02.
  const double half = 0.5e-4 / rho;  // half the azimuth angle
  const contact::Segment s{Eigen::Vector3d(rho * std::cos(half), rho * std::sin(half), 0.0),
                           Eigen::Vector3d(rho * std::cos(half), -rho * std::sin(half), 0.006)};
  const auto all = contact::inner_cylinder_contacts(
      s, r, contact::InnerCylinder{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), big_r});
  ASSERT_GT(all.count, 0);
  for (int k = 0; k < all.count; ++k)
    EXPECT_GT(all.items[static_cast<std::size_t>(k)].delta, 0.0) << "contact " << k;
}

TEST(CylinderChord, ParallelContactOfAStraightElementAlongTheWallIsPositive) {
  // Control: the same element exactly along the axis direction has a
  // positive overlap everywhere (no chord).
  constexpr double big_r = 0.012, r = 0.001;
  const double rho = big_r - r + 5e-8;
  const contact::Segment s{Eigen::Vector3d(rho, 0.0, 0.0), Eigen::Vector3d(rho, 0.0, 0.006)};
  const auto all = contact::inner_cylinder_contacts(
      s, r, contact::InnerCylinder{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), big_r});
  ASSERT_EQ(all.count, 1);
  EXPECT_EQ(all.items[0].type, contact::ContactType::wall_parallel);
  EXPECT_NEAR(all.items[0].delta, 5e-8, kOverlapRoundOff);
}

}  // namespace
}  // namespace fiberdem
