// fiberdem: DEM simulation of flexible fibers (Guo et al.). Command line.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <optional>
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

namespace {
constexpr const char* kSubcommands[] = {"run",   "check",    "verify",    "bench",
                                        "sweep", "tradeoff", "calibrate", "fem"};

// What main does before the CLI11 parser: --version, an unknown subcommand
// (named, with the nearest one), and the subcommands with their own parsers
// (fem, calibrate). nullopt: none of these, parse the command line.
std::optional<int> early_exit(int argc, char** argv) {
  using fiberdem::app::cmd_fem;
  if (argc == 2 && (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "-V") == 0)) {
    std::printf("fiberdem %s (commit %s, %s build)\n", std::string(fiberdem::version()).c_str(),
                std::string(fiberdem::git_commit()).c_str(),
                std::string(fiberdem::build_type()).c_str());
    return 0;
  }
  // An unknown subcommand is named as such, with the nearest one suggested.
  if (argc >= 2 && argv[1][0] != '-') {
    const std::vector<std::string> known(std::begin(kSubcommands), std::end(kSubcommands));
    if (std::find(known.begin(), known.end(), argv[1]) == known.end()) {
      const std::string near = fiberdem::nearest_key(argv[1], known);
      std::fprintf(stderr, "error: unknown subcommand '%s'%s; subcommands: run, check, verify, bench, sweep, "
                   "tradeoff, calibrate, fem (fiberdem --help)\n",
                   argv[1], near.empty() ? "" : (" (did you mean '" + near + "'?)").c_str());
      return 2;
    }
  }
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
  return std::nullopt;
}

// The exit code of a subcommand's exception: 2 for bad input (also a
// checkpoint that cannot be read, sizes beyond the memory, a file system
// error), 1 for anything else.
int exit_code_of_exception() {
  try {
    throw;
  } catch (const fiberdem::CheckpointError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const fiberdem::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    // Scene::validate() refuses sizes beyond the machine's memory; what is
    // left is a scene that needs more than is free right now.
    std::fprintf(stderr,
                 "error: out of memory: the input needs more memory than is available "
                 "(fiberdem check prints the estimate)\n");
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "error: %s%s%s: %s\n", e.path1().string().c_str(),
                 e.path2().empty() ? "" : " -> ", e.path2().string().c_str(),
                 e.code().message().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fiberdem::app;
  if (const auto code = early_exit(argc, argv)) return *code;

  CLI::App app{"fiberdem " + std::string(fiberdem::version()) +
               ": discrete element simulation of flexible fibers (bonded sphero-cylinders)"};
  app.require_subcommand(1);
  app.footer(
      "Also: fiberdem calibrate kappa|damping ... (Ceres fits), fiberdem fem cantilever|crossed-cylinders"
      "|parallel-cylinders|multi-contact-beam ... (deal.II reference). Exit codes: 0 success, 1 failed run or verification, 2 bad input.");

  std::string scene, out, json, vout = "out/verify", resume;
  std::vector<std::string> sets, cases;
  int threads = 0, reps = 5;
  bool force = false, quiet = false, list = false;

  auto* run = app.add_subcommand("run", "run a scene file");
  run->add_option("scene", scene, "scene file (TOML)");
  run->add_option("--resume", resume, "continue the run in this output directory from its checkpoint");
  run->add_option("--out,-o", out, "output directory (default: the scene's output.dir, else out/<scene name>)");
  run->add_option("--set", sets, "override a scene key: key.path=value (repeatable)");
  run->add_option("--threads,-j", threads, "OpenMP threads (default: the scene's)")->check(CLI::Range(1, 1024));
  run->add_flag("--force", force, "overwrite an existing output directory");
  run->add_flag("--quiet,-q", quiet, "no progress on stderr");
  std::int64_t stop_after_step = 0;
  // For tests of interrupt + resume (tests/cli/resume_test.sh): ends the run
  // after this step exactly as SIGINT would (checkpoint, INTERRUPTED).
  run->add_option("--stop-after-step", stop_after_step, "testing: stop like SIGINT after this step")
      ->check(CLI::PositiveNumber)
      ->group("");

  auto* check = app.add_subcommand("check", "validate a scene and print derived quantities");
  check->add_option("scene", scene, "scene file (TOML)")->required();
  check->add_option("--set", sets, "override a scene key: key.path=value (repeatable)");

  auto* verify = app.add_subcommand("verify", "run built-in verification cases");
  verify->add_option("cases", cases, "case names (default: all)");
  verify->add_option("--json", json, "write results as JSON");
  verify->add_option("--out", vout, "folder for case outputs (CSV, PNG)");
  verify->add_option("--threads,-j", threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  verify->add_flag("--list", list, "print the case names and descriptions; run nothing");

  auto* bench = app.add_subcommand("bench", "performance benchmarks (median of repetitions)");
  bench->add_option("cases", cases, "benchmark cases (default: all but the growth cases; --list)");
  bench->add_option("--json", json, "write results as JSON");
  bench->add_option("--reps", reps, "repetitions per case")->check(CLI::PositiveNumber);
  bench->add_flag("--list", list, "print the benchmark cases; run nothing");
  std::string bench_cache;
  bench->add_option("--cache", bench_cache, "folder for the prepared bed of case 'bed' (default out/bench)");

  SweepOptions sw;
  auto* sweep = app.add_subcommand("sweep", "run a parameter study (docs/sweep.md) and tabulate it");
  sweep->add_option("sweep_file", sw.file, "sweep file (TOML)")->required();
  sweep->add_option("--out,-o", sw.out, "output folder (default: out/sweeps/<sweep name>)");
  sweep->add_option("--jobs,-j", sw.jobs, "cases at a time (default: cores / threads per case; under mpirun: per rank, default 1)")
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
      RunArgs ra;
      ra.scene = scene;
      ra.out = out;
      ra.resume = resume;
      ra.sets = sets;
      ra.threads = threads;
      ra.force = force;
      ra.quiet = quiet;
      ra.stop_after_step = stop_after_step;
      ra.argv.assign(argv, argv + argc);
      return cmd_run(ra);
    }
    if (*check) return cmd_check(scene, sets);
    if (*verify) return list ? cmd_verify_list() : cmd_verify(cases, json, vout, threads > 0 ? threads : 1);
    if (*bench) return list ? cmd_bench_list() : cmd_bench(cases, json, reps, bench_cache);
    if (*sweep) return cmd_sweep(sw);
    if (*tradeoff) return cmd_tradeoff(tr);
  } catch (...) {
    return exit_code_of_exception();
  }
  return 2;
}
