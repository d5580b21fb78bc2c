// VerletList against a brute-force all-pairs filter, the Verlet guarantee
// under random motion, exclusions, determinism over thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <tuple>
#include <vector>

#include <omp.h>

#include "fiber_scene.hpp"
#include "neighbor/segment_distance.hpp"
#include "neighbor/verlet_list.hpp"

namespace fiberdem::neighbor {
namespace {

using Eigen::Vector3d;
using testing::FiberScene;

// The paper's fiber: r = 1.2 mm, 11 nodes, 60 mm tip to tip (l_b = 5.76 mm).
constexpr double kR = 1.2e-3;
constexpr double kLb = 5.76e-3;
constexpr int kNodes = 11;

std::vector<Pair> build_pairs(VerletList& list, const FiberScene& s, double skin) {
  Options opt;
  opt.skin = skin;
  list.build(s.nodes, s.elements, s.radius, opt);
  return {list.pairs().begin(), list.pairs().end()};
}

bool same_fiber_nonadjacent_present(const std::vector<Pair>& pairs, int elements_per_fiber) {
  return std::any_of(pairs.begin(), pairs.end(), [&](const Pair& p) {
    const auto e = static_cast<std::uint32_t>(elements_per_fiber);
    return p.first / e == p.second / e;
  });
}

// (seed, curl, skin): dense scenes (solid fraction ~0.25 counting overlaps),
// straight to tightly folded, skin from zero to larger than the radius.
class MatchesBruteForce : public ::testing::TestWithParam<std::tuple<int, double, double>> {};

TEST_P(MatchesBruteForce, OnRandomDenseFiberScenes) {
  const auto [seed, curl, skin] = GetParam();
  const FiberScene s =
      testing::random_scene(60, kNodes, kLb, kR, 0.04, curl, static_cast<std::uint64_t>(seed));
  VerletList list;
  const std::vector<Pair> got = build_pairs(list, s, skin);
  const std::vector<Pair> ref = testing::brute_force_pairs(s, skin);
  ASSERT_FALSE(ref.empty());
  EXPECT_EQ(got, ref);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  if (curl >= 1.0) {  // the folded scenes must exercise same-fiber pairs
    EXPECT_TRUE(same_fiber_nonadjacent_present(ref, kNodes - 1));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, MatchesBruteForce,
                         ::testing::Combine(::testing::Values(1, 2, 3),
                                            ::testing::Values(0.0, 0.4, 1.5),
                                            ::testing::Values(0.0, 0.3e-3, 3e-3)));

TEST(VerletList, MatchesBruteForceWithHairpinsAndMixedRadii) {
  FiberScene s = testing::random_scene(30, kNodes, kLb, kR, 0.03, 0.8, 7);
  testing::add_hairpin(s, Vector3d(0.01, 0.01, 0.01), 5, kLb, 2.5 * kR, kR);
  testing::add_hairpin(s, Vector3d(0.0, 0.02, 0.015), 5, kLb, 1.9 * kR, kR);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.3, 2.0);
  for (double& r : s.radius) {
    r *= u(rng);  // the cell size must follow the largest element
  }
  VerletList list;
  const double skin = 0.5e-3;
  EXPECT_EQ(build_pairs(list, s, skin), testing::brute_force_pairs(s, skin));
}

TEST(VerletList, SceneOfArbitraryExtentMatchesBruteForce) {
  // A dense bed plus fibers hundreds of metres away on both sides: the grid
  // box comes from the data and memory follows the occupied cells.
  FiberScene s = testing::random_scene(40, kNodes, kLb, kR, 0.04, 0.5, 11);
  std::mt19937_64 rng(5);
  testing::add_fiber(s, Vector3d(900.0, -3.0, 2.0), kNodes, kLb, kR, 0.5, rng);
  testing::add_fiber(s, Vector3d(-450.0, 1e3, -7.0), kNodes, kLb, kR, 0.5, rng);
  testing::add_fiber(s, Vector3d(-450.0, 1e3, -7.0 + kR), kNodes, kLb, kR, 0.5, rng);
  VerletList list;
  const double skin = 0.4e-3;
  EXPECT_EQ(build_pairs(list, s, skin), testing::brute_force_pairs(s, skin));
  EXPECT_LE(list.num_cells(), s.elements.size());
}

TEST(VerletList, SceneWiderThanTheCellCapGrowsTheCells) {
  // 1e5 m / 8.5 mm is ~1.2e7 cells per axis, above CellGrid::kMaxCellsPerAxis:
  // the cell size must grow (then the dense bed shares few cells, still exact).
  FiberScene s = testing::random_scene(30, kNodes, kLb, kR, 0.03, 0.5, 13);
  std::mt19937_64 rng(6);
  testing::add_fiber(s, Vector3d(1e5, 0.0, 0.0), kNodes, kLb, kR, 0.5, rng);
  testing::add_fiber(s, Vector3d(1e5, 0.0, 2.0 * kR), kNodes, kLb, kR, 0.5, rng);
  VerletList list;
  const double skin = 0.4e-3;
  EXPECT_EQ(build_pairs(list, s, skin), testing::brute_force_pairs(s, skin));
  EXPECT_GE(list.cell_size(), 1e5 / static_cast<double>(CellGrid::kMaxCellsPerAxis));
}

TEST(VerletList, ExcludesOnlyElementsSharingANode) {
  // Z-shaped fiber of three elements folded flat: every element is within
  // the cutoff of every other, but 0-1 and 1-2 share a node.
  FiberScene s;
  s.nodes = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 0.1, 0), Vector3d(1, 0.2, 0)};
  s.elements = {{0, 1}, {1, 2}, {2, 3}};
  s.radius = {0.1, 0.1, 0.1};
  VerletList list;
  const std::vector<Pair> got = build_pairs(list, s, 0.0);
  EXPECT_EQ(got, (std::vector<Pair>{{0, 2}}));
}

