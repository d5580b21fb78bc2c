// Joint rule: a contact on the hemisphere shared by two consecutive elements
// counts once; elements sharing a node never contact.
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "fiberdem/contact/joints.hpp"
#include "fiberdem/contact/kernel.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;
constexpr double r = 1.2e-3;
constexpr double lb = 6e-3;

std::vector<Segment> fiber(const std::vector<Vector3d>& nodes) {
  std::vector<Segment> e;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) e.push_back({nodes[i], nodes[i + 1]});
  return e;
}
JointNeighbors neighbors(const std::vector<Segment>& f, std::size_t i) {
  return {i > 0 ? &f[i - 1] : nullptr, i + 1 < f.size() ? &f[i + 1] : nullptr};
}

struct Tally {
  int touching = 0;  // element pairs with delta > 0
  int kept = 0;      // after the joint rule
  Vector3d force = Vector3d::Zero();
};
Tally contacts(const std::vector<Segment>& fa, const std::vector<Segment>& fb) {
  PairParams p;
  p.e_star = fiber_effective_modulus(6.35e6, 0.3);
  p.g_star = shear_effective_modulus(6.35e6, 0.3, 6.35e6, 0.3);
  Tally t;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    for (std::size_t j = 0; j < fb.size(); ++j) {
      const auto g = element_contact(fa[i], r, fb[j], r);
      if (!g) continue;
      ++t.touching;
      if (!owns_joint_contact(*g, fa[i], r, neighbors(fa, i), fb[j], r, neighbors(fb, j))) continue;
      ++t.kept;
      ContactHistory h;
      t.force += evaluate_contact(*g, p, r, 1e-5, Vector3d::Zero(), 1e-6, h).force_on_a;
    }
  }
  return t;
}

TEST(Joints, SharesNode) {
  EXPECT_TRUE(shares_node({0, 3}, {0, 4}));
  EXPECT_TRUE(shares_node({0, 4}, {0, 3}));
  EXPECT_TRUE(shares_node({1, 2}, {1, 2}));
  EXPECT_FALSE(shares_node({0, 3}, {0, 5}));
  EXPECT_FALSE(shares_node({0, 3}, {1, 4}));
}

TEST(Joints, FiberPressedExactlyOnAJointGetsOneContactForce) {
  const auto a = fiber({{0, 0, 0}, {lb, 0, 0}, {2 * lb, 0, 0}, {3 * lb, 0, 0}});
  const double delta = 1e-4;
  const double z = 2 * r - delta;
  // b crosses a's joint at x = lb, perpendicular, single element.
  const auto b = fiber({{lb, -lb / 2, z}, {lb, lb / 2, z}});
  const Tally t = contacts(a, b);
  EXPECT_EQ(t.touching, 2);  // both elements see the shared hemisphere
  EXPECT_EQ(t.kept, 1);
  // One hemisphere-cylinder contact (Eq. 17) of overlap delta, pushing a down.
  const double f17 = std::sqrt(8 * r / 27) * std::pow(0.974, -1.5) * 6.35e6 / 0.91 *
                     std::pow(delta, 1.5);
  EXPECT_NEAR(t.force.z(), -f17, 1e-12 * f17);
  // Both fibers with a joint at the crossing point.
  const auto b2 = fiber({{lb, -lb, z}, {lb, 0, z}, {lb, lb, z}});
  const Tally t2 = contacts(a, b2);
  EXPECT_EQ(t2.touching, 4);
  EXPECT_EQ(t2.kept, 1);
  EXPECT_NEAR(t2.force.z(), -std::sqrt(2 * r) / 3 * 6.35e6 / 0.91 * std::pow(delta, 1.5),
              1e-12);  // Eq. 16: hemisphere on hemisphere
}

TEST(Joints, CrossingNearAJointCountsOnce) {
  const auto a = fiber({{0, 0, 0}, {lb, 0, 0}, {2 * lb, 0, 0}});
  const double z = 2 * r - 1e-4;
  for (int k = -50; k <= 50; ++k) {
    const double x = lb + k * 2e-6;  // +-100 um around the joint, through it
    const auto b = fiber({{x, -lb / 2, z}, {x, lb / 2, z}});
    const auto bj = fiber({{x, -lb, z}, {x, 0, z}, {x, lb, z}});
    EXPECT_EQ(contacts(a, b).kept, 1) << x;
    EXPECT_EQ(contacts(a, bj).kept, 1) << x;
  }
}

