// Walls: a piston program (load-unload cycles from a scene file) reaches its
// positions, until_force ends a segment at the first step the force passes
// the limit, and a bed at rest puts its weight on the walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/contact_engine.hpp"
#include "engine_scenes.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/runner.hpp"

namespace fiberdem {
namespace {

using test::SceneBuilder;

// The piston program's end: a segment may end up to round-off (1e-12 m)
// before its target; the run's end time within 2e-5 s (two steps of
// dt = 1e-5 s) of 0.9 s, beyond the next stop check.
constexpr double kTargetRoundOff = 1e-12;
constexpr double kEndTimeSlack = 2e-5;
// Wetted height: the top of the fiber from two node coordinates, round-off.
constexpr double kHeightRoundOff = 1e-12;

ContactEngine& engine(Simulation& s) { return *s.contacts(); }

TEST(WallMotionProgram, CyclesReachTheirLowerAndUpperPositions) {
  const Scene scene = parse_scene(R"(
[simulation]
dt = 1e-5
duration = 2.0
[[materials]]
name = "m"
[[fibers]]
material = "m"
start = [-0.005, 0, 0.002]
direction = [1, 0, 0]
length = 0.01
nodes = 2
[[walls]]
name = "piston"
type = "plane"
point = [0, 0, 0.05]
normal = [0, 0, -1]
[walls.cycles]
count = 2
speed = 0.1
lower = 0.02
upper = 0.04
)", "cycles.toml");
  Simulation sim(scene);
  auto& ce = engine(sim);
  ce.place_walls(sim);
  std::vector<double> switch_positions;
  std::size_t seg = 0;
  const auto hook = [&](const Simulation&) {
    const auto& w = ce.walls()[0];
    if (w.motion.segment() != seg) {
      seg = w.motion.segment();
      switch_positions.push_back(w.spec.point.z());
    }
    return true;
  };
  const RunSummary s = sim.run(hook);
  EXPECT_EQ(s.termination, Termination::motion_done);
  ASSERT_EQ(switch_positions.size(), 4u);
  // A segment ends on the first step that passes its target: at most one
  // step of travel (v dt = 1e-6 m) beyond it.
  constexpr double one_step = 0.1 * 1e-5 * (1.0 + 1e-9);
  const double targets[] = {0.02, 0.04, 0.02, 0.04};
  for (std::size_t k = 0; k < 4; ++k) {
    const double overshoot = (k % 2 == 0) ? targets[k] - switch_positions[k] : switch_positions[k] - targets[k];
    EXPECT_GE(overshoot, -kTargetRoundOff) << "segment " << k << " ended before its target";
    EXPECT_LE(overshoot, one_step) << "segment " << k;
  }
  // 0.03 + 3 x 0.02 m at 0.1 m/s.
  // The run notices the end of the program at the next stop check.
  EXPECT_GE(s.simulated_time, 0.9 - kEndTimeSlack);
  EXPECT_LE(s.simulated_time, 0.9 + scene.stop.check_interval * scene.dt + kEndTimeSlack);
}

TEST(WallMotionProgram, UntilForceEndsTheSegmentAtTheFirstStepPastTheLimit) {
  // One element lying on the bottom, squeezed by a piston (gravity off).
  Material m = test::paper_material();
  m.contact_damping = 0.2;
  const double fiber_r = FiberSpec{}.radius;
  Wall piston = test::plane_wall("piston", Eigen::Vector3d(0.0, 0.0, 2.0 * fiber_r + 1e-4),
                                 -Eigen::Vector3d::UnitZ());
  constexpr double limit = 0.5;  // N
  piston.motion = {MotionSegment{-0.01, 0.0, {}, limit}, MotionSegment{0.0, 0.005, {}, {}}};
  Scene s =
      SceneBuilder()
          .material(m)
          .straight_fiber(Eigen::Vector3d(-0.005, 0.0, fiber_r), Eigen::Vector3d::UnitX(), 2, 0.01)
          .plane("bottom", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())
          .wall(piston)
          .dt(2e-6)
          .build();
  s.duration = 0.1;
  Simulation sim(s);
  auto& ce = engine(sim);
  double last_force = 0.0, switch_force = -1.0, force_before = -1.0, z_stop = 0.0;
  bool held_still = true;
  const auto hook = [&](const Simulation&) {
    const auto& w = ce.walls()[1];
    if (w.motion.segment() == 1 && switch_force < 0.0) {
      // advance() saw last step's force; this step's force is w.normal_force.
      switch_force = last_force;
      z_stop = w.spec.point.z();
    } else if (switch_force >= 0.0 && w.spec.point.z() != z_stop) {
      held_still = false;
    }
    if (switch_force < 0.0) force_before = last_force;
    last_force = w.normal_force;
    return true;
  };
  const RunSummary r = sim.run(hook);
  EXPECT_EQ(r.termination, Termination::motion_done);
  EXPECT_GE(switch_force, limit);
  EXPECT_LT(force_before, limit) << "the segment should have ended one step earlier";
  EXPECT_TRUE(held_still) << "the piston moved during the hold";
}

// Was an engine finding (the bed never came to rest: a nearly flat element
// switched between Eq. 23 and the ~100x stiffer Eq. 22). Fixed by the partial
// line contact (docs/contact.md) and end-anchored wall history slots; the bed
// now comes to rest (kinetic energy below 1e-12 J) within 100,000 steps.
TEST(WallForces, BedAtRestPutsItsWeightOnBottomAndCylinder) {
  Scene scene = test::pour_scene(40, 3, -50.0);
  scene.global_damping = 40.0;  // settle quickly; vanishes at rest
  scene.duration = 100000 * scene.dt;
  scene.stop.kinetic_energy_below = 1e-12;
  scene.stop.min_time = 5000 * scene.dt;
  scene.stop.check_interval = 500;
  Simulation sim(scene);
  const RunSummary run = sim.run();
  ASSERT_NE(run.status, RunStatus::failure) << run.message;
  double mass = 0.0;
  for (double m : sim.nodes().mass) mass += m;
  const double weight = mass * scene.gravity.z();  // N, negative (downwards)
  double fz = 0.0;
  for (const auto& w : engine(sim).walls()) fz += w.force.z();
  // 1 %: the residual is inertia and damping of a bed not perfectly at rest.
  constexpr double balance_tolerance = 0.01;
  EXPECT_NEAR(fz, weight, balance_tolerance * std::abs(weight))
      << "kinetic energy " << sim.energies().kinetic() << " J at step " << sim.step_count();
  EXPECT_GT(engine(sim).walls()[1].contacts, 0) << "no fiber leans on the cylinder";
}

TEST(WallForces, RadialLoadGivesSigmaRrAndTheWallsBalanceLoadPlusWeight) {
  // One vertical element standing on the bottom, pressed against the
  // container wall by a radial dead load 2F (F per node). At rest: the
  // cylinder carries 2F radially, bottom + cylinder drag the weight, and
  // sigma_rr = 2F / (2 pi R h) with h = the fiber top (no piston).
  constexpr double big_r = 0.04, force = 0.05;
  Material mat = test::paper_material();
  mat.contact_damping = 0.3;
  const FiberSpec f = test::straight_fiber(Eigen::Vector3d(big_r - FiberSpec{}.radius, 0.0, 0.0),
                                           Eigen::Vector3d::UnitZ(), 2, 0.02);
  SceneBuilder b;
  b.source("radial_load")
      .material(mat)
      .gravity(Eigen::Vector3d(0.0, 0.0, -9.81))
      .fiber(f)
      .load(NodeLoad{0, 0, Eigen::Vector3d(force, 0, 0), Eigen::Vector3d::Zero(), 0.02})
      .load(NodeLoad{0, 1, Eigen::Vector3d(force, 0, 0), Eigen::Vector3d::Zero(), 0.02})
      .plane("bottom", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())
      .cylinder("container", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), big_r)
      .dt_fraction(0.5);
  b.scene().global_damping = 50.0;
  Scene s = b.build();
  s.duration = 0.3;
  Simulation sim(s);
  const RunSummary r = sim.run();
  ASSERT_EQ(r.status, RunStatus::success) << r.message;
  const auto& walls = engine(sim).walls();
  double mass = 0.0;
  for (double m : sim.nodes().mass) mass += m;
  // 1 %: the state is at rest to far better than that after 0.3 s at 50 1/s.
  constexpr double tol = 0.01;
  EXPECT_NEAR(walls[1].normal_force, 2.0 * force, tol * 2.0 * force);
  // The bottom / cylinder split of the weight is statically indeterminate
  // (wall friction holds part of it: ~9 % here); only the sum is fixed.
  EXPECT_NEAR(walls[0].normal_force + walls[1].shear_axial, mass * 9.81, tol * mass * 9.81);
  const Eigen::Vector3d total = walls[0].force + walls[1].force;
  EXPECT_NEAR(total.x(), 2.0 * force, tol * 2.0 * force);
  EXPECT_NEAR(total.z(), -mass * 9.81, tol * mass * 9.81);
  const auto cols = timeseries_columns(sim);
  const auto vals = timeseries_values(sim);
  const auto at = [&](const std::string& c) {
    const auto it = std::find(cols.begin(), cols.end(), c);
    return it == cols.end() ? std::nan("") : vals[static_cast<std::size_t>(it - cols.begin())];
  };
  const double h = sim.nodes().x[1].z() + f.radius;  // top of the fiber above the bottom
  EXPECT_NEAR(at("wetted_height_m"), h, kHeightRoundOff);
  const double sigma = 2.0 * force / (2.0 * std::numbers::pi * big_r * h);
  EXPECT_NEAR(at("wall_sigma_rr_Pa"), sigma, tol * sigma);
}

}  // namespace
}  // namespace fiberdem
