// Every validation rule of the scene parser (dem/src/io/scene_parser.cpp,
// scene_sections.cpp, toml_reader.cpp) and the --set overrides. Each error
// test checks that the message names the file, the line, the key and the rule.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <string>
#include <vector>

#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/model/quality.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem {
namespace {

const char* const kFile = "scene.toml";

// A valid scene; line numbers are referred to below.
const char* const kBase = R"(title = "base"
[simulation]
dt = 1e-5
duration = 0.01

[[materials]]
name = "pet"
density = 1200.0

[[fibers]]
material = "pet"
nodes = 11
radius = 1.2e-3
)";

// The message of the InputError thrown by parse_scene, or a test failure.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_scene(text, kFile, sets);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return {};
}

// A message names file:line, the key path and the rule.
void expect_message(const std::string& msg, int line, const std::string& key,
                    const std::string& rule) {
  const std::string where = std::string(kFile) + ":" + std::to_string(line) + ":";
  EXPECT_NE(msg.find(where), std::string::npos) << "no '" << where << "' in: " << msg;
  EXPECT_NE(msg.find(key), std::string::npos) << "no key '" << key << "' in: " << msg;
  EXPECT_NE(msg.find(rule), std::string::npos) << "no rule '" << rule << "' in: " << msg;
}

TEST(SceneParser, EmptyFileGivesTheDocumentedDefaults) {
  const Scene s = parse_scene("", kFile);
  EXPECT_EQ(s.source, kFile);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_DOUBLE_EQ(s.materials[0].density, 1157.5);
  EXPECT_DOUBLE_EQ(s.materials[0].youngs, 6.35e6);
  EXPECT_DOUBLE_EQ(s.materials[0].bond_youngs, 6.35e6);
  EXPECT_DOUBLE_EQ(s.materials[0].poisson, 0.3);
  EXPECT_TRUE(s.fibers.empty());
  EXPECT_DOUBLE_EQ(s.dt, 6e-6);
  EXPECT_DOUBLE_EQ(s.duration, 0.0);
  EXPECT_EQ(s.gravity, Eigen::Vector3d::Zero());
  EXPECT_FALSE(s.allow_unstable_dt);
  EXPECT_EQ(s.node_inertia, NodeInertia::rod);
  EXPECT_EQ(s.stop.check_interval, 1000);
  EXPECT_TRUE(s.output.vtk);
  EXPECT_FALSE(s.has_contacts());
}

TEST(SceneParser, ReadsAFullSceneInSiUnits) {
  const std::string text = R"(
[simulation]
dt = 2e-6
duration = 0.5
gravity = [0.0, 0.0, -9.81]
global_damping = 3.5
node_inertia = "sphere"
threads = 2
seed = 9
[stop]
kinetic_energy_below = 1e-9
max_force_below = 1e-6
min_time = 0.1
check_interval = 50
[output]
interval = 0.01
vtk_interval = 0.1
vtk = false
[[materials]]
name = "a"
youngs = 1e7
bond_youngs = 2e7
poisson = 0.25
bond_damping = 0.0335
contact_damping = 0.016
[[fibers]]
start = [0.0, 0.0, 0.01]
direction = [0, 0, 2]
length = 0.03
radius = 1e-3
nodes = 7
[[fixed]]
node = 0
rotation = false
[[loads]]
force = [0.0, -1e-3, 0.0]
ramp_time = 0.2
)";
  const Scene s = parse_scene(text, kFile);
  EXPECT_DOUBLE_EQ(s.dt, 2e-6);
  EXPECT_DOUBLE_EQ(s.duration, 0.5);
  EXPECT_DOUBLE_EQ(s.gravity.z(), -9.81);
  EXPECT_DOUBLE_EQ(s.global_damping, 3.5);
  EXPECT_EQ(s.node_inertia, NodeInertia::sphere);
  EXPECT_EQ(s.threads, 2);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_DOUBLE_EQ(s.stop.kinetic_energy_below, 1e-9);
  EXPECT_DOUBLE_EQ(s.stop.max_force_below, 1e-6);
  EXPECT_DOUBLE_EQ(s.stop.min_time, 0.1);
  EXPECT_EQ(s.stop.check_interval, 50);
  EXPECT_DOUBLE_EQ(s.output.interval, 0.01);
  EXPECT_FALSE(s.output.vtk);
  EXPECT_DOUBLE_EQ(s.materials[0].bond_youngs, 2e7);
  EXPECT_DOUBLE_EQ(s.materials[0].bond_damping, 0.0335);
  EXPECT_DOUBLE_EQ(s.materials[0].contact_damping, 0.016);
  ASSERT_EQ(s.fibers.size(), 1u);
  EXPECT_EQ(s.fibers[0].nodes, 7);
  EXPECT_DOUBLE_EQ(s.fibers[0].direction.z(), 1.0);  // normalized
  ASSERT_EQ(s.fixed.size(), 1u);
  EXPECT_TRUE(s.fixed[0].translation);
  EXPECT_FALSE(s.fixed[0].rotation);
  ASSERT_EQ(s.loads.size(), 1u);
  EXPECT_EQ(s.loads[0].node, -1);  // default: the last node
  EXPECT_DOUBLE_EQ(s.loads[0].ramp_time, 0.2);
}

