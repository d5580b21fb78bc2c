// The stacked beds of `fiberdem bench growth_*` (dem/app/stack_bed.hpp,
// issue 22 item 6): the fiber count is exact, the kept fibers are the lowest
// of the stack, copies are rigid turns + lifts of the bed (bond vectors
// included), and the stacked bed is a valid start (no overlap, all inside
// the container) by the scene's own t = 0 check, which shares no code with
// the stacking.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "fiberdem/model/scene.hpp"
#include "scene_builder.hpp"
#include "stack_bed.hpp"

namespace fiberdem {
namespace {

constexpr double kR = 1.2e-3, kL = 0.06, kContainer = 0.04;
constexpr std::size_t kNodes = 11, kFibers = 30;
// Positions after a turn and a lift: round-off of a few operations on
// coordinates of ~0.1 m.
constexpr double kPosRoundOff = 1e-14;

// A loose bed of kFibers slightly bent fibers in layers 2.6 r apart (each
// fiber rises less than 0.5 r along its length, so no two overlap), inside
// the container and on the floor, listed in random order. Bond axes are the
// chains' unit tangents, shear forces perpendicular to them.
struct Bed {
  std::vector<Vec3> x;
  std::vector<BondState> bonds;
};
Bed make_bed() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::size_t> layer(kFibers);
  for (std::size_t i = 0; i < kFibers; ++i) layer[i] = i;
  std::shuffle(layer.begin(), layer.end(), rng);
  Bed b;
  const double lb = (kL - 2 * kR) / (kNodes - 1);
  for (std::size_t i = 0; i < kFibers; ++i) {
    const double phi = 2 * std::numbers::pi * u(rng);
    const Vec3 dir(std::cos(phi), std::sin(phi), 0.0), side(-std::sin(phi), std::cos(phi), 0.0);
    const double off = (kContainer - kL / 2 - 2 * kR) * u(rng);  // centre off the axis
    const Vec3 c = off * side + Vec3(0, 0, kR + 2.6 * kR * static_cast<double>(layer[i]));
    const double rise = 0.4 * kR * u(rng), bend = 2 * kR * (u(rng) - 0.5);
    for (std::size_t k = 0; k < kNodes; ++k) {
      const double s = static_cast<double>(k) / (kNodes - 1);  // 0..1 along the fiber
      b.x.push_back(c + dir * (s - 0.5) * lb * (kNodes - 1) + side * bend * std::sin(std::numbers::pi * s) +
                    Vec3(0, 0, rise * s));
    }
    for (std::size_t k = 0; k + 1 < kNodes; ++k) {
      const Vec3 t = (b.x[i * kNodes + k + 1] - b.x[i * kNodes + k]).normalized();
      BondState s{};
      s.axis = t;
      s.shear_force = 0.1 * t.cross(Vec3::UnitZ()).normalized();
      s.bend_moment = 1e-4 * t.cross(s.shear_force);
      s.twist_moment = 1e-5 * static_cast<double>(k);
      b.bonds.push_back(s);
    }
  }
  return b;
}

double zmin(const std::vector<Vec3>& x, std::size_t f) {
  double z = x[f * kNodes].z();
  for (std::size_t k = 0; k < kNodes; ++k) z = std::min(z, x[f * kNodes + k].z());
  return z;
}
double zmax(const std::vector<Vec3>& x, std::size_t f) {
  double z = x[f * kNodes].z();
  for (std::size_t k = 0; k < kNodes; ++k) z = std::max(z, x[f * kNodes + k].z());
  return z;
}
double centre(const std::vector<Vec3>& x, std::size_t f) {
  double z = 0.0;
  for (std::size_t k = 0; k < kNodes; ++k) z += x[f * kNodes + k].z();
  return z / kNodes;
}

TEST(StackBed, KeepsTheLowestFibersOfRigidlyTurnedLiftedCopies) {
  const Bed bed = make_bed();
  const double clearance = 1e-5, angle = 2.4;
  for (const std::size_t count : {std::size_t{7}, kFibers, std::size_t{70}, std::size_t{91}}) {
    const app::StackedBed st = app::stack_bed(bed.x, bed.bonds, kNodes, kR, count, clearance, angle);
    ASSERT_EQ(st.x.size(), count * kNodes);
    ASSERT_EQ(st.bonds.size(), count * (kNodes - 1));
    ASSERT_EQ(st.source.size(), count);
    EXPECT_EQ(st.copies, (count + kFibers - 1) / kFibers);
    // Each kept fiber is its source turned by copy x angle about z and lifted
    // by copy x shift: same shape, node by node.
    for (std::size_t i = 0; i < count; ++i) {
      const double a = angle * static_cast<double>(st.copy[i]);
      const Eigen::Matrix3d rot = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
      const Vec3 lift(0, 0, st.shift * static_cast<double>(st.copy[i]));
      for (std::size_t k = 0; k < kNodes; ++k)
        EXPECT_LT((st.x[i * kNodes + k] - (rot * bed.x[st.source[i] * kNodes + k] + lift)).norm(), kPosRoundOff);
      for (std::size_t k = 0; k + 1 < kNodes; ++k) {
        const BondState& s = st.bonds[i * (kNodes - 1) + k];
        const BondState& o = bed.bonds[st.source[i] * (kNodes - 1) + k];
        // The bond's axis is still its chain's tangent; the shear force still
        // perpendicular, of the same size; the scalar twist unchanged.
        const Vec3 t = (st.x[i * kNodes + k + 1] - st.x[i * kNodes + k]).normalized();
        EXPECT_LT((s.axis - t).norm(), 1e-12);
        EXPECT_LT(std::abs(s.shear_force.dot(t)), 1e-13);
        EXPECT_NEAR(s.shear_force.norm(), o.shear_force.norm(), 1e-15);
        EXPECT_LT((s.bend_moment - rot * o.bend_moment).norm(), 1e-18);
        EXPECT_EQ(s.twist_moment, o.twist_moment);
      }
    }
    // The lowest `count` of the whole stack, by brute force over all its
    // fibers: no fiber left out has a lower centre than a kept one.
    double kept_max = -1e9;
    for (std::size_t i = 0; i < count; ++i) kept_max = std::max(kept_max, centre(st.x, i));
    std::vector<std::vector<bool>> kept(st.copies, std::vector<bool>(kFibers, false));
    for (std::size_t i = 0; i < count; ++i) kept[st.copy[i]][st.source[i]] = true;
    for (std::size_t c = 0; c < st.copies; ++c)
      for (std::size_t f = 0; f < kFibers; ++f) {
        if (kept[c][f]) continue;
        EXPECT_GT(centre(bed.x, f) + st.shift * static_cast<double>(c), kept_max) << "copy " << c << " fiber " << f;
      }
    // Copies in stack order, each in the bed's fiber order.
    for (std::size_t i = 1; i < count; ++i)
      EXPECT_TRUE(st.copy[i - 1] < st.copy[i] || (st.copy[i - 1] == st.copy[i] && st.source[i - 1] < st.source[i]));
    // Envelopes of fibers of different copies are at least `clearance` apart
    // in height (hence apart).
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t j = 0; j < count; ++j)
        if (st.copy[j] == st.copy[i] + 1) {
          EXPECT_GE((zmin(st.x, j) - kR) - (zmax(st.x, i) + kR), clearance * (1 - 1e-9));
        }
  }
}

