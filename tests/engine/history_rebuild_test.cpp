// Contact history and the Verlet list: rebuilding the candidate list must not
// change a single bit of the stored Mindlin forces (they are carried by pair
// identity), and a contact that opens must lose its history.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <utility>

#include "engine/contact_engine.hpp"
#include "engine_scenes.hpp"
#include "scene_builder.hpp"

namespace fiberdem {
namespace {

using test::SceneBuilder;

using PairKey = std::pair<std::uint32_t, std::uint32_t>;

const ContactEngine& engine(const Simulation& s) {
  return *s.contacts();
}
ContactEngine& engine(Simulation& s) { return *s.contacts(); }

std::map<PairKey, Eigen::Vector3d> active_histories(const Simulation& s) {
  std::map<PairKey, Eigen::Vector3d> out;
  for (const auto& p : engine(s).pairs())
    if (p.active) out[{p.i, p.j}] = p.history.tangential_force;
  return out;
}

bool bitwise_equal(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

// Positions, velocities and spins bit for bit.
void expect_same_nodes(const Simulation& a, const Simulation& b) {
  EXPECT_EQ(std::memcmp(a.nodes().x.data(), b.nodes().x.data(), a.nodes().x.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.nodes().v.data(), b.nodes().v.data(), a.nodes().v.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.nodes().w.data(), b.nodes().w.data(), a.nodes().w.size() * sizeof(Vec3)), 0);
}
// ... and the active pairs' stored tangential forces.
void expect_same_state(const Simulation& a, const Simulation& b) {
  expect_same_nodes(a, b);
  const auto ha = active_histories(a), hb = active_histories(b);
  ASSERT_EQ(ha.size(), hb.size());
  for (const auto& [key, f] : ha) EXPECT_TRUE(bitwise_equal(f, hb.at(key)));
}

TEST(ContactHistory, ForcedRebuildsKeepStickingHistoriesBitwise) {
  const Scene scene = test::pour_scene(60);
  Simulation a(scene), b(scene);
  for (int k = 0; k < 1500; ++k) {
    a.step();
    b.step();
  }
  int sticking = 0;
  for (const auto& p : engine(a).pairs())
    if (p.active && p.sticking && p.history.tangential_force.norm() > 0.0) ++sticking;
  ASSERT_GT(sticking, 5) << "the test needs sticking contacts with a stored force";

  // b rebuilds its candidate list before every one of the next 200 steps.
  const std::size_t builds_before = engine(b).rebuilds();
  for (int k = 0; k < 200; ++k) {
    engine(b).force_rebuild();
    a.step();
    b.step();
    const auto ha = active_histories(a), hb = active_histories(b);
    ASSERT_EQ(ha.size(), hb.size()) << "step " << a.step_count();
    for (const auto& [key, f] : ha) {
      const auto it = hb.find(key);
      ASSERT_NE(it, hb.end());
      ASSERT_TRUE(bitwise_equal(f, it->second))
          << "pair (" << key.first << ", " << key.second << ") at step " << a.step_count();
    }
  }
  EXPECT_EQ(engine(b).rebuilds(), builds_before + 200);
  EXPECT_EQ(std::memcmp(a.nodes().x.data(), b.nodes().x.data(), a.nodes().x.size() * sizeof(Vec3)), 0);
}

TEST(ContactHistory, OpenedContactLosesItsHistory) {
  const Scene scene = test::pour_scene(60);
  Simulation sim(scene);
  std::map<PairKey, Eigen::Vector3d> previous;
  int opened_with_history = 0;
  for (int k = 0; k < 2500; ++k) {
    sim.step();
    if (k % 50 == 0) engine(sim).force_rebuild();  // also through rebuilds
    for (const auto& p : engine(sim).pairs()) {
      if (p.active) continue;
      // Inactive slots hold no history at all.
      ASSERT_EQ(p.history.tangential_force.squaredNorm(), 0.0)
          << "pair (" << p.i << ", " << p.j << ") inactive with a stored force at step " << k;
      const auto it = previous.find({p.i, p.j});
      if (it != previous.end() && it->second.squaredNorm() > 0.0) ++opened_with_history;
    }
    previous = active_histories(sim);
  }
  // The pour opens many contacts that had a stored force: the check above
  // did see them.
  EXPECT_GT(opened_with_history, 10);
}

TEST(ContactHistory, LiftedOffPairHasNoStoredForce) {
  // Two crossed single-element fibers (one clamped): pressed and sheared
  // (stored force), then lifted apart: the slot stays in the list but its
  // stored force is exactly zero.
  const double r = FiberSpec{}.radius;
  Scene s = SceneBuilder()
                .fiber_contacts()
                .fixed_rod(Eigen::Vector3d(-0.005, 0.0, 0.0), Eigen::Vector3d::UnitX(), 2, 0.01)
                .straight_fiber(Eigen::Vector3d(0.0, -0.005, 2.0 * r - 2e-5),  // 20 um overlap
                                Eigen::Vector3d::UnitY(), 2, 0.01)
                .dt(1e-7)
                .build();
  s.contact.mu_ff = 10.0;  // never slides
  Simulation sim(s);
  auto& nd = sim.nodes();
  const auto move = [&](const Eigen::Vector3d& v) {
    for (std::uint32_t i = 2; i < 4; ++i) nd.v[i] = v;
  };
  move(Eigen::Vector3d(1e-3, 0.0, 0.0));  // shear
  for (int k = 0; k < 20; ++k) sim.step();
  const auto* p = &engine(sim).pairs().at(0);
  ASSERT_TRUE(p->active);
  ASSERT_GT(p->history.tangential_force.norm(), 0.0);
  move(Eigen::Vector3d(0.0, 0.0, 1.0));  // lift off
  for (int k = 0; k < 400; ++k) {
    sim.step();
    move(Eigen::Vector3d(0.0, 0.0, 1.0));
  }
  p = &engine(sim).pairs().at(0);
  ASSERT_FALSE(p->active);
  EXPECT_EQ(p->history.tangential_force.squaredNorm(), 0.0);
}

TEST(PairSkipping, TravelBoundSkipsOnlyPairsThatCannotTouch) {
  // The engine skips candidate pairs whose axes were farther apart than
  // touching by more than the travel of their two elements since. That must
  // not change a single bit of the run, and it must actually skip.
  const Scene scene = test::pour_scene(60);
  Simulation a(scene), b(scene);
  engine(b).set_pair_skipping(false);
  for (int k = 0; k < 2500; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(engine(b).skipped_pairs(), 0);
  EXPECT_GT(engine(a).skipped_pairs(), engine(a).evaluated_pairs() / 10)
      << "skipped " << engine(a).skipped_pairs() << " of "
      << engine(a).skipped_pairs() + engine(a).evaluated_pairs();
  expect_same_state(a, b);
}

TEST(WallSkipping, TravelBoundSkipsOnlyElementsThatCannotTouchAWall) {
  // The wall tests of an element are skipped while its gap to every wall
  // exceeds its travel plus the walls' since measured. With a piston coming
  // down onto the column (gravity off: the piston does the moving; the
  // walls move too), that must not change a single bit, and it must
  // actually skip.
  Scene scene = test::pour_scene(60, 7, 0.0);
  double top = 0.0;
  {
    const Simulation probe(scene);
    for (const auto& x : probe.nodes().x) top = std::max(top, x.z());
  }
  Wall piston;
  piston.name = "piston";
  piston.point = Eigen::Vector3d(0.0, 0.0, top + 2e-3);  // 1 mm above the highest fiber
  piston.normal = -Eigen::Vector3d::UnitZ();
  // Down, reaching the column after ~800 of the 2500 steps, until the run ends.
  piston.motion = {MotionSegment{-1e-3 / (800.0 * scene.dt), 0.0, {}, {}}};
  scene.walls.push_back(piston);
  Simulation a(scene), b(scene);
  engine(b).set_pair_skipping(false);
  int touched = 0;
  for (int k = 0; k < 2500; ++k) {
    a.step();
    b.step();
    touched = std::max(touched, engine(a).walls()[2].contacts);
  }
  EXPECT_GT(touched, 0) << "the piston never reached the fibers";
  EXPECT_EQ(engine(b).skipped_wall_tests(), 0);
  EXPECT_GT(engine(a).skipped_wall_tests(), 2500 * 60 * 3 / 4)
      << "skipped " << engine(a).skipped_wall_tests() << " element wall tests";
  expect_same_nodes(a, b);
  const auto& wa = engine(a).wall_histories();
  const auto& wb = engine(b).wall_histories();
  ASSERT_EQ(wa.size(), wb.size());
  for (std::size_t k = 0; k < wa.size(); ++k) EXPECT_TRUE(bitwise_equal(wa[k].tangential_force, wb[k].tangential_force));
}

// A floor through the origin, facing +z.
Wall floor_at_zero() {
  return test::plane_wall("floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
}

TEST(NothingInReach, DeferredTravelAndSkippedTestsChangeNoBit) {
  // Issue 22 item 5: while no pair is a candidate and every element is out
  // of every wall's reach, the step runs only the node pass of the travel
  // bounds (no element sums, no per-node list test, no wall tests). Three
  // fibers fall from 12 mm (gravity on) onto a floor and onto each other:
  // for the first ~45 ms nothing is in reach, then everything is. The run
  // must equal, bit for bit, the run with every skip off, and the skips must
  // actually happen.
  Material m = test::paper_material();
  m.bond_damping = 0.0335;
  const Scene s =
      SceneBuilder()
          .material(m)
          .fiber_contacts()
          .gravity(Eigen::Vector3d(0.0, 0.0, -9.81))
          .straight_fiber(Eigen::Vector3d(-0.03, 0.001, 0.012), Eigen::Vector3d::UnitX(), 6)
          .straight_fiber(
              Eigen::Vector3d(0.002, -0.03, 0.0185),  // crosses the first, 6.5 mm above it
              Eigen::Vector3d(0.0, 1.0, 0.02).normalized(), 6)
          .straight_fiber(Eigen::Vector3d(-0.025, 0.004, 0.026),  // nearly parallel over the first
                          Eigen::Vector3d(1.0, 0.03, 0.0).normalized(), 6)
          .wall(floor_at_zero())
          .dt(1e-5)
          .build();
  Simulation a(s), b(s);
  engine(b).set_pair_skipping(false);
  int wall_contacts = 0, pair_contacts = 0;
  for (int k = 0; k < 12000; ++k) {
    a.step();
    b.step();
    wall_contacts = std::max(wall_contacts, engine(a).walls()[0].contacts);
    int active = 0;
    for (const auto& p : engine(a).pairs()) active += p.active ? 1 : 0;
    pair_contacts = std::max(pair_contacts, active);
  }
  EXPECT_GT(wall_contacts, 0) << "no fiber reached the floor";
  EXPECT_GT(pair_contacts, 0) << "no fiber reached another";
  EXPECT_EQ(engine(b).deferred_travel_steps(), 0);
  EXPECT_GE(engine(b).rebuild_tests(), a.step_count() - 1);  // every update after the first build
  EXPECT_GT(engine(a).deferred_travel_steps(), 1000) << "the element pass was never deferred";
  EXPECT_LT(engine(a).rebuild_tests(), engine(b).rebuild_tests() / 2)
      << "the list test ran " << engine(a).rebuild_tests() << " times";
  EXPECT_EQ(engine(a).rebuilds(), engine(b).rebuilds());
  EXPECT_GT(engine(a).skipped_wall_tests(), 1000 * 15);
  expect_same_state(a, b);
  const auto& wa = engine(a).wall_histories();
  const auto& wb = engine(b).wall_histories();
  ASSERT_EQ(wa.size(), wb.size());
  for (std::size_t k = 0; k < wa.size(); ++k)
    EXPECT_TRUE(bitwise_equal(wa[k].tangential_force, wb[k].tangential_force));
}

TEST(NothingInReach, AFiberMovedByHandIsSeen) {
  // The out-of-reach test bounds the travel from the positions themselves,
  // not from the velocities: a fiber resting 1 mm above a floor (gravity
  // off), moved down by hand between two steps 20 um into it, touches it at
  // once.
  const Scene s =
      SceneBuilder()
          .fiber_contacts()
          .straight_fiber(Eigen::Vector3d(0.0, 0.0, 0.0012 + 1e-3), Eigen::Vector3d::UnitX(), 5)
          .wall(floor_at_zero())
          .dt(1e-6)
          .build();
  Simulation sim(s);
  for (int k = 0; k < 200; ++k) sim.step();
  ASSERT_EQ(engine(sim).walls()[0].contacts, 0);
  ASSERT_GT(engine(sim).deferred_travel_steps(), 100);
  for (auto& x : sim.nodes().x) x.z() -= 1.02e-3;
  sim.step();
  EXPECT_GT(engine(sim).walls()[0].contacts, 0);
}

}  // namespace
}  // namespace fiberdem
