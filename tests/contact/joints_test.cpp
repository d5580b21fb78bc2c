// Joint rule: a contact on the hemisphere shared by two consecutive elements
// counts once; elements sharing a node never contact.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "contact/joints.hpp"
#include "contact/kernel.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;
constexpr double r = 1.2e-3;
constexpr double lb = 6e-3;
// Kinked joint: the overlap reaches the law through the test's
// z = (2 r - delta) / cos(k / 2) and the engine's projection onto each
// element, delta = 2 r - z cos(k / 2): a 20:1 cancellation, so an ulp of 2 r
// is 2.2e-15 of delta and 3.3e-15 of F ~ delta^1.5; measured 1.2e-15 (5, 15
// deg) and 4.0e-15 (30 deg) on 2026-12-22. 2e-14 relative on Eq. 19 (5x);
// a 1e-15 m error in the rod's height (1e-11 of F) fails it.
constexpr double kKinkedJointEq19 = 2e-14;

std::vector<Segment> fiber(const std::vector<Vector3d>& nodes) {
  std::vector<Segment> e;
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) e.push_back({nodes[i], nodes[i + 1]});
  return e;
}
ChainElement chain(const std::vector<Segment>& f, std::size_t i) {
  ChainElement c;
  c.seg = f[i];
  c.radius = r;
  if (i > 0) {
    c.prev = &f[i - 1];
    c.prev_has_prev = i > 1;
  }
  if (i + 1 < f.size()) {
    c.next = &f[i + 1];
    c.next_has_next = i + 2 < f.size();
  }
  return c;
}

struct Tally {
  int touching = 0;                                             // element pairs with delta > 0
  int kept = 0;                                                 // after the joint rule
  Vector3d force = Vector3d::Zero();                            // on fiber a
  std::vector<std::pair<std::size_t, std::size_t>> kept_pairs;  // element of a, of b
  int kept_of(std::size_t lo, std::size_t hi, bool a_side) const {
    int n = 0;
    for (const auto& [i, j] : kept_pairs) {
      const std::size_t e = a_side ? i : j;
      n += (e >= lo && e <= hi) ? 1 : 0;
    }
    return n;
  }
};
// Every element pair of the two fibers, fa's element as a (the engine's
// canonical order when fa's elements have the lower ids).
Tally contacts(const std::vector<Segment>& fa, const std::vector<Segment>& fb) {
  PairParams p;
  p.e_star = fiber_effective_modulus(6.35e6, 0.3);
  p.g_star = shear_effective_modulus(6.35e6, 0.3, 6.35e6, 0.3);
  Tally t;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    for (std::size_t j = 0; j < fb.size(); ++j) {
      if (element_contact(fa[i], r, fb[j], r)) ++t.touching;
      const auto g = chain_contact(chain(fa, i), chain(fb, j));
      if (!g) continue;
      ++t.kept;
      t.kept_pairs.emplace_back(i, j);
      ContactHistory h;
      t.force += evaluate_contact(*g, p, r, 1e-5, Vector3d::Zero(), 1e-6, h).force_on_a;
    }
  }
  return t;
}

// Eq. 19 (F_n^min, crossed cylinders, kappa 2.5, alpha 0.974) and Eq. 16,
// written out here from the paper, independently of normal_laws.hpp.
double eq19(double delta) {
  return 2.0 / 3.0 * 2.5 * std::sqrt(r) * std::pow(0.974, -1.5) * 6.35e6 / 0.91 *
         std::pow(delta, 1.5);
}
double eq16(double delta) { return std::sqrt(2 * r) / 3 * 6.35e6 / 0.91 * std::pow(delta, 1.5); }

TEST(Joints, SharesNode) {
  EXPECT_TRUE(shares_node({0, 3}, {0, 4}));
  EXPECT_TRUE(shares_node({0, 4}, {0, 3}));
  EXPECT_TRUE(shares_node({1, 2}, {1, 2}));
  EXPECT_FALSE(shares_node({0, 3}, {0, 5}));
  EXPECT_FALSE(shares_node({0, 3}, {1, 4}));
}