TEST(SceneParser, BondModulusDefaultsToTheContactModulus) {
  const Scene s = parse_scene("[[materials]]\nyoungs = 3e6\n", kFile);
  EXPECT_DOUBLE_EQ(s.materials[0].bond_youngs, 3e6);
}

TEST(SceneParser, SyntaxErrorNamesFileAndLine) {
  const std::string msg = error_of("[simulation]\ndt = 1e-5\nduration = = 2\n");
  expect_message(msg, 3, "", "TOML syntax error");
}

TEST(SceneParser, UnknownKeySuggestsTheNearest) {
  std::string msg = error_of("[simulation]\ndtt = 1e-5\n");
  expect_message(msg, 2, "simulation.dtt", "unknown key");
  EXPECT_NE(msg.find("did you mean 'dt'?"), std::string::npos) << msg;

  msg = error_of(std::string(kBase) + "radus = 1e-3\n");
  expect_message(msg, 14, "fibers[0].radus", "unknown key");
  EXPECT_NE(msg.find("did you mean 'radius'?"), std::string::npos) << msg;

  msg = error_of("x = 1\n");
  expect_message(msg, 1, "x", "unknown key");
  msg = error_of("[simulaton]\ndt = 1e-5\n");
  expect_message(msg, 1, "simulaton", "did you mean 'simulation'?");

  // Nothing close: no suggestion.
  msg = error_of("[stop]\nwhatever_this_is = 1\n");
  expect_message(msg, 2, "stop.whatever_this_is", "unknown key");
  EXPECT_EQ(msg.find("did you mean"), std::string::npos) << msg;
}

TEST(SceneParser, WrongTypesAreNamed) {
  expect_message(error_of("[simulation]\ndt = \"fast\"\n"), 2, "simulation.dt = \"fast\"",
                 "must be a number");
  expect_message(error_of("[[fibers]]\nnodes = 1.5\n"), 2, "fibers[0].nodes",
                 "must be an integer");
  expect_message(error_of("[simulation]\ngravity = [0, -9.81]\n"), 2, "simulation.gravity",
                 "must be an array of 3 numbers");
  expect_message(error_of("[simulation]\nallow_unstable_dt = 1\n"), 2,
                 "simulation.allow_unstable_dt = 1", "must be true or false");
  expect_message(error_of("[[materials]]\nname = 3\n"), 2, "materials[0].name = 3",
                 "must be a string");
  expect_message(error_of("simulation = 3\n"), 1, "simulation", "must be a table");
  expect_message(error_of("materials = 3\n"), 1, "materials", "must be an array");
  expect_message(error_of("materials = [1, 2]\n"), 1, "materials",
                 "must be an array of tables ([[materials]])");
}

