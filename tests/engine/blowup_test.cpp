// Blow-up: a run at 1.1 x the critical time step estimate (allowed with
// allow_unstable_dt) must end with RunStatus::failure and a diagnostic that
// names the step, and run_scene must keep the last good checkpoint instead
// of overwriting it with the bad state.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>

#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/runner.hpp"
#include "scene_builder.hpp"

namespace fiberdem {
namespace {

using test::SceneBuilder;

namespace fs = std::filesystem;

// A cantilever of 11 nodes sagging under gravity: the sag excites every
// bond mode, so an unstable step grows from the first steps on.
Scene cantilever(double dt_factor) {
  Scene s = SceneBuilder()
                .fiber(FiberSpec{})
                .fix(FixedNode{0, 0, true, true})
                .gravity(Eigen::Vector3d(0.0, 0.0, -9.81))
                .dt_fraction(dt_factor)
                .build();
  s.allow_unstable_dt = true;
  s.source = "blowup_cantilever.toml";  // run_scene records fs::absolute(source)
  s.duration = 20000 * s.dt;
  s.output.checkpoint_interval = 50 * s.dt;
  s.output.vtk = false;
  return s;
}

TEST(BlowUp, UnstableStepFailsWithDiagnosticNamingTheStep) {
  const fs::path dir = fs::temp_directory_path() / ("fiberdem_engine_blowup_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  const Scene scene = cantilever(1.1);
  const RunSummary s = run_scene(scene, opt);
  ASSERT_EQ(s.status, RunStatus::failure) << s.message;
  EXPECT_EQ(s.termination, Termination::blow_up);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(s.message, m, std::regex("at step ([0-9]+)"))) << s.message;
  EXPECT_EQ(std::stoll(m[1].str()), s.steps) << "diagnostic names another step: " << s.message;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  fs::remove_all(dir);
}

// Was an engine bug (fixed: the runner checkpoints only healthy states and at step 0). run_scene saved the
// periodic checkpoint from the step hook, but Simulation::run checks health
// only every stop.check_interval (1000) steps, so the checkpoint of step 950
// already holds NaN when the failure is detected at step 1000. Fix: in
// Simulation::run, also run blow_up_diagnostic() on steps where the
// checkpoint interval falls (before the hook), or expose it and let the
// runner refuse to save an unhealthy state.
TEST(BlowUp, KeepsLastGoodCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("fiberdem_engine_blowup2_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir;
  opt.progress = false;
  const Scene scene = cantilever(1.1);
  const RunSummary s = run_scene(scene, opt);
  ASSERT_EQ(s.status, RunStatus::failure) << s.message;

  // The checkpoint on disk is a good state from before the failure.
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  Simulation sim(scene);
  load_checkpoint(sim, dir / "checkpoint.bin", RestoreMode::resume);
  EXPECT_LT(sim.step_count(), s.steps);
  for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
    ASSERT_TRUE(sim.nodes().x[i].allFinite() && sim.nodes().v[i].allFinite())
        << "checkpoint of step " << sim.step_count() << " holds a non-finite node " << i;
    // "Good" = not yet blown up: bonds within the guard of the diagnostic
    // (2 x the rest length), i.e. no node farther from the clamp than the
    // fiber could reach.
    ASSERT_LT(sim.nodes().x[i].norm(), 2.0 * scene.fibers[0].length)
        << "checkpoint of step " << sim.step_count() << " holds an exploded state (node " << i << ")";
  }
  fs::remove_all(dir);
}

TEST(BlowUp, StableStepAtNinetyPercentRunsThrough) {
  // Control: the same scene at 0.9 x the estimate does not fail, so the
  // failure above is the step, not the scene.
  Scene scene = cantilever(0.9);
  scene.duration = 5000 * scene.dt;
  Simulation sim(scene);
  const RunSummary s = sim.run();
  EXPECT_EQ(s.status, RunStatus::success) << s.message;
}

}  // namespace
}  // namespace fiberdem
