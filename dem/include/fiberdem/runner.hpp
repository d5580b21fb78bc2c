#pragma once
// `fiberdem run`: a Simulation with its output (time series, VTK, nodes.csv,
// summary.json), progress on stderr and clean interruption.
#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "fiberdem/model/scene.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem {

struct RunOptions {
  std::filesystem::path out_dir;
  bool force = false;
  int threads = 0;          // 0: the scene's value
  bool adaptive_threads = true;  // with threads > 1: the faster of 1 and N (and the scene's threads_adaptive)
  bool progress = true;     // progress line(s) on stderr
  const std::atomic<bool>* stop_flag = nullptr;
  bool resume = false;                  // continue from out_dir/checkpoint.bin
  std::vector<std::string> overrides;   // recorded in run.json for --resume
  // Provenance and the frozen scene (docs/reliability.md, "Resume"). A fresh
  // run writes scene_text (the scene file as read) to out_dir/scene.toml;
  // --resume parses that copy, never the scene file as it is now.
  std::string scene_file;                     // the scene as given (run.json, summary.json)
  std::string scene_text;                     // empty: no copy (scenes built in code)
  std::string command_line;                   // as typed, for run.json
  std::vector<std::string> warnings;          // printed before the run; kept in run.log
  std::vector<std::string> resume_overrides;  // the whitelisted --set of this resume
  std::int64_t stop_after_step = 0;  // testing: stop like SIGINT after this step (0: never)
};

// Column names and current values of the time series (base + contact system).
std::vector<std::string> timeseries_columns(const Simulation& sim);
std::vector<double> timeseries_values(const Simulation& sim);

// The start of a fresh run: the packing of scene.packing.from (if set) is
// loaded, walls with start_gap / cycles are placed, forces recomputed.
void start_fresh(Simulation& sim);

// Simulated time at which a fresh run of sim (after start_fresh) will end:
// the scene duration or, earlier, the end of its wall motion programs.
double planned_end_time(const Simulation& sim);

// Validates (time step), creates the output directory, runs, writes results.
// Throws InputError for bad input before anything is written; the output
// folder is locked while the run writes it (a second run is refused). On
// resume: refuses a run that has ended, cuts every output back to the
// checkpoint (checkpoint_outputs.json) and continues.
RunSummary run_scene(const Scene& scene, const RunOptions& opt);

}  // namespace fiberdem