TEST(SceneParser, RadiusMustBePositive) {
  const std::string head = "[[fibers]]\nnodes = 11\n";
  expect_message(error_of(head + "radius = -1.2e-3\n"), 3, "fibers[0].radius = -0.0012",
                 "must be > 0 (m)");
  expect_message(error_of(head + "radius = 0.0\n"), 3, "fibers[0].radius = 0", "must be > 0 (m)");
}

TEST(SceneParser, FiberNeedsTwoNodesAndALengthAboveItsDiameter) {
  expect_message(error_of("[[fibers]]\nnodes = 1\n"), 2, "fibers[0].nodes = 1", "must be >= 2");
  EXPECT_NO_THROW(parse_scene("[[fibers]]\nnodes = 2\n", kFile));
  expect_message(error_of("[[fibers]]\nradius = 1e-3\nlength = 2e-3\n"), 3,
                 "fibers[0].length = 0.002", "must exceed the diameter 2 r");
  expect_message(error_of("[[fibers]]\ndirection = [0, 0, 0]\n"), 2, "fibers[0].direction",
                 "must be a non-zero vector");
}

TEST(SceneParser, PoissonRatioMustLieInTheOpenInterval) {
  for (const char* bad : {"0.5", "-1.0", "0.7", "-3.0"}) {
    const std::string msg = error_of(std::string("[[materials]]\npoisson = ") + bad + "\n");
    expect_message(msg, 2, "materials[0].poisson", "must lie in (-1, 0.5)");
  }
  for (const char* good : {"0.49", "-0.99", "0.0"})
    EXPECT_NO_THROW(parse_scene(std::string("[[materials]]\npoisson = ") + good + "\n", kFile));
}

TEST(SceneParser, MaterialModuliAndDensityMustBePositive) {
  expect_message(error_of("[[materials]]\ndensity = 0.0\n"), 2, "materials[0].density = 0",
                 "must be > 0 (kg/m^3)");
  expect_message(error_of("[[materials]]\ndensity = -1000.0\n"), 2, "materials[0].density",
                 "must be > 0 (kg/m^3)");
  expect_message(error_of("[[materials]]\nyoungs = -1.0\n"), 2, "materials[0].youngs",
                 "must be > 0 (Pa)");
  expect_message(error_of("[[materials]]\nbond_youngs = 0\n"), 2, "materials[0].bond_youngs",
                 "must be > 0 (Pa)");
  expect_message(error_of("[[materials]]\nbond_damping = -0.1\n"), 2,
                 "materials[0].bond_damping", "must be >= 0");
  expect_message(error_of("[[materials]]\ncontact_damping = 1.0\n"), 2,
                 "materials[0].contact_damping", "must lie in [0, 1)");
  expect_message(error_of("[[materials]]\ndamping_length = -1e-3\n"), 2,
                 "materials[0].damping_length", "must be >= 0 (m");
  expect_message(error_of("[[materials]]\ndamping_length = inf\n"), 2,
                 "materials[0].damping_length", "must be finite");
}

TEST(SceneParser, TimeStepMustBePositive) {
  expect_message(error_of("[simulation]\ndt = 0.0\n"), 2, "simulation.dt = 0", "must be > 0 (s)");
  expect_message(error_of("[simulation]\ndt = -1e-6\n"), 2, "simulation.dt = -1e-06",
                 "must be > 0 (s)");
  expect_message(error_of("[simulation]\ndt = nan\n"), 2, "simulation.dt", "must be > 0 (s)");
  expect_message(error_of("[simulation]\nduration = -1.0\n"), 2, "simulation.duration",
                 "must be >= 0 (s)");
}