// A straight fiber's joint is the cylinder it geometrically is: a fiber
// pressed exactly onto it gets one contact with the crossed-cylinder law
// (Eq. 19 at 90 degrees), as in the middle of an element; only a fiber's
// free end is a hemisphere (Eq. 16 / 17).
TEST(Joints, FiberPressedExactlyOnAJointGetsTheCylinderLaw) {
  const auto a = fiber({{0, 0, 0}, {lb, 0, 0}, {2 * lb, 0, 0}, {3 * lb, 0, 0}});
  const double delta = 0.1 * r;
  const double z = 2 * r - delta;
  // Tolerance: the laws are evaluated in a different order of operations.
  constexpr double rel = 1e-12;
  // b crosses a's joint at x = lb, perpendicular, single element.
  const auto b = fiber({{lb, -lb / 2, z}, {lb, lb / 2, z}});
  const Tally t = contacts(a, b);
  EXPECT_EQ(t.touching, 2);  // both elements see the shared node
  EXPECT_EQ(t.kept, 1);
  EXPECT_NEAR(t.force.z(), -eq19(delta), rel * eq19(delta));
  // The same crossing in the middle of an element.
  const auto bm = fiber({{1.5 * lb, -lb / 2, z}, {1.5 * lb, lb / 2, z}});
  EXPECT_NEAR(contacts(a, bm).force.z(), -eq19(delta), rel * eq19(delta));
  // Both fibers with a joint at the crossing point.
  const auto b2 = fiber({{lb, -lb, z}, {lb, 0, z}, {lb, lb, z}});
  const Tally t2 = contacts(a, b2);
  EXPECT_EQ(t2.touching, 4);
  EXPECT_EQ(t2.kept, 1);
  EXPECT_NEAR(t2.force.z(), -eq19(delta), rel * eq19(delta));
  // Free ends are hemispheres: a's end node x = 0 on b2's joint (Eq. 17, 2.43x
  // the overlap of Eq. 19 at equal force), and the two free ends (Eq. 16).
  const auto tip = fiber({{-lb, 0, 0}, {0, 0, 0}});
  const auto b3 = fiber({{0, -lb, z}, {0, 0, z}, {0, lb, z}});
  const double f17 =
      std::sqrt(8 * r / 27) * std::pow(0.974, -1.5) * 6.35e6 / 0.91 * std::pow(delta, 1.5);
  EXPECT_NEAR(contacts(tip, b3).force.z(), -f17, rel * f17);
  const auto tip_c = fiber({{0, 0, z}, {0, lb, z}});
  EXPECT_NEAR(contacts(tip, tip_c).force.z(), -eq16(delta), rel * eq16(delta));
}

// A fiber of n_el elements of length lb whose direction turns by a kink
// angle drawn from [0, max_kink] about a random axis at every interior node.
std::vector<Vector3d> kinked_nodes(std::mt19937_64& rng, int n_el, double max_kink) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vector3d> nodes{Vector3d::Zero()};
  Vector3d dir = Vector3d(g(rng), g(rng), g(rng)).normalized();
  for (int k = 0; k < n_el; ++k) {
    nodes.push_back(nodes.back() + lb * dir);
    Vector3d axis = Vector3d(g(rng), g(rng), g(rng)).cross(dir).normalized();
    dir = Eigen::AngleAxisd(max_kink * u01(rng), axis) * dir;
  }
  return nodes;
}

// The frame of a joint: tangent (mean of the element directions) and the
// outer normal (away from the kink's centre of curvature).
struct JointFrame {
  Vector3d t, n_out, b;
};
JointFrame joint_frame(const std::vector<Vector3d>& nodes, std::size_t j) {
  const Vector3d up = (nodes[j] - nodes[j - 1]).normalized();
  const Vector3d un = (nodes[j + 1] - nodes[j]).normalized();
  JointFrame f;
  f.t = (up + un).normalized();
  Vector3d k = un - up;
  k -= k.dot(f.t) * f.t;
  f.n_out = k.norm() > 1e-9 ? Vector3d(-k.normalized()) : detail::any_perpendicular(f.t);
  f.b = f.t.cross(f.n_out);
  return f;
}

// The force on fiber a from a straight partner element crossing near node j
// at x(xi) = node + xi t + h n (n: offset direction), direction e; with
// a's elements first (order 0) or the partner first (order 1, force negated).
Tally crossing(const std::vector<Segment>& a, const Vector3d& x, const Vector3d& e, int order) {
  const auto b = fiber({x - lb * e, x + lb * e});
  if (order == 0) return contacts(a, b);
  Tally t = contacts(b, a);
  t.force = -t.force;
  return t;
}

// Issue 16: a crossing swept along a straight fiber through its joints at
// random angles gives one contact and the same force everywhere (the fiber
// is a uniform cylinder there); at offsets within +-1e-12 m of each node as
// well as in 5 um steps over +-0.3 mm; both element orders.
TEST(Joints, CrossingSweptThroughStraightJointsGivesAConstantForce) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> angle(0.1, 0.5 * std::numbers::pi);
  // The force is the same law at the same overlap everywhere: round-off only.
  constexpr double same_force = 1e-9;
  // Joints 2-4 of 6 elements: both elements at the joint continue on their
  // far side too, so L_c (Eq. 20) is the same everywhere (it shrinks
  // towards a free end, as it should).
  const auto nodes = kinked_nodes(rng, 6, 0.0);
  const auto a = fiber(nodes);
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t j = 2 + static_cast<std::size_t>(trial % 3);
    const JointFrame f = joint_frame(nodes, j);
    const double th = angle(rng);
    const Vector3d e = std::cos(th) * f.t + std::sin(th) * f.b;
    const Vector3d off = f.n_out;
    const double h = 2 * r - 0.1 * r;
    std::vector<double> xs;
    for (int k = -60; k <= 60; ++k) xs.push_back(k * 5e-6);
    for (double d : {-1e-12, -7e-13, -3e-13, -1e-13, 1e-13, 3e-13, 7e-13, 1e-12}) xs.push_back(d);
    std::sort(xs.begin(), xs.end());
    for (int order = 0; order < 2; ++order) {
      const double f0 = crossing(a, nodes[j] + h * off, e, order).force.norm();
      ASSERT_GT(f0, 0.0);
      for (double xi : xs) {
        const Tally t = crossing(a, nodes[j] + xi * f.t + h * off, e, order);
        EXPECT_EQ(t.kept, 1) << trial << " " << xi;
        EXPECT_NEAR(t.force.norm(), f0, same_force * f0) << trial << " " << xi << " " << order;
      }
    }
  }
}