TEST(Joints, ParallelFiberOverAJointSharesTheLineContact) {
  const auto a = fiber({{0, 0, 0}, {lb, 0, 0}, {2 * lb, 0, 0}});
  const double y = 2 * r - 5e-5;
  const auto b = fiber({{3e-3, y, 0}, {9e-3, y, 0}});
  const Tally t = contacts(a, b);
  EXPECT_EQ(t.kept, 2);  // two half line contacts (3 mm each), not a double count
}

TEST(Joints, RandomBentFibersNeverLoseAContact) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto make = [&](const Vector3d& start) {
      std::vector<Vector3d> nodes{start};
      Vector3d dir = Vector3d(n(rng), n(rng), n(rng)).normalized();
      for (int i = 0; i < 4; ++i) {
        dir = (dir + 0.4 * Vector3d(n(rng), n(rng), n(rng))).normalized();
        nodes.push_back(nodes.back() + lb * dir);
      }
      return fiber(nodes);
    };
    const auto a = make(Vector3d::Zero());
    const auto b = make(Vector3d(n(rng), n(rng), n(rng)) * 4e-3);
    const Tally t = contacts(a, b);
    if (t.touching == 0) continue;
    ++checked;
    EXPECT_GE(t.kept, 1) << trial;
    EXPECT_LE(t.kept, t.touching);
  }
  EXPECT_GT(checked, 50);
}

TEST(Joints, WallContactAtAJointCountsOnce) {
  const Plane floor{{0, 0, 0}, {0, 0, 1}};
  // A V-shaped fiber whose joint node dips into the floor.
  const double h = r - 1e-4;
  const auto a = fiber({{0, 0, h + 3e-3}, {lb, 0, h}, {2 * lb, 0, h + 3e-3}});
  int kept = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto g = plane_contact(a[i], r, floor);
    if (!g) continue;
    const auto prev = i > 0 ? plane_contact(a[i - 1], r, floor) : std::nullopt;
    if (owns_joint_wall_contact(*g, i + 1 < a.size(), prev)) ++kept;
  }
  EXPECT_EQ(kept, 1);
  // Lying flat: each element keeps its own parallel contact.
  const auto flat = fiber({{0, 0, h}, {lb, 0, h}, {2 * lb, 0, h}});
  kept = 0;
  for (std::size_t i = 0; i < flat.size(); ++i) {
    const auto g = plane_contact(flat[i], r, floor);
    ASSERT_TRUE(g);
    const auto prev = i > 0 ? plane_contact(flat[i - 1], r, floor) : std::nullopt;
    if (owns_joint_wall_contact(*g, i + 1 < flat.size(), prev)) ++kept;
  }
  EXPECT_EQ(kept, 2);
}

TEST(Joints, FiberAlongTheContainerWallTouchesAtEveryNodeOnce) {
  // A fiber bent along the inside of the container: nodes on a circle of
  // radius R - r + delta (with +-1 um jitter so that ends are never tied),
  // element middles off the wall (sagitta 0.11 mm). Every node is a separate
  // contact and must be counted exactly once.
  const InnerCylinder can{{0, 0, 0}, {0, 0, 1}, 0.04};
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> jitter(-1e-6, 1e-6);
  const double rho = 0.04 - r + 2e-5;
  const double step = 2 * std::asin(lb / (2 * rho));
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector3d> nodes;
    for (int k = 0; k <= 10; ++k) {
      const double rk = rho + jitter(rng);
      nodes.emplace_back(rk * std::cos(k * step), rk * std::sin(k * step), 0.02);
    }
    const auto f = fiber(nodes);
    int kept = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto all = inner_cylinder_contacts(f[i], r, can);
      EXPECT_EQ(all.count, 2);
      for (int c = 0; c < all.count; ++c) {
        const auto& g = all.items[static_cast<std::size_t>(c)];
        EXPECT_EQ(g.type, ContactType::wall_end);
        if (owns_joint_wall_contact(g, i + 1 < f.size(), false)) ++kept;
      }
    }
    EXPECT_EQ(kept, 11) << trial;
  }
}

}  // namespace
}  // namespace fiberdem::contact