TEST(SceneParser, OtherSimulationStopAndOutputRules) {
  expect_message(error_of("[simulation]\nglobal_damping = -1.0\n"), 2, "simulation.global_damping",
                 "must be >= 0 (1/s)");
  expect_message(error_of("[simulation]\nnode_inertia = \"disk\"\n"), 2,
                 "simulation.node_inertia = \"disk\"", "must be \"rod\" or \"sphere\"");
  expect_message(error_of("[simulation]\nthreads = 0\n"), 2, "simulation.threads", "must be >= 1");
  expect_message(error_of("[stop]\ncheck_interval = 0\n"), 2, "stop.check_interval",
                 "must be >= 1 (steps)");
  expect_message(error_of("[stop]\nmax_force_below = -1.0\n"), 2, "stop.max_force_below",
                 "must be >= 0 (N)");
  expect_message(error_of("[stop]\nkinetic_energy_below = -1.0\n"), 2,
                 "stop.kinetic_energy_below", "must be >= 0 (J)");
  expect_message(error_of("[output]\ninterval = -1.0\n"), 2, "output.interval", "must be >= 0 (s)");
  expect_message(error_of(std::string(kBase) + "[[loads]]\nramp_time = -1.0\n"), 15,
                 "loads[0].ramp_time", "must be >= 0 (s)");
}