TEST(VerletList, ExcludesSharedNodesInAnyOrientation) {
  // Elements whose shared node is node0/node0, node1/node1 or node0/node1;
  // all elements lie within the cutoff (2 r = 1.2) of each other.
  FiberScene s;
  s.nodes = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(1, 0.1, 0), Vector3d(0, 0.1, 0),
             Vector3d(0.5, 0.05, 0.05)};
  s.elements = {{0, 1}, {2, 1}, {0, 3}, {4, 0}, {2, 3}};
  s.radius.assign(5, 0.6);
  VerletList list;
  const std::vector<Pair> expected = {{0, 4}, {1, 2}, {1, 3}, {3, 4}};
  EXPECT_EQ(build_pairs(list, s, 0.0), expected);
  EXPECT_EQ(testing::brute_force_pairs(s, 0.0), expected);
}

TEST(VerletList, CutoffIsStrictAndBoxPrefilterIsConservative) {
  // Parallel axes at distance exactly r_i + r_j + skin = 0.75 (exact in
  // binary): not a candidate; a hair closer: a candidate.
  FiberScene s;
  s.nodes = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 0.75, 0), Vector3d(1, 0.75, 0)};
  s.elements = {{0, 1}, {2, 3}};
  s.radius = {0.25, 0.25};
  VerletList list;
  EXPECT_TRUE(build_pairs(list, s, 0.25).empty());
  s.nodes[2].y() = s.nodes[3].y() = std::nextafter(0.75, 0.0);
  EXPECT_EQ(build_pairs(list, s, 0.25), (std::vector<Pair>{{0, 1}}));
}

TEST(VerletList, StructureOfArraysOverloadGivesSamePairs) {
  const FiberScene s = testing::random_scene(50, kNodes, kLb, kR, 0.04, 0.5, 21);
  std::vector<double> x, y, z;
  for (const Vector3d& p : s.nodes) {
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
  }
  Options opt;
  opt.skin = 0.5e-3;
  VerletList aos;
  VerletList soa;
  aos.build(s.nodes, s.elements, s.radius, opt);
  soa.build(x, y, z, s.elements, s.radius, opt);
  EXPECT_TRUE(
      std::equal(aos.pairs().begin(), aos.pairs().end(), soa.pairs().begin(), soa.pairs().end()));
  EXPECT_FALSE(soa.needs_rebuild(x, y, z));
  x[3] += 0.26e-3;
  EXPECT_FALSE(soa.needs_rebuild(x, y, z));  // one node, 0.52 skin
  y[7] += 0.25e-3;
  EXPECT_TRUE(soa.needs_rebuild(x, y, z));  // two nodes, 1.02 skin
}

