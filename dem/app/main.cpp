// fiberdem: DEM simulation of flexible fibers (Guo et al.). Command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sweep.hpp"
#include "tradeoff.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/version.hpp"
#ifdef FIBERDEM_HAVE_CALIBRATION
#include "fiberdem/calibration/cli.hpp"
#endif

int main(int argc, char** argv) {
  using namespace fiberdem::app;
  // Pass-through subcommands with their own parsers.
  if (argc >= 2 && std::strcmp(argv[1], "fem") == 0) return cmd_fem(argc - 1, argv + 1);
  if (argc >= 2 && std::strcmp(argv[1], "calibrate") == 0) {
#ifdef FIBERDEM_HAVE_CALIBRATION
    std::vector<std::string> args(argv + 2, argv + argc);
    try {
      return fiberdem::calibration::calibrate_main(args);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "fiberdem calibrate: %s\n", e.what());
      return 2;
    }
#else
    std::fprintf(stderr, "fiberdem: built without calibration (Ceres)\n");
    return 2;
#endif
  }

  CLI::App app{"fiberdem " + std::string(fiberdem::version()) +
               ": discrete element simulation of flexible fibers (bonded sphero-cylinders)"};
  app.require_subcommand(1);
  app.footer(
      "Also: fiberdem calibrate kappa|damping ... (Ceres fits), fiberdem fem cantilever|crossed-cylinders"
      "|parallel-cylinders|multi-contact-beam ... (deal.II reference). Exit codes: 0 success, 1 failed run or verification, 2 bad input.");

  std::string scene, out, json, vout = "out/verify", resume;
  std::vector<std::string> sets, cases;
  int threads = 0, reps = 5;
  bool force = false, quiet = false;

  auto* run = app.add_subcommand("run", "run a scene file");
  run->add_option("scene", scene, "scene file (TOML)");
  run->add_option("--resume", resume, "continue the run in this output directory from its checkpoint");
  run->add_option("--out,-o", out, "output directory (default: out/<scene name>)");
  run->add_option("--set", sets, "override a scene key: key.path=value (repeatable)");
  run->add_option("--threads,-j", threads, "OpenMP threads (default: the scene's)");
  run->add_flag("--force", force, "overwrite an existing output directory");
  run->add_flag("--quiet,-q", quiet, "no progress on stderr");

  auto* check = app.add_subcommand("check", "validate a scene and print derived quantities");
  check->add_option("scene", scene, "scene file (TOML)")->required();
  check->add_option("--set", sets, "override a scene key: key.path=value (repeatable)");

  auto* verify = app.add_subcommand("verify", "run built-in verification cases");
  verify->add_option("cases", cases, "case names (default: all)");
  verify->add_option("--json", json, "write results as JSON");
  verify->add_option("--out", vout, "folder for case outputs (CSV, PNG)");
  verify->add_option("--threads,-j", threads, "OpenMP threads");

  auto* bench = app.add_subcommand("bench", "performance benchmarks (median of repetitions)");
  bench->add_option("cases", cases, "benchmark cases (default: all)");
  bench->add_option("--json", json, "write results as JSON");
  bench->add_option("--reps", reps, "repetitions per case")->check(CLI::PositiveNumber);
  std::string bench_cache;
  bench->add_option("--cache", bench_cache, "folder for the prepared bed of case 'bed' (default out/bench)");

  SweepOptions sw;
  auto* sweep = app.add_subcommand("sweep", "run a parameter study (docs/sweep.md) and tabulate it");
  sweep->add_option("sweep_file", sw.file, "sweep file (TOML)")->required();
  sweep->add_option("--out,-o", sw.out, "output folder (default: out/sweeps/<sweep name>)");
  sweep->add_option("--jobs,-j", sw.jobs, "cases at a time (default: cores / threads per case)")
      ->check(CLI::PositiveNumber);
  sweep->add_flag("--dry-run", sw.dry_run, "print the cases and what would be done; write nothing");
  sweep->add_flag("--table-only", sw.table_only, "only write DIR/sweep.csv from the case folders");
  sweep->add_flag("--retry-failed", sw.retry_failed, "run failed cases again from the start");

  TradeoffOptions tr;
  auto* tradeoff = app.add_subcommand(
      "tradeoff", "run a speed-accuracy study (docs/tradeoffs.md): cost and error of each knob");
  tradeoff->add_option("study_file", tr.file, "study file (a sweep file with [tradeoff])")->required();
  tradeoff->add_option("--out,-o", tr.out, "output folder (default: out/tradeoff/<study name>)");
  tradeoff->add_option("--jobs,-j", tr.jobs, "runs at a time (default: cores / threads per run)")
      ->check(CLI::PositiveNumber);
  tradeoff->add_flag("--analyze-only", tr.analyze_only,
                     "run nothing; tabulate the runs already in the folder");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*run) {
      if (scene.empty() == resume.empty()) {
        std::fprintf(stderr, "error: run needs a scene file or --resume DIR (not both)\n");
        return 2;
      }
      return cmd_run(scene, out, sets, threads, force, quiet, resume);
    }
    if (*check) return cmd_check(scene, sets);
    if (*verify) return cmd_verify(cases, json, vout, threads > 0 ? threads : 1);
    if (*bench) return cmd_bench(cases, json, reps, bench_cache);
    if (*sweep) return cmd_sweep(sw);
    if (*tradeoff) return cmd_tradeoff(tr);
  } catch (const fiberdem::CheckpointError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const fiberdem::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 2;
}
