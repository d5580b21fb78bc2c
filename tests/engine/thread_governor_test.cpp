// The adaptive thread count (engine/thread_governor.hpp): the governor's
// choices against synthetic step times, and the property it relies on:
// changing the thread count between steps changes no bit of the run.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <random>

#include "engine/thread_governor.hpp"
#include "engine_scenes.hpp"

namespace fiberdem {
namespace {

// The measured speedup of synthetic step times 1 and 1/1.8: round-off.
constexpr double kSpeedupRoundOff = 1e-12;
// The governor's probe budget is 2 % of the run time (ThreadGovernor::Options
// budget = 0.02).
constexpr double kProbeBudget = 1.02;
// On the loaded host (27x) each probe of 2 threads costs (P + 1)(r - 1) step
// times (P = 10 timed steps and the untimed one) every P r / b steps of the
// interval: b (1 + 1/P)(1 - 1/r) = 2.12 % a cycle, below the design level
// b (1 + 1/P) = 2.2 %. The step times are synthetic, so the figure is exact
// arithmetic, no timing noise: 2.145 % over these 200,000 steps (the last
// cycle cut short after its probe). Checked to within the design level, 2.2 %
// of the ideal time; a budget 10 % high (0.022: 2.43 %) fails it. (Was 5 %.)
constexpr double kLoadedProbeBudget = 1.022;

// Drive a governor for `steps` steps whose time is t1 on 1 thread and tn on N.
struct Tally {
  std::int64_t one = 0, many = 0;
  double time = 0.0;
};
Tally drive(ThreadGovernor& g, std::int64_t steps, double t1, double tn) {
  Tally t;
  for (std::int64_t k = 0; k < steps; ++k) {
    const double dt = g.threads() == 1 ? t1 : tn;
    (g.threads() == 1 ? t.one : t.many) += 1;
    t.time += dt;
    g.record(dt);
  }
  return t;
}

TEST(ThreadGovernor, StaysOnTheFasterCountWithinItsProbeBudget) {
  // Two threads 1.8x faster: nearly every step on 2; the probes of the
  // 1-thread count cost at most ~2 % (budget) over a long run.
  ThreadGovernor fast2(2);
  const Tally a = drive(fast2, 100'000, 1.0, 1.0 / 1.8);
  EXPECT_EQ(fast2.threads(), 2);
  EXPECT_GT(a.many, 95'000);
  EXPECT_NEAR(fast2.last_speedup(), 1.8, kSpeedupRoundOff);
  const double ideal_a = 100'000 / 1.8;
  EXPECT_LT(a.time, kProbeBudget * ideal_a);
  // A loaded host: two threads 27x slower (measured on this machine with a
  // compile on the other core). The probe interval grows with the ratio, so
  // the probes of 2 threads cost about the budget, not 27x.
  ThreadGovernor slow2(2);
  const Tally b = drive(slow2, 200'000, 1.0, 27.0);
  EXPECT_EQ(slow2.threads(), 1);
  EXPECT_GE(slow2.interval(), static_cast<std::int64_t>(10 * 27 / 0.02));
  EXPECT_LT(b.time, kLoadedProbeBudget * 200'000) << "probe overhead " << b.time / 200'000 - 1.0;
  EXPECT_GT(b.time, 200'000.0) << "it must keep probing";
}

TEST(ThreadGovernor, FollowsAChangeOfTheHostLoad) {
  ThreadGovernor g(2, {10, 500, 0.02});
  drive(g, 5'000, 1.0, 0.55);  // idle host: 2 threads
  EXPECT_EQ(g.threads(), 2);
  // The other core gets busy: within one interval and a probe (two counts,
  // 10 timed + 1 untimed steps each) it moves to 1.
  drive(g, g.interval() + 22 + 1, 1.0, 5.0);
  EXPECT_EQ(g.threads(), 1);
  drive(g, 20'000, 1.0, 0.55);  // idle again
  EXPECT_EQ(g.threads(), 2);
}

TEST(ThreadGovernor, OneThreadNeverProbes) {
  ThreadGovernor g(1);
  drive(g, 10'000, 1.0, 0.1);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.probes(), 0);
  EXPECT_EQ(g.steps_at_many(), 0);
}

TEST(ThreadGovernor, SwitchingThreadsBetweenStepsChangesNoBit) {
  // What makes the governor free: a dense pour whose thread count changes
  // between steps (1 / 2 at random, a new choice every few steps) ends
  // bitwise equal to the 1-thread run.
  const Scene scene = test::pour_scene(250);
  constexpr int steps = 1500;
  Simulation one(scene), mixed(scene);
  one.set_threads(1);
  std::mt19937 rng(3);
  int switches = 0;
  for (int k = 0; k < steps; ++k) {
    one.step();
    if (k % 7 == 0) {
      const int t = 1 + static_cast<int>(rng() % 2);
      switches += t != mixed.threads();
      mixed.set_threads(t);
      omp_set_num_threads(t);
    }
    mixed.step();
  }
  omp_set_num_threads(1);
  ASSERT_GT(switches, 50);
  const auto& a = one.nodes();
  const auto& b = mixed.nodes();
  for (const auto& x : a.x) ASSERT_TRUE(x.allFinite());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.w.data(), b.w.data(), a.w.size() * sizeof(Vec3)), 0);
}

}  // namespace
}  // namespace fiberdem
