// A dense pour gives the same bits on 1 and 2 threads (style.md,
// "Determinism"): per-pair loads are gathered in pair order, so the thread
// count must not change a single bit of the node state.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdio>
#include <cstring>

#include "engine/contact_engine.hpp"
#include "engine_scenes.hpp"

namespace fiberdem {
namespace {

template <class V>
bool same_bytes(const V& a, const V& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(typename V::value_type)) == 0;
}

struct Outcome {
  NodeArrays nodes;
  std::size_t candidates = 0;
  int contacts = 0;
};

Outcome pour(const Scene& scene, int threads, int steps) {
  omp_set_num_threads(threads);
  Simulation sim(scene);
  sim.set_threads(threads);
  for (int k = 0; k < steps; ++k) sim.step();
  const auto* ce = sim.contacts();
  Outcome o;
  o.nodes = sim.nodes();
  o.candidates = ce->pairs().size();
  o.contacts = ce->stats().fiber_fiber;
  omp_set_num_threads(1);
  return o;
}

TEST(EngineDeterminism, DensePourIsBitwiseIdenticalOnOneAndTwoThreads) {
  // 250 fibers: enough candidate pairs (> 2048) that the parallel branch of
  // the pair loop really runs with 2 threads.
  Scene scene = test::pour_scene(250);
  scene.contact.skin = 1e-3;  // a wide skin: more candidates, same contacts
  constexpr int steps = 2500;
  const Outcome one = pour(scene, 1, steps);
  const Outcome two = pour(scene, 2, steps);
  ASSERT_GT(one.candidates, 2048u) << "scene too sparse to exercise the parallel pair loop";
  ASSERT_GT(one.contacts, 100) << "scene has too few fiber-fiber contacts to mean anything";
  std::printf("candidates %zu, fiber-fiber contacts %d\n", one.candidates, one.contacts);
  for (const auto& x : one.nodes.x) ASSERT_TRUE(x.allFinite()) << "the pour blew up";
  EXPECT_EQ(one.contacts, two.contacts);
  EXPECT_TRUE(same_bytes(one.nodes.x, two.nodes.x)) << "positions differ";
  EXPECT_TRUE(same_bytes(one.nodes.v, two.nodes.v)) << "velocities differ";
  EXPECT_TRUE(same_bytes(one.nodes.w, two.nodes.w)) << "angular velocities differ";
  EXPECT_TRUE(same_bytes(one.nodes.f, two.nodes.f)) << "forces differ";
}

TEST(EngineDeterminism, SwitchingTheThreadCountMidRunKeepsEveryBit) {
  // The 2-thread path keeps per-node load tables that the 1-thread path does
  // not update; switching between 1 and 2 threads at every step (mostly
  // without a list rebuild between) must remake them, or stale loads (of a
  // contact that opened during a 1-thread step) would enter the sums. Checked
  // to fail when the 1-thread step leaves the tables marked valid.
  Scene scene = test::pour_scene(250);
  scene.contact.skin = 1e-3;
  constexpr int steps = 2500;
  const Outcome one = pour(scene, 1, steps);
  Simulation sim(scene);
  for (int k = 0; k < steps; ++k) {
    // Once the bed is dense enough for the parallel pair loop (from step
    // 1,500 on), odd steps on 2 threads, even steps on 1.
    const int threads = k < 1500 || k % 2 == 0 ? 1 : 2;
    omp_set_num_threads(threads);
    sim.set_threads(threads);
    sim.step();
  }
  omp_set_num_threads(1);
  const auto* ce = sim.contacts();
  ASSERT_GT(ce->rebuilds(), 8u) << "too few list rebuilds to mean anything";
  EXPECT_EQ(one.contacts, ce->stats().fiber_fiber);
  EXPECT_TRUE(same_bytes(one.nodes.x, sim.nodes().x)) << "positions differ";
  EXPECT_TRUE(same_bytes(one.nodes.v, sim.nodes().v)) << "velocities differ";
  EXPECT_TRUE(same_bytes(one.nodes.f, sim.nodes().f)) << "forces differ";
}

}  // namespace
}  // namespace fiberdem
