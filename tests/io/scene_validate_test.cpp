// Scene::validate() and Scene::check_initial_state() on scenes built in code:
// each rule names the key, the value and the rule, and the Simulation
// constructor (the entry of every code-built scene) refuses what validate()
// refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fiberdem/model/scene.hpp"
#include "fiberdem/simulation.hpp"
#include "scene_builder.hpp"

namespace fiberdem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One free 11-node fiber along x, one material: valid.
Scene one_fiber() {
  Scene s =
      test::SceneBuilder().material(test::paper_material("m")).fiber(FiberSpec{}).dt(1e-5).build();
  s.duration = 1e-3;
  return s;
}

void expect_issue(const Scene& s, const std::string& key, const std::string& value,
                  const std::string& rule) {
  const auto issue = s.validate();
  ASSERT_TRUE(issue.has_value()) << "no issue for " << key;
  EXPECT_EQ(issue->key, key);
  EXPECT_EQ(issue->value, value) << issue->text();
  EXPECT_NE(issue->rule.find(rule), std::string::npos) << issue->text();
  try {
    Simulation sim(s);
    ADD_FAILURE() << "Simulation accepted " << issue->text();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(issue->text()), std::string::npos) << e.what();
  }
}

TEST(SceneValidate, AValidSceneHasNoIssue) {
  EXPECT_FALSE(one_fiber().validate().has_value());
  EXPECT_FALSE(Scene{}.validate().has_value());
}

TEST(SceneValidate, NonFiniteNumbersAreRefused) {
  Scene s = one_fiber();
  s.gravity = {kNaN, 0.0, 0.0};
  expect_issue(s, "simulation.gravity", "[nan, 0, 0]", "every component must be finite");
  s = one_fiber();
  s.materials[0].youngs = kInf;
  expect_issue(s, "materials[0].youngs", "inf", "must be finite; must be > 0 (Pa)");
  s = one_fiber();
  s.contact.normal.kappa = kNaN;
  expect_issue(s, "contact.kappa", "nan", "must be finite");
  s = one_fiber();
  s.fibers[0].start.z() = -kInf;
  expect_issue(s, "fibers[0].start", "[0, 0, -inf]", "every component must be finite");
  s = one_fiber();
  s.dt = kInf;
  expect_issue(s, "simulation.dt", "inf", "must be finite");
  s = one_fiber();
  s.walls.push_back(Wall{});
  s.walls[0].motion.push_back(MotionSegment{kNaN, 1.0, {}, {}});
  expect_issue(s, "walls[0].motion[0].velocity", "nan", "must be finite");
}

TEST(SceneValidate, StepCountsAndIntervalsAreBounded) {
  Scene s = one_fiber();
  s.duration = kInf;
  expect_issue(s, "simulation.duration", "inf", "must be finite");
  s = one_fiber();
  s.dt = 1e-300;
  expect_issue(s, "simulation.duration", "0.001", "time steps of dt = 1e-300 s; at most 1e+15");
  s = one_fiber();
  s.output.interval = 1e308;
  expect_issue(s, "output.interval", "1e+308", "time steps of dt");
  s = one_fiber();
  s.output.checkpoint_interval = kInf;
  expect_issue(s, "output.checkpoint_interval", "inf", "must be finite");
  s = one_fiber();
  s.output.force_sample_interval = -1.0;
  expect_issue(s, "output.force_sample_interval", "-1", "must be >= 0 (s)");
}

TEST(SceneValidate, IndicesAndSizesAreChecked) {
  Scene s = one_fiber();
  s.fibers[0].material = 3;
  expect_issue(s, "fibers[0].material", "3", "must index a material (0..0)");
  s = one_fiber();
  s.fixed.push_back(FixedNode{1, 0, true, true});
  expect_issue(s, "fixed[0].fiber", "1", "must index a fiber (0..0)");
  s = one_fiber();
  NodeLoad load;
  load.node = 11;
  s.loads.push_back(load);
  expect_issue(s, "loads[0].node", "11", "must index a node of the fiber");
  s = one_fiber();
  s.fibers[0].nodes = 1000000000;
  expect_issue(s, "fibers[0].nodes", "1000000000", "of memory; this machine has");
  s = one_fiber();
  s.packing.enabled = true;
  s.packing.count = 1000000000;
  expect_issue(s, "packing.count", "1000000000", "must lie in [1, 20000]");
  s = one_fiber();
  s.threads = 0;
  expect_issue(s, "simulation.threads", "0", "must be >= 1 (and <= 1024)");
}