TEST(SceneParser, TimeStepAboveTheCriticalEstimateIsRefused) {
  const Scene ok = parse_scene(kBase, kFile);
  const double dt_c = Simulation(ok).critical_time_step();
  ASSERT_GT(dt_c, ok.dt);
  EXPECT_NO_THROW(validate_time_step(ok, dt_c));

  Scene big = parse_scene(kBase, kFile, {"simulation.dt=1e-3"});
  try {
    validate_time_step(big, Simulation(big).critical_time_step());
    ADD_FAILURE() << "dt = 1e-3 s accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(kFile), std::string::npos) << msg;
    EXPECT_NE(msg.find("simulation.dt = 0.001"), std::string::npos) << msg;
    EXPECT_NE(msg.find("exceeds the critical time step estimate"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ratio"), std::string::npos) << msg;
    EXPECT_NE(msg.find("allow_unstable_dt"), std::string::npos) << msg;
  }
  big = parse_scene(kBase, kFile, {"simulation.dt=1e-3", "simulation.allow_unstable_dt=true"});
  EXPECT_TRUE(big.allow_unstable_dt);
  EXPECT_NO_THROW(validate_time_step(big, Simulation(big).critical_time_step()));
}

TEST(SceneParser, FixedAndLoadIndicesMustNameAFiberAndNode) {
  const std::string base(kBase);  // one fiber of 11 nodes; next line is 14
  expect_message(error_of(base + "[[fixed]]\nfiber = 1\n"), 15, "fixed[0].fiber = 1",
                 "must index a fiber");
  expect_message(error_of(base + "[[fixed]]\nfiber = -1\n"), 15, "fixed[0].fiber = -1",
                 "must index a fiber");
  expect_message(error_of(base + "[[fixed]]\nnode = 11\n"), 15, "fixed[0].node = 11",
                 "must index a node of the fiber (0..10, or -1 for the last)");
  expect_message(error_of(base + "[[loads]]\nnode = -12\n"), 15, "loads[0].node = -12",
                 "must index a node of the fiber");
  expect_message(error_of(base + "[[loads]]\nfiber = 2\n"), 15, "loads[0].fiber = 2",
                 "must index a fiber");
  // -N_n .. N_n - 1 are valid (negative counts from the end).
  EXPECT_NO_THROW(parse_scene(base + "[[fixed]]\nnode = -11\n[[loads]]\nnode = 10\n", kFile));
  // No fibers at all: any index is out of range.
  expect_message(error_of("[[fixed]]\nfiber = 0\nnode = 0\n"), 2, "fixed[0].fiber",
                 "must index a fiber");
}

TEST(SceneParser, MaterialNamesAreResolved) {
  const std::string two = "[[materials]]\nname = \"pet\"\n[[materials]]\nname = \"nylon\"\n";
  std::string msg = error_of(two + "[[fibers]]\nmaterial = \"pett\"\n");
  expect_message(msg, 6, "fibers[0].material = \"pett\"", "no material of that name");
  EXPECT_NE(msg.find("did you mean 'pet'?"), std::string::npos) << msg;
  expect_message(error_of(two + "[[fibers]]\nnodes = 3\n"), 5, "fibers[0].material",
                 "is required when the scene defines several materials");
  expect_message(error_of("[[materials]]\nname = \"a\"\n[[materials]]\nname = \"a\"\n"), 4,
                 "materials[1].name = \"a\"", "duplicates an earlier material name");
  const Scene s = parse_scene(two + "[[fibers]]\nmaterial = \"nylon\"\n", kFile);
  EXPECT_EQ(s.fibers[0].material, 1);
}

TEST(SceneParser, SetOverridesReplaceAndAddKeys) {
  const Scene s = parse_scene(kBase, kFile,
                              {"simulation.dt=2e-5", "fibers.0.nodes=21",
                               "contact.tangential_model=coulomb", "stop.min_time=0.25",
                               "materials.0.name=\"pet\"", "simulation.gravity=[0, 0, -9.81]"});
  EXPECT_DOUBLE_EQ(s.dt, 2e-5);
  EXPECT_EQ(s.fibers[0].nodes, 21);
  EXPECT_EQ(s.contact.tangential, contact::TangentialModel::coulomb);  // bare word = string
  EXPECT_DOUBLE_EQ(s.stop.min_time, 0.25);                            // new table
  EXPECT_DOUBLE_EQ(s.gravity.z(), -9.81);
  EXPECT_DOUBLE_EQ(s.duration, 0.01);  // untouched keys keep the file's value
}

TEST(SceneParser, SetOverridesAreValidatedLikeTheFile) {
  // The overridden value has no line in the file: the message names the file
  // and the key path.
  std::string msg = error_of(kBase, {"fibers.0.radius=-1.0"});
  EXPECT_NE(msg.find(kFile), std::string::npos) << msg;
  EXPECT_NE(msg.find("fibers[0].radius = -1: must be > 0 (m)"), std::string::npos) << msg;
  msg = error_of(kBase, {"simulation.dtt=1e-5"});
  EXPECT_NE(msg.find("simulation.dtt: unknown key (did you mean 'dt'?)"), std::string::npos) << msg;
  msg = error_of(kBase, {"simulation.dt"});
  EXPECT_NE(msg.find("--set simulation.dt: expected key.path=value"), std::string::npos) << msg;
  msg = error_of(kBase, {"=3"});
  EXPECT_NE(msg.find("expected key.path=value"), std::string::npos) << msg;
  msg = error_of(kBase, {"fibers.3.nodes=5"});
  EXPECT_NE(msg.find("index 3 out of range"), std::string::npos) << msg;
  msg = error_of(kBase, {"fibers.first.nodes=5"});
  EXPECT_NE(msg.find("'first' must be an array index"), std::string::npos) << msg;
  msg = error_of(kBase, {"simulation.dt.x=1"});
  EXPECT_NE(msg.find("does not name a table entry"), std::string::npos) << msg;
}

TEST(SceneParser, LoadSceneReportsAMissingFile) {
  try {
    load_scene("/nonexistent/dir/scene.toml");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.toml: cannot open scene file"),
              std::string::npos)
        << e.what();
  }
}

TEST(NearestKey, SuggestsOnlyCloseCandidates) {
  const std::vector<std::string> keys = {"dt", "duration", "gravity", "global_damping"};
  EXPECT_EQ(nearest_key("dtt", keys), "dt");
  EXPECT_EQ(nearest_key("gravty", keys), "gravity");
  EXPECT_EQ(nearest_key("global_dampnig", keys), "global_damping");
  EXPECT_EQ(nearest_key("completely_different", keys), "");
}

// BUG (reported): fibers[].positions is an allowed key but read_fibers never
// reads it, so explicit node positions are silently ignored. Enable when the
// parser fills FiberSpec::positions (or rejects the key).
TEST(SceneParser, FiberPositionsAreReadOrRejected) {
  const std::string text =
      "[[fibers]]\nnodes = 3\nlength = 0.0124\nradius = 1e-3\n"
      "positions = [[0.001, 0, 0], [0.006, 0.001, 0], [0.011, 0, 0]]\n";
  try {
    const Scene s = parse_scene(text, kFile);
    ASSERT_EQ(s.fibers[0].positions.size(), 3u);
    EXPECT_DOUBLE_EQ(s.fibers[0].positions[1].y(), 0.001);
  } catch (const InputError& e) {
    expect_message(e.what(), 5, "fibers[0].positions", "");
  }
}


// simulation.quality (model/quality.hpp, docs/tradeoffs.md): the preset fills
// dt where the scene gives none (an explicit dt wins) and leaves the nodes
// per fiber as the scene or the default has them; an unknown name is an
// error naming the presets.
TEST(SceneParser, QualityPresetFillsOnlyWhatTheSceneLeavesOut) {
  const QualityPreset* fast = find_quality_preset("fast");
  ASSERT_NE(fast, nullptr);
  const std::string fibers = "[[fibers]]\nradius = 1.2e-3\n";
  const Scene a = parse_scene("[simulation]\nquality = \"fast\"\n" + fibers, kFile);
  EXPECT_DOUBLE_EQ(a.dt, fast->dt);
  EXPECT_TRUE(a.dt_from_quality);
  EXPECT_EQ(a.fibers[0].nodes, 11);
  const Scene b = parse_scene(
      "[simulation]\nquality = \"fast\"\ndt = 1e-6\n[[fibers]]\nnodes = 4\n", kFile);
  EXPECT_DOUBLE_EQ(b.dt, 1e-6);
  EXPECT_FALSE(b.dt_from_quality);
  EXPECT_EQ(b.fibers[0].nodes, 4);
  const Scene c = parse_scene("[simulation]\nquality = \"paper\"\n[packing]\ncount = 3\n", kFile);
  EXPECT_DOUBLE_EQ(c.dt, 6e-6);
  EXPECT_EQ(c.packing.nodes, 11);
  const Scene d = parse_scene(fibers, kFile);  // no preset: the documented defaults
  EXPECT_TRUE(d.quality.empty());
  EXPECT_EQ(d.fibers[0].nodes, 11);
  expect_message(error_of("[simulation]\nquality = \"best\"\n"), 2, "simulation.quality",
                 "must be one of \"paper\", \"balanced\", \"fast\"");
}

}  // namespace
}  // namespace fiberdem