TEST(VerletList, OutputIndependentOfThreadCount) {
  const FiberScene s = testing::random_scene(200, kNodes, kLb, kR, 0.05, 0.7, 31);
  const int saved = omp_get_max_threads();
  Options opt;
  opt.skin = 0.6e-3;
  opt.min_parallel_elements = 0;  // force the threaded path on this small scene
  auto run = [&](VerletList& list, int threads) {
    omp_set_num_threads(threads);
    list.build(s.nodes, s.elements, s.radius, opt);
    return std::vector<Pair>(list.pairs().begin(), list.pairs().end());
  };
  VerletList one;
  VerletList two;
  const std::vector<Pair> p1 = run(one, 1);
  const std::vector<Pair> p2 = run(two, 2);
  const std::vector<Pair> p2again = run(two, 2);
  const std::vector<Pair> p1after2 = run(two, 1);  // buffers sized for 2, used by 1
  omp_set_num_threads(1);
  opt.threads = 2;  // explicit team size overrides the OpenMP default
  VerletList explicit_two;
  const std::vector<Pair> p2explicit = run(explicit_two, 1);
  omp_set_num_threads(saved);
  EXPECT_EQ(p1, p2explicit);
  ASSERT_FALSE(p1.empty());
  EXPECT_EQ(p1, p2);
  EXPECT_EQ(p1, p2again);
  EXPECT_EQ(p1, p1after2);
  EXPECT_EQ(p2, testing::brute_force_pairs(s, opt.skin));
  EXPECT_EQ(one.distance_tests(), two.distance_tests());
  EXPECT_EQ(one.box_tests(), two.box_tests());
  // Half shell: each box pair is scanned at most once.
  const std::size_t n = s.elements.size();
  EXPECT_LE(one.box_tests(), n * (n - 1) / 2);
  EXPECT_GE(one.box_tests(), one.distance_tests());
}

TEST(VerletList, NeedsRebuildWhenTheTwoLargestMovesExceedTheSkin) {
  FiberScene s = testing::random_scene(10, kNodes, kLb, kR, 0.04, 0.3, 41);
  VerletList list;
  EXPECT_TRUE(list.needs_rebuild(s.nodes));  // never built
  const double skin = 1e-3;
  build_pairs(list, s, skin);
  EXPECT_FALSE(list.needs_rebuild(s.nodes));
  const Vector3d dir = Vector3d(1, 2, -2) / 3.0;
  // One node alone may move up to the whole skin (its partner did not move).
  s.nodes[17] += 0.9 * skin * dir;
  EXPECT_FALSE(list.needs_rebuild(s.nodes));
  s.nodes[40] -= 0.09 * skin * dir;  // 0.99 skin together
  EXPECT_FALSE(list.needs_rebuild(s.nodes));
  s.nodes[40] -= 0.02 * skin * dir;  // 1.01 skin
  EXPECT_TRUE(list.needs_rebuild(s.nodes));
  s.nodes[40] += 0.11 * skin * dir;  // back: 0.9 again
  EXPECT_FALSE(list.needs_rebuild(s.nodes));
  s.nodes[17] += 0.11 * skin * dir;  // one node alone beyond the skin
  EXPECT_TRUE(list.needs_rebuild(s.nodes));
  s.nodes.pop_back();
  EXPECT_TRUE(list.needs_rebuild(s.nodes));  // node count changed
  EXPECT_EQ(list.builds(), 1U);
}

// The criterion is tight: two elements just outside the cutoff, each pushed
// rigidly towards the other by half the skin, touch exactly when the moves
// sum past the skin, and that is when a rebuild is asked for. Split 0.7 /
// 0.3 it is conservative (the two largest moves are both nodes of the faster
// element): the rebuild comes when the gap has closed by skin / 1.4, before
// any contact.
TEST(VerletList, TwoElementsClosingTheSkinTogetherForceTheRebuild) {
  const double skin = 0.6e-3;
  const double gap = 2 * kR + skin + 1e-9;  // axis distance at the build: not a candidate
  for (const double share : {0.5, 0.7}) {
    FiberScene s;
    s.nodes = {Vector3d(0, 0, 0), Vector3d(kLb, 0, 0), Vector3d(0, gap, 0), Vector3d(kLb, gap, 0)};
    s.elements = {Element{0, 1}, Element{2, 3}};
    s.radius = {kR, kR};
    VerletList list;
    EXPECT_TRUE(build_pairs(list, s, skin).empty());
    const auto move = [&](double total) {  // close the gap by `total`, split by share
      FiberScene m = s;
      for (const std::size_t k : {std::size_t{0}, std::size_t{1}}) m.nodes[k].y() += share * total;
      for (const std::size_t k : {std::size_t{2}, std::size_t{3}}) m.nodes[k].y() -= (1 - share) * total;
      return m;
    };
    // The rebuild threshold of the closing distance: skin when both move
    // alike, skin / (2 share) when the faster element holds d1 and d2.
    const double threshold = share == 0.5 ? skin : skin / (2 * share);
    EXPECT_FALSE(list.needs_rebuild(move(threshold - 1e-12).nodes)) << share;
    EXPECT_TRUE(list.needs_rebuild(move(threshold + 2e-9).nodes)) << share;
    const FiberScene touching = move(skin + 2e-9);  // now overlapping by 1e-9
    EXPECT_LT((touching.nodes[2] - touching.nodes[0]).y(), 2 * kR);
    EXPECT_TRUE(list.needs_rebuild(touching.nodes)) << share;
  }
}

