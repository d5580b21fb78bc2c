// Force distribution (Eqs. 11-14): lever rule and exact force/torque balance.
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "contact/distribute.hpp"
#include "tolerances.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

// Node power against F . v(point): ~1 N x (1 m/s + 10 rad/s x 1 cm), eight
// products summed: 1e-14 W.
constexpr double kPowerRoundOff = 1e-14;

TEST(Distribute, LeverRuleEq11To14) {
  const Segment a{{0, 0, 0}, {6e-3, 0, 0}};
  const Vector3d f(0.1, -0.3, 2.0);
  // Contact at lambda1 = 1.5 mm from node 1, lambda2 = 4.5 mm from node 2.
  const auto l = distribute(a, 0.25, Vector3d(1.5e-3, 0, 1.2e-3), f);
  EXPECT_TRUE(l.f0.isApprox(0.75 * f, 1e-15));  // lambda2 / (lambda1 + lambda2)
  EXPECT_TRUE(l.f1.isApprox(0.25 * f, 1e-15));
}

TEST(Distribute, PreservesTotalForceAndTorqueAboutAnyPoint) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto v = [&] { return Vector3d(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 1000; ++i) {
    const Segment a{v() * 1e-2, v() * 1e-2};
    const double s = unit(rng);
    const Vector3d point = a.p0 + s * (a.p1 - a.p0) + v() * 1.2e-3;  // off the axis
    const Vector3d force = v();
    const Vector3d o = v() * 0.1;  // arbitrary reference point
    const auto l = distribute(a, s, point, force);
    // Scale: |x| ~ 0.1 m, |F| ~ 1 N -> torques ~0.1 N m, round-off ~1e-16.
    EXPECT_LT((l.f0 + l.f1 - force).norm(), test::kAbsRoundOff);
    const Vector3d torque =
        (a.p0 - o).cross(l.f0) + (a.p1 - o).cross(l.f1) + l.m0 + l.m1;
    EXPECT_LT((torque - (point - o).cross(force)).norm(), test::kAbsRoundOff);
  }
}

TEST(Distribute, PointVelocityIsPowerConsistentWithDistribution) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto v = [&] { return Vector3d(u(rng), u(rng), u(rng)); };
  for (int i = 0; i < 500; ++i) {
    const Segment a{v() * 1e-2, v() * 1e-2};
    const double s = unit(rng);
    const Vector3d point = a.p0 + s * (a.p1 - a.p0) + v() * 1.2e-3;
    const Vector3d force = v(), v0 = v(), v1 = v(), w0 = v() * 10, w1 = v() * 10;
    const auto l = distribute(a, s, point, force);
    const double node_power = l.f0.dot(v0) + l.f1.dot(v1) + l.m0.dot(w0) + l.m1.dot(w1);
    EXPECT_NEAR(force.dot(point_velocity(a, s, point, v0, v1, w0, w1)), node_power, kPowerRoundOff);
  }
  // Rigid translation and rigid rotation of a straight element: exact.
  const Segment a{{0, 0, 0}, {1, 0, 0}};
  const Vector3d w(0, 0, 2);
  const Vector3d p(0.3, 0.1, 0);
  // Nodes of a rigid body rotating about the origin: v_i = w x p_i, w_i = w.
  EXPECT_TRUE(point_velocity(a, 0.3, p, w.cross(a.p0), w.cross(a.p1), w, w)
                  .isApprox(w.cross(p), 1e-15));
}

TEST(Distribute, ForceThroughTheAxisNeedsNoNodeTorque) {
  const Segment a{{0, 0, 0}, {0, 0, 1}};
  const auto l = distribute(a, 0.4, Vector3d(0, 0, 0.4), Vector3d(1, 2, 0));
  EXPECT_EQ(l.m0.norm(), 0.0);
  EXPECT_EQ(l.m1.norm(), 0.0);
}

}  // namespace
}  // namespace fiberdem::contact
