#pragma once
// The subcommands of the fiberdem executable; each returns the exit code
// (0 success, 1 failed run or verification, 2 bad input).
#include <cstdint>
#include <string>
#include <vector>

namespace fiberdem {
struct Scene;
}

namespace fiberdem::app {
// What `fiberdem check` prints as the runtime estimate (and `sweep --dry-run`
// per case): steps to the planned end, seconds on one idle core.
struct RunEstimate {
  double t_end = 0.0, steps = 0.0, seconds = 0.0, ns = 0.0;
  bool contacts = false;
};
RunEstimate estimate_run(const Scene& scene);

// `fiberdem run`: a scene file, or --resume DIR (docs/scene-format.md,
// "Resuming a run": --set limited to a whitelist, --out and --force refused).
struct RunArgs {
  std::string scene, out, resume;
  std::vector<std::string> sets;
  int threads = 0;
  bool force = false, quiet = false;
  std::int64_t stop_after_step = 0;  // testing: stop like SIGINT after this step
  std::vector<std::string> argv;     // the command line, for run.json
};
int cmd_run(const RunArgs& args);
int cmd_check(const std::string& scene, const std::vector<std::string>& sets);
int cmd_verify(const std::vector<std::string>& cases, const std::string& json,
               const std::string& out, int threads);
// Cases bonds, bed (default: all). cache_dir holds the prepared bed (default out/bench).
int cmd_bench(const std::vector<std::string>& cases, const std::string& json, int reps,
              const std::string& cache_dir);
int cmd_fem(int argc, char** argv);
// verify --list, bench --list: the case names (and descriptions), exit 0.
int cmd_verify_list();
int cmd_bench_list();
}  // namespace fiberdem::app