TEST(VerletList, EveryContactIsListedUnderRandomMotion) {
  // Verlet guarantee: rebuild only when needs_rebuild() says so, and check at
  // every step that all pairs with axis distance < r_i + r_j are listed.
  FiberScene s = testing::random_scene(30, kNodes, kLb, kR, 0.03, 1.0, 51);
  const double skin = 0.6e-3;
  Options opt;
  opt.skin = skin;
  std::mt19937_64 rng(52);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Each fiber drifts with its own velocity plus per-node jitter, so some
  // nodes cross skin/2 within a few steps and others slowly.
  std::vector<Vector3d> drift(s.nodes.size());
  for (std::size_t f = 0; f < s.nodes.size(); f += kNodes) {
    const Vector3d v = 0.04 * skin * Vector3d(u(rng), u(rng), u(rng));
    for (std::size_t k = f; k < f + kNodes; ++k) {
      drift[k] = v;
    }
  }
  VerletList list;
  list.build(s.nodes, s.elements, s.radius, opt);
  constexpr int kSteps = 300;
  std::size_t contacts_checked = 0;
  for (int step = 0; step < kSteps; ++step) {
    for (std::size_t k = 0; k < s.nodes.size(); ++k) {
      s.nodes[k] += drift[k] + 0.03 * skin * Vector3d(u(rng), u(rng), u(rng));
    }
    if (list.needs_rebuild(s.nodes)) {
      list.build(s.nodes, s.elements, s.radius, opt);
    }
    const auto listed = list.pairs();
    // Actual contacts: skin 0 reference.
    for (const Pair& c : testing::brute_force_pairs(s, 0.0)) {
      ++contacts_checked;
      ASSERT_TRUE(std::binary_search(listed.begin(), listed.end(), c))
          << "step " << step << " missing pair " << c.first << "," << c.second;
    }
  }
  RecordProperty("builds", static_cast<int>(list.builds()));
  RecordProperty("contacts_checked", static_cast<int>(contacts_checked));
  EXPECT_GT(contacts_checked, 1000U);                              // the check is not vacuous
  EXPECT_GT(list.builds(), 5U);                                    // rebuilds were triggered...
  EXPECT_LT(list.builds(), static_cast<std::size_t>(kSteps / 2));  // ...but not every step
}

TEST(VerletList, ReusesStorageWhenSizesDoNotChange) {
  const FiberScene s = testing::random_scene(80, kNodes, kLb, kR, 0.04, 0.5, 61);
  VerletList list;
  build_pairs(list, s, 0.5e-3);
  const Pair* before = list.pairs().data();
  build_pairs(list, s, 0.5e-3);
  EXPECT_EQ(list.pairs().data(), before);
  EXPECT_EQ(list.builds(), 2U);
}

TEST(VerletList, EmptyAndSingleElementScenes) {
  FiberScene s;
  VerletList list;
  EXPECT_TRUE(build_pairs(list, s, 1e-3).empty());
  s.nodes = {Vector3d(0, 0, 0), Vector3d(1, 0, 0)};
  s.elements = {{0, 1}};
  s.radius = {0.1};
  EXPECT_TRUE(build_pairs(list, s, 1e-3).empty());
  EXPECT_EQ(list.num_cells(), 1U);
}

TEST(Options, ValidateNamesKeyValueAndRule) {
  Options opt;
  EXPECT_TRUE(opt.validate().empty());
  opt.skin = -0.1;
  EXPECT_EQ(opt.validate(), "neighbor.skin = -0.1: must be finite and >= 0");
  opt.skin = 0.0;
  opt.threads = -1;
  EXPECT_EQ(opt.validate(), "neighbor.threads = -1: must be >= 0 (0 = OpenMP default)");
}

}  // namespace
}  // namespace fiberdem::neighbor