namespace fiberdem {
namespace {

// --- initial velocities (fibers[].velocity, angular_velocity, node_*) -------

TEST(SceneParserInitialMotion, ReadsFiberAndPerNodeVelocities) {
  const std::string base(kBase);  // one fiber of 11 nodes; next line is 14
  std::string nodes_v = "node_velocities = [", nodes_w = "node_angular_velocities = [";
  for (int i = 0; i < 11; ++i) {
    nodes_v += (i ? ", " : "") + std::string("[0, 0, ") + std::to_string(i) + "]";
    nodes_w += (i ? ", " : "") + std::string("[") + std::to_string(i) + ", 0, 0]";
  }
  const Scene s = parse_scene(base + "velocity = [0.5, -1, 2]\nangular_velocity = [0, 0, 3]\n" +
                                  nodes_v + "]\n" + nodes_w + "]\n",
                              kFile);
  const FiberSpec& f = s.fibers[0];
  EXPECT_EQ(f.velocity, Eigen::Vector3d(0.5, -1.0, 2.0));
  EXPECT_EQ(f.angular_velocity, Eigen::Vector3d(0.0, 0.0, 3.0));
  ASSERT_EQ(f.node_velocities.size(), 11u);
  ASSERT_EQ(f.node_angular_velocities.size(), 11u);
  EXPECT_EQ(f.node_velocities[7], Eigen::Vector3d(0.0, 0.0, 7.0));
  EXPECT_EQ(f.node_angular_velocities[4], Eigen::Vector3d(4.0, 0.0, 0.0));
  EXPECT_TRUE(f.has_initial_motion());
  // Defaults: at rest, no per-node arrays.
  const Scene d = parse_scene(kBase, kFile);
  EXPECT_TRUE(d.fibers[0].velocity.isZero(0.0));
  EXPECT_TRUE(d.fibers[0].angular_velocity.isZero(0.0));
  EXPECT_TRUE(d.fibers[0].node_velocities.empty());
  EXPECT_FALSE(d.fibers[0].has_initial_motion());
}

TEST(SceneParserInitialMotion, BadVectorsAreNamedWithFileLineAndKey) {
  const std::string base(kBase);
  expect_message(error_of(base + "velocity = [1, 2]\n"), 14, "fibers[0].velocity",
                 "must be an array of 3 numbers");
  expect_message(error_of(base + "velocity = [1, 2, \"x\"]\n"), 14, "fibers[0].velocity",
                 "must be an array of 3 numbers");
  expect_message(error_of(base + "velocity = 1.0\n"), 14, "fibers[0].velocity",
                 "must be an array of 3 numbers");
  expect_message(error_of(base + "velocity = [1, nan, 0]\n"), 14, "fibers[0].velocity",
                 "must be finite (m/s)");
  expect_message(error_of(base + "angular_velocity = [inf, 0, 0]\n"), 14,
                 "fibers[0].angular_velocity", "must be finite (rad/s)");
  expect_message(error_of(base + "angular_velocity = [0, 0]\n"), 14, "fibers[0].angular_velocity",
                 "must be an array of 3 numbers");
  expect_message(error_of(base + "anglar_velocity = [0, 0, 1]\n"), 14, "fibers[0].anglar_velocity",
                 "unknown key (did you mean 'angular_velocity'?)");
}

TEST(SceneParserInitialMotion, PerNodeArraysNeedOneFiniteVectorPerNode) {
  const std::string base(kBase);
  expect_message(error_of(base + "node_velocities = [[0, 0, 1], [0, 0, 2]]\n"), 14,
                 "fibers[0].node_velocities",
                 "must have one [x, y, z] per node: 11 (nodes), got 2");
  expect_message(error_of(base + "node_velocities = [0, 0, 1]\n"), 14, "fibers[0].node_velocities",
                 "must be an array of [x, y, z] arrays");
  expect_message(error_of(base + "node_angular_velocities = [[0, 1]]\n"), 14,
                 "fibers[0].node_angular_velocities", "must be an array of [x, y, z] arrays");
  std::string eleven = "[";
  for (int i = 0; i < 11; ++i)
    eleven += (i ? ", " : "") + std::string(i == 3 ? "[0, -inf, 0]" : "[0, 0, 0]");
  eleven += "]\n";
  expect_message(error_of(base + "node_velocities = " + eleven), 14, "fibers[0].node_velocities",
                 "entry 3 must be finite (m/s)");
  expect_message(error_of(base + "node_angular_velocities = " + eleven), 14,
                 "fibers[0].node_angular_velocities", "entry 3 must be finite (rad/s)");
  // The length follows `nodes` whatever the order of the keys.
  EXPECT_NO_THROW(parse_scene(
      "[[fibers]]\nnode_velocities = [[1, 0, 0], [0, 0, 0], [0, 0, 0]]\nnodes = 3\n", kFile));
}

TEST(SceneParserInitialMotion, FixedNodesMustStartAtRest) {
  const std::string base(kBase);
  expect_message(error_of(base + "velocity = [0, 0, 1]\n[[fixed]]\nnode = 0\n"), 15,
                 "fixed[0].translation", "a fixed node must start at rest");
  expect_message(
      error_of(base + "angular_velocity = [0, 0, 1]\n[[fixed]]\nnode = 0\ntranslation = false\n"),
      15, "fixed[0].rotation", "a fixed node must start at rest");
  std::string tip = "node_velocities = [";
  for (int i = 0; i < 11; ++i)
    tip += (i ? ", " : "") + std::string(i == 10 ? "[0, 0, 1]" : "[0, 0, 0]");
  tip += "]\n";
  // A plucked cantilever: the clamp at rest, the tip moving.
  EXPECT_NO_THROW(parse_scene(base + tip + "[[fixed]]\nnode = 0\n", kFile));
  expect_message(error_of(base + tip + "[[fixed]]\nnode = -1\n"), 15, "fixed[0].translation",
                 "non-zero fibers[0].node_velocities entry");
  // Rotation free, translation fixed, spin-only per node: allowed.
  EXPECT_NO_THROW(parse_scene(base + "[[fixed]]\nnode = 0\nrotation = false\n", kFile));
}

TEST(SceneParserInitialMotion, PackingCheckpointStartsAtRestSoInitialVelocitiesAreRefused) {
  // packing.from only has to exist for the parser.
  const auto file = std::filesystem::temp_directory_path() /
                    ("fiberdem_parser_ckpt_" + std::to_string(::getpid()) + ".bin");
  { std::ofstream(file) << "x"; }
  const std::string packing = "[packing]\ncount = 1\nfrom = \"" + file.string() + "\"\n";
  const std::string base(kBase);
  const std::string msg = error_of(base + "velocity = [0, 0, 1]\n" + packing);
  expect_message(msg, 17, "packing.from", "fibers[0] has an initial velocity");
  EXPECT_NO_THROW(parse_scene(base + packing, kFile));
  std::filesystem::remove(file);
}

TEST(SceneParserPacking, ResampleNeedsACheckpointToResample) {
  const std::string msg = error_of("[packing]\ncount = 2\nresample = true\n");
  expect_message(msg, 3, "packing.resample", "needs packing.from or packing.from_scene");
  const std::string typed = error_of("[packing]\ncount = 2\nresample = 1\n");
  EXPECT_NE(typed.find("packing.resample"), std::string::npos) << typed;
}

TEST(SceneParserMaterials, ShearCoefficientIsRangeChecked) {
  EXPECT_DOUBLE_EQ(parse_scene("[[materials]]\nname = \"a\"\nshear_coefficient = 0.886\n", kFile)
                       .materials[0]
                       .shear_coefficient,
                   0.886);
  EXPECT_DOUBLE_EQ(parse_scene("", kFile).materials[0].shear_coefficient, 1.0);
  for (const char* bad : {"0", "-0.5", "2.5", "nan"}) {
    const std::string msg =
        error_of(std::string("[[materials]]\nname = \"a\"\nshear_coefficient = ") + bad + "\n");
    EXPECT_NE(msg.find("materials[0].shear_coefficient"), std::string::npos) << bad << ": " << msg;
  }
}

TEST(SceneParserInitialMotion, SetOverrideIsValidatedLikeTheFile) {
  const Scene s = parse_scene(kBase, kFile, {"fibers.0.velocity=[0, 0, -0.2]"});
  EXPECT_EQ(s.fibers[0].velocity, Eigen::Vector3d(0.0, 0.0, -0.2));
  const std::string msg = error_of(kBase, {"fibers.0.velocity=[0, 0]"});
  EXPECT_NE(msg.find("fibers[0].velocity"), std::string::npos) << msg;
  EXPECT_NE(msg.find("must be an array of 3 numbers"), std::string::npos) << msg;
}

}  // namespace
}  // namespace fiberdem