// Rules of the file format only (a scene file is refused, tests/io/scene_parser_test.cpp and
// tests/cli): code may fix a node of a moving fiber (the fixed DOFs stay at
// rest), hold a wall with no limit, and check every step.
TEST(SceneValidate, FileOnlyRulesDoNotBindCodeBuiltScenes) {
  Scene s = one_fiber();
  s.fibers[0].velocity = {1.0, 0.0, 0.0};
  s.fixed.push_back(FixedNode{0, 0, true, false});
  s.walls.push_back(Wall{});
  s.walls[0].motion.push_back(MotionSegment{});
  s.stop.check_interval = 0;
  s.duration = 1e9;  // "until a stop criterion": 1e14 steps
  EXPECT_FALSE(s.validate().has_value()) << s.validate()->text();
}

Scene two_fibers(double dz) {
  Scene s = one_fiber();
  s.contact.fiber_fiber = true;
  FiberSpec f;
  f.start = {0.0, 0.0, dz};
  s.fibers.push_back(f);
  return s;
}

TEST(SceneInitialState, OverlappingFibersAreRefused) {
  // Two parallel fibers of radius r: centre distance dz, overlap 2 r - dz.
  const double r = FiberSpec{}.radius;
  EXPECT_FALSE(two_fibers(2.0 * r).check_initial_state().has_value());             // touching
  EXPECT_FALSE(two_fibers(2.0 * r - 0.04 * r).check_initial_state().has_value());  // within 5 % r
  const auto coincident = two_fibers(0.0).check_initial_state();
  ASSERT_TRUE(coincident.has_value());
  EXPECT_EQ(coincident->key, "fibers[1]");
  EXPECT_NE(coincident->rule.find("overlaps fibers[0] at t = 0 by 0.0024 m"), std::string::npos)
      << coincident->text();
  EXPECT_TRUE(two_fibers(2.0 * r - 0.06 * r).check_initial_state().has_value());
  // Without fiber-fiber contact the fibers do not interact: no rule.
  Scene s = two_fibers(0.0);
  s.contact.fiber_fiber = false;
  EXPECT_FALSE(s.check_initial_state().has_value());
}

TEST(SceneInitialState, FibersInsideTheWalls) {
  const double r = FiberSpec{}.radius;
  Scene s = one_fiber();
  s.walls.push_back(Wall{});  // the plane z = 0, normal +z
  s.walls[0].name = "floor";
  s.fibers[0].start.z() = r;  // resting on it
  EXPECT_FALSE(s.check_initial_state().has_value());
  s.fibers[0].start.z() = -0.01;
  auto issue = s.check_initial_state();
  ASSERT_TRUE(issue.has_value());
  EXPECT_EQ(issue->key, "fibers[0]");
  EXPECT_NE(
      issue->rule.find("node 0 at t = 0 is 0.01 m behind (below) the plane of walls[0] ('floor')"),
      std::string::npos)
      << issue->text();
  // A wall placed by start_gap at the start of the run is not checked.
  s.walls[0].start_gap = 1e-3;
  EXPECT_FALSE(s.check_initial_state().has_value());
  // Nor a scene whose fibers come from a checkpoint (packing.from): their
  // positions here are not the ones the run starts from (the bench bed was
  // refused before this rule: its piston rests on the densified bed).
  s.walls[0].start_gap.reset();
  ASSERT_TRUE(s.check_initial_state().has_value());
  s.packing.from = "settled.bin";
  EXPECT_FALSE(s.check_initial_state().has_value());
  // A container of radius 0.02 m around the z axis: the 0.06 m fiber along x
  // from the axis sticks out.
  Scene c = one_fiber();
  Wall cyl;
  cyl.kind = Wall::Kind::cylinder;
  cyl.radius = 0.02;
  c.walls.push_back(cyl);
  issue = c.check_initial_state();
  ASSERT_TRUE(issue.has_value());
  EXPECT_NE(issue->rule.find("is outside the container"), std::string::npos) << issue->text();
  c.walls[0].radius = 0.07;
  EXPECT_FALSE(c.check_initial_state().has_value());
}

}  // namespace
}  // namespace fiberdem
