// Blow-up guards scaled by the scene (issue 16, item 3; docs/stability.md,
// "Blow-up guards"): a plane striking a resting fiber is not a blow-up,
// however many orders of magnitude its kinetic energy jumps between checks;
// an unstable time step still is, with its diagnostic and a good checkpoint;
// the energy and the speed guards each fire on their own.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <regex>

#include "engine/contact_engine.hpp"
#include "engine/health_guard.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/runner.hpp"
#include "scene_builder.hpp"

namespace fiberdem {
namespace {

using test::SceneBuilder;

// A bounce off a wall moving at v_wall leaves at up to 2 v_wall (elastic);
// the impact happened if the fiber leaves faster than 1.2 v_wall, and 2 v_wall
// may be exceeded by 1e-3 (the contact's finite duration and round-off).
constexpr double kMinBounceSpeed = 1.2;
constexpr double kBounceSlack = 1e-3;
// Free fall under Verlet is exact (constant force): v = -g t to 1e-9 relative
// (round-off of ~1e5 velocity increments).
constexpr double kFreeFallRel = 1e-9;
// The loaded fiber gains the kinetic energy of the load's impulse, p^2 / 2M
// (1.456e-3 J), plus what the push sets vibrating; measured +3.7e-8 relative
// (bond energy 3.5e-8 J, and the step sum of the ramp against its integral,
// 1e-9) on 2026-12-22. 3e-7 relative (8x); a load 1 % off (+2 %) or its ramp
// skipped (+11 %) fails it. (Was: more than 1e-6 J, 1,450x below.)
constexpr double kPushEnergyRel = 3e-7;

namespace fs = std::filesystem;
using Eigen::Vector3d;

constexpr double wall_speed = 0.5;  // m/s (the impact)

// The paper fiber (11 nodes) at rest, lying along x with its axis at z = r
// + 5 mm; a plane below it moves up at 0.5 m/s and strikes it after 10 ms
// (step ~1590 at 0.18 dt_c: between the checks of steps 1000 and 2000).
// No gravity, no damping. dt = dt_factor x the critical estimate of the
// scene (the wall contact sets it), default stop.check_interval (1000).
Scene plane_strikes_resting_fiber(double dt_factor) {
  FiberSpec f;
  f.start = Vector3d(-0.03, 0.0, f.radius + 5e-3);
  Wall w = test::plane_wall("striker", Vector3d::Zero(), Vector3d::UnitZ());
  w.travel_axis = Vector3d::UnitZ();
  w.motion = {MotionSegment{wall_speed, 0.0, std::nullopt, std::nullopt}};
  w.motion[0].duration = 1.0;
  Scene s = SceneBuilder()
                .source("plane_strikes_fiber.toml")
                .fiber(f)
                .wall(w)
                .dt_fraction(dt_factor)
                .build();
  s.allow_unstable_dt = dt_factor > 1.0;
  s.duration = 25e-3;  // the impact is over well before (fiber thrown at ~2 v_wall)
  s.output.vtk = false;
  return s;
}

double fiber_speed_z(const Simulation& sim) {
  double p = 0.0, m = 0.0;
  for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
    p += sim.nodes().mass[i] * sim.nodes().v[i].z();
    m += sim.nodes().mass[i];
  }
  return p / m;
}

TEST(BlowUpGuard, PlaneStrikingARestingFiberRunsThrough) {
  const Scene scene = plane_strikes_resting_fiber(0.18);
  ASSERT_EQ(scene.stop.check_interval, 1000);  // the default
  Simulation sim(scene);
  // Kinetic energy at each check: the former guard fired when it grew by
  // more than 1e6 x between checks and exceeded 1e-6 J. Record that this
  // run does exactly that (so the test exercises the old false positive).
  double ke_prev = -1.0;
  bool old_rule_fires = false;
  const auto hook = [&](const Simulation& s) {
    if (s.step_count() % scene.stop.check_interval == 0) {
      const double ke = s.energies().kinetic();
      if (ke_prev >= 0.0 && ke > 1e6 * std::max(ke_prev, 1e-300) && ke > 1e-6)
        old_rule_fires = true;
      ke_prev = ke;
    }
    return true;
  };
  const RunSummary r = sim.run(hook);
  EXPECT_EQ(r.status, RunStatus::success) << r.message;
  EXPECT_EQ(r.termination, Termination::duration) << r.message;
  EXPECT_TRUE(old_rule_fires) << "the scene no longer reproduces the false positive";
  // The impact happened: the fiber leaves faster than the wall (an elastic
  // bounce off a moving wall gives up to 2 v_wall).
  EXPECT_GT(fiber_speed_z(sim), kMinBounceSpeed * wall_speed);
  EXPECT_LT(fiber_speed_z(sim), 2.0 * wall_speed * (1.0 + kBounceSlack));
}

TEST(BlowUpGuard, UnstableStepOnTheImpactIsCaughtAndKeepsAGoodCheckpoint) {
  // Above the bonds' critical step (the scene's estimate is the wall's, ~2x
  // smaller): the bond modes grow from round-off and from the impact.
  const fs::path dir = fs::temp_directory_path() / ("fiberdem_guard_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Scene scene = plane_strikes_resting_fiber(1.0);
  Simulation probe(scene);
  const double dt_c = probe.critical_time_step();
  scene.dt = 2.2 * dt_c;
  scene.allow_unstable_dt = true;
  scene.output.checkpoint_interval = 20 * scene.dt;
  scene.duration = 0.1;  // 1296 steps: the default check of step 1000 catches it
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  const RunSummary s = run_scene(scene, opt);
  ASSERT_EQ(s.status, RunStatus::failure) << s.message;
  EXPECT_EQ(s.termination, Termination::blow_up);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(s.message, m, std::regex("at step ([0-9]+)"))) << s.message;
  EXPECT_EQ(std::stoll(m[1].str()), s.steps) << s.message;
  EXPECT_NE(s.message.find("time step"), std::string::npos) << s.message;
  EXPECT_EQ(s.steps, 1000) << s.message;
  {  // summary.json says so too
    std::ifstream in(dir / "summary.json");
    const std::string j((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(j.find("\"status\": \"FAILURE\""), std::string::npos) << j;
    EXPECT_NE(j.find("\"termination\": \"blow-up\""), std::string::npos) << j;
  }
  // The checkpoint on disk loads, is finite, from before the failure, and
  // its energy is that of a healthy impact: at most the kinetic energy of
  // the whole fiber at 2 v_wall (an elastic bounce off the moving wall).
  Simulation sim(scene);
  ASSERT_NO_THROW(load_checkpoint(sim, dir / "checkpoint.bin", RestoreMode::resume));
  EXPECT_LT(sim.step_count(), s.steps);
  for (std::size_t i = 0; i < sim.nodes().size(); ++i)
    ASSERT_TRUE(sim.nodes().x[i].allFinite() && sim.nodes().v[i].allFinite()) << "node " << i;
  double mass = 0.0;
  for (double mi : sim.nodes().mass) mass += mi;
  const Energies e = sim.energies();
  EXPECT_LE(e.kinetic() + e.bond_elastic + e.contact_elastic,
            0.5 * mass * std::pow(2.0 * wall_speed, 2))
      << "checkpoint of step " << sim.step_count();
  EXPECT_TRUE(sim.health_diagnostic().empty()) << sim.health_diagnostic();
  fs::remove_all(dir);
}

// A free fiber with random node velocities (1 cm/s), no gravity, walls or
// loads: its energy budget is its initial energy.
Scene free_fiber(double dt_factor, int check_interval) {
  FiberSpec f;
  f.node_velocities.resize(static_cast<std::size_t>(f.nodes));
  for (std::size_t i = 0; i < f.node_velocities.size(); ++i) {
    const double a = 0.7 * static_cast<double>(i);
    f.node_velocities[i] = 0.01 * Vector3d(std::sin(a), std::cos(1.3 * a), std::sin(2.1 * a + 0.4));
  }
  Scene s = SceneBuilder().fiber(f).dt_fraction(dt_factor).build();
  s.allow_unstable_dt = dt_factor > 1.0;
  s.stop.check_interval = check_interval;
  s.duration = 3000 * s.dt;
  return s;
}

TEST(BlowUpGuard, EnergyGuardFiresFirstOnASlightlyUnstableStep) {
  // At 1.05 x the estimate the fastest mode grows ~1.5 x per step: checked
  // every step, the energy passes 100 x its budget long before a bond
  // reaches 2 x its rest length or a value overflows.
  const RunSummary r = Simulation(free_fiber(1.05, 1)).run();
  ASSERT_EQ(r.status, RunStatus::failure);
  EXPECT_EQ(r.termination, Termination::blow_up);
  EXPECT_NE(r.message.find("mechanical energy"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("energy budget"), std::string::npos) << r.message;
  EXPECT_LT(r.steps, 200) << r.message;
}

TEST(BlowUpGuard, StableStepOfTheSameFiberRunsThrough) {
  const RunSummary r = Simulation(free_fiber(0.9, 1)).run();
  EXPECT_EQ(r.status, RunStatus::success) << r.message;
}

TEST(BlowUpGuard, SpeedGuardFiresOnANodeFasterThanTenTimesTheSceneScale) {
  // Fiber A moves at 100 m/s (the scene's fastest speed, and an energy
  // budget of ~1.6 J); B rests 1 m away. One node of B set to 1.5 km/s holds
  // ~30 J, below 100 x the budget, but moves 15 x the speed scale.
  FiberSpec a, b;
  a.velocity = Vector3d(100.0, 0.0, 0.0);
  b.start = Vector3d(0.0, 1.0, 0.0);
  const Scene s = SceneBuilder().fiber(a).fiber(b).dt(1e-6).build();
  Simulation sim(s);
  const std::uint32_t node = sim.node_index(1, 5);
  sim.nodes().v[node] = Vector3d(0.0, 0.0, 900.0);  // below 10 x 100 m/s
  EXPECT_TRUE(sim.health_diagnostic().empty()) << sim.health_diagnostic();
  sim.nodes().v[node] = Vector3d(0.0, 0.0, 1500.0);
  const std::string d = sim.health_diagnostic();
  EXPECT_NE(d.find("node speed 1500 m/s exceeds 10 x the scene's speed scale 100 m/s"),
            std::string::npos)
      << d;
  EXPECT_NE(d.find("fiber 1 node 5"), std::string::npos) << d;
}

TEST(BlowUpGuard, RestingFiberWithRoundOffMotionIsHealthy) {
  // Nothing drives the scene: the floor (1e-6 strain waves) keeps round-off
  // motion of ~1e-29 J from counting as a blow-up.
  Scene s = SceneBuilder().fiber(FiberSpec{}).dt(3e-5).build();
  s.duration = 100 * s.dt;
  s.stop.check_interval = 1;
  Simulation sim(s);
  for (auto& v : sim.nodes().v) v = Vector3d(1e-13, -1e-13, 2e-13);
  const RunSummary r = sim.run();
  EXPECT_EQ(r.status, RunStatus::success) << r.message;
}

// The budget terms of gravity and dead loads: without them a fiber that
// falls, or is pushed, for a long time would hold far more than 100 x its
// initial energy (zero here) and be stopped.
TEST(BlowUpGuard, FreeFallForTwoSecondsRunsThrough) {
  Scene s =
      SceneBuilder().fiber(FiberSpec{}).gravity(Vector3d(0.0, 0.0, -9.81)).dt_fraction(0.5).build();
  s.duration = 2.0;  // falls 19.6 m, 19.6 m/s: far outside the start extent
  Simulation sim(s);
  const RunSummary r = sim.run();
  EXPECT_EQ(r.status, RunStatus::success) << r.message;
  EXPECT_NEAR(fiber_speed_z(sim), -9.81 * sim.time(),
              kFreeFallRel * 9.81 * sim.time());  // exact for Verlet
}

TEST(BlowUpGuard, FiberPushedByADeadLoadRunsThrough) {
  NodeLoad ld;
  ld.node = 5;
  ld.force = Vector3d(0.0, 1e-3, 0.0);  // ~0.3 x the fiber's weight, transverse
  ld.ramp_time = 0.1;
  Scene s = SceneBuilder().fiber(FiberSpec{}).load(ld).dt_fraction(0.5).build();
  s.duration = 1.0;
  Simulation sim(s);
  const RunSummary r = sim.run();
  EXPECT_EQ(r.status, RunStatus::success) << r.message;
  // It did gain energy from the load: the impulse F (t - ramp / 2) on the
  // fiber's mass rho (pi r^2 (L - 2r) + 4/3 pi r^3) (docs/model.md, "Node
  // mass"); the kinetic energy is that of the centre of mass, p^2 / 2M, and a
  // little more (the vibration the push sets up).
  const FiberSpec f{};
  const double pi = std::numbers::pi;
  const double mass = Material{}.density * (pi * f.radius * f.radius * (f.length - 2.0 * f.radius) +
                                            4.0 / 3.0 * pi * std::pow(f.radius, 3));
  const double impulse = ld.force.norm() * (sim.time() - 0.5 * ld.ramp_time);
  const double push_energy = impulse * impulse / (2.0 * mass);
  EXPECT_NEAR(sim.energies().kinetic() / push_energy, 1.0, kPushEnergyRel);
}

}  // namespace
}  // namespace fiberdem