// Issue 16: through kinks of 0-30 degrees, on the outer and the inner side,
// with a partner direction that makes the two elements' angles differ: one
// contact at every position, and no force jump above 1 % between
// neighbouring positions (0.2 um apart over +-0.6 mm, where the overlap
// itself changes by < 0.3 % per step, plus +-1e-12 m around the node);
// both element orders give equal and opposite forces. Crossing angles of
// 20-90 degrees (a fiber pressed onto another; a shallow partner lying along
// two elements of a kink more than half an element apart has two contacts
// by the rule, joints.hpp).
TEST(Joints, CrossingSweptThroughKinksIsContinuousAndCountsOnce) {
  std::mt19937_64 rng(1616);
  std::uniform_real_distribution<double> angle(0.35, 0.5 * std::numbers::pi);
  constexpr double max_jump = 0.01;   // the criterion
  constexpr double order_tol = 1e-9;  // the two orders: round-off only
  const double max_kink = 30.0 * std::numbers::pi / 180.0;
  int sweeps = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const auto nodes = kinked_nodes(rng, 4, max_kink);
    const auto a = fiber(nodes);
    const std::size_t j = 1 + static_cast<std::size_t>(trial % 3);
    const JointFrame f = joint_frame(nodes, j);
    for (const double side : {1.0, -1.0}) {
      const Vector3d off = (side * f.n_out + 0.3 * f.b).normalized();
      const double th = angle(rng);
      const Vector3d e = std::cos(th) * f.t + std::sin(th) * f.t.cross(off).normalized();
      const double h = 2 * r - 0.15 * r;
      std::vector<double> xs;
      for (int k = -3000; k <= 3000; ++k) xs.push_back(k * 2e-7);
      for (double d : {-1e-12, -3e-13, 3e-13, 1e-12}) xs.push_back(d);
      std::sort(xs.begin(), xs.end());
      double prev = -1.0;
      for (double xi : xs) {
        const Vector3d x = nodes[j] + xi * f.t + h * off;
        const Tally t0 = crossing(a, x, e, 0);
        const Tally t1 = crossing(a, x, e, 1);
        if (t0.touching == 0) {
          prev = -1.0;
          continue;
        }
        // Exactly one contact with the two elements at the joint (a far
        // element of a may be touched too, a separate contact).
        EXPECT_EQ(t0.kept_of(j - 1, j, true), 1) << trial << " side " << side << " xi " << xi;
        EXPECT_EQ(t1.kept_of(j - 1, j, false), 1) << trial << " side " << side << " xi " << xi;
        const double fn = t0.force.norm();
        EXPECT_LE((t0.force - t1.force).norm(), order_tol * fn) << trial << " xi " << xi;
        if (prev > 0.0) {
          EXPECT_LE(std::abs(fn - prev), max_jump * prev)
              << trial << " side " << side << " xi " << xi;
        }
        prev = fn;
      }
      ++sweeps;
    }
  }
  EXPECT_EQ(sweeps, 16);
}

// Issue 16: a rod pressed into the inner side of a kink touches both
// cylinders; the fiber is one body, so it is one contact whose force is that
// of the deeper element's overlap (not the sum of two).
TEST(Joints, RodInTheInnerSideOfAKinkIsOneContact) {
  for (const double kink_deg : {5.0, 15.0, 30.0}) {
    const double k = kink_deg * std::numbers::pi / 180.0;
    // A V in the x-z plane opening upwards, joint at the origin.
    const Vector3d up(std::cos(0.5 * k), 0, -std::sin(0.5 * k));
    const Vector3d un(std::cos(0.5 * k), 0, std::sin(0.5 * k));
    const auto a = fiber({-2 * lb * up, -lb * up, Vector3d::Zero(), lb * un, 2 * lb * un});
    // The rod along y, above the joint at the height that gives each
    // element the overlap delta (equal by symmetry).
    const double delta = 0.1 * r;
    const double z = (2 * r - delta) / std::cos(0.5 * k);
    const auto b = fiber({{0, -lb / 2, z}, {0, lb / 2, z}});
    const Tally t = contacts(a, b);
    EXPECT_EQ(t.touching, 2) << kink_deg;
    EXPECT_EQ(t.kept, 1) << kink_deg;
    // Each element alone: Eq. 19 at delta (90 degrees to either element)
    // along its own normal; one body: the same magnitude along the bisector.
    EXPECT_NEAR(t.force.norm(), eq19(delta), kKinkedJointEq19 * eq19(delta)) << kink_deg;
    EXPECT_NEAR(t.force.z(), -eq19(delta), kKinkedJointEq19 * eq19(delta)) << kink_deg;
  }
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