TEST(StackBed, TheStackedBedIsAValidStartInTheContainer) {
  // The scene's t = 0 check (Scene::check_initial_state: segment distances
  // of every pair, nodes against the floor and the cylinder) on the stacked
  // bed of 70 fibers in the 80 mm cell.
  const Bed bed = make_bed();
  const app::StackedBed st = app::stack_bed(bed.x, bed.bonds, kNodes, kR, 70, 1e-5, 2.4);
  test::SceneBuilder b;
  b.plane("floor", Vec3::Zero(), Vec3::UnitZ())
      .wall(test::cylinder_wall("container", Vec3::Zero(), Vec3::UnitZ(), kContainer));
  for (std::size_t i = 0; i < 70; ++i) {
    FiberSpec f = test::straight_fiber(st.x[i * kNodes], Vec3::UnitX(), static_cast<int>(kNodes), kL, kR);
    f.positions.assign(st.x.begin() + static_cast<std::ptrdiff_t>(i * kNodes),
                       st.x.begin() + static_cast<std::ptrdiff_t>((i + 1) * kNodes));
    b.fiber(f);
  }
  Scene s = b.build();
  s.contact.fiber_fiber = true;
  const auto issue = s.check_initial_state();
  EXPECT_FALSE(issue.has_value()) << (issue ? issue->text() : "");
  // The check can fail: the same bed with the copies' clearance taken away
  // by moving one fiber of copy 1 onto a fiber of copy 0 is refused.
  Scene bad = s;
  bad.fibers[40].positions = bad.fibers[0].positions;
  EXPECT_TRUE(bad.check_initial_state().has_value());
}

TEST(StackBed, RefusesInconsistentInput) {
  const Bed bed = make_bed();
  EXPECT_THROW(app::stack_bed(bed.x, bed.bonds, kNodes, kR, 0, 1e-5, 1.0), std::invalid_argument);
  EXPECT_THROW(app::stack_bed(bed.x, bed.bonds, 7, kR, 10, 1e-5, 1.0), std::invalid_argument);
  EXPECT_THROW(app::stack_bed(bed.x, std::span<const BondState>(bed.bonds).first(5), kNodes, kR, 10, 1e-5, 1.0),
               std::invalid_argument);
  EXPECT_THROW(app::stack_bed(bed.x, bed.bonds, kNodes, kR, 10, -1.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace fiberdem
