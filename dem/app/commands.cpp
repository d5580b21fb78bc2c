#include "commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/io/output.hpp"
#include "fiberdem/io/run_record.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/model/quality.hpp"
#include "fiberdem/model/stability.hpp"
#include "fiberdem/resources.hpp"
#include "fiberdem/runner.hpp"
#include "fiberdem/simulation.hpp"
#include "fiberdem/verify.hpp"

namespace fiberdem::app {

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_stop{false};  // set by SIGINT/SIGTERM only
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

namespace {

// --set keys a resume may change (docs/scene-format.md, "Resuming a run"):
// how long the run goes on and how often it writes. Nothing that changes
// the physics of the steps already taken or to come.
constexpr const char* kResumeWhitelist[] = {"simulation.duration", "output.interval",
                                            "output.vtk_interval", "output.checkpoint_interval",
                                            "output.force_sample_interval"};

std::string set_key(const std::string& s) {
  const auto eq = s.find('=');
  std::string k = s.substr(0, eq);
  const auto b = k.find_first_not_of(" \t"), e = k.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : k.substr(b, e - b + 1);
}

void refuse_resume_overrides(const std::vector<std::string>& sets) {
  for (const auto& s : sets) {
    const std::string k = set_key(s);
    if (std::find(std::begin(kResumeWhitelist), std::end(kResumeWhitelist), k) !=
        std::end(kResumeWhitelist))
      continue;
    std::string list;
    for (const char* w : kResumeWhitelist) list += std::string(list.empty() ? "" : ", ") + w;
    throw InputError("--set " + s + ": '" + k +
                     "' cannot be changed on --resume (the run continues the scene "
                     "it started with); allowed: " +
                     list);
  }
}

// What a resume runs: the frozen copy of the first run (DIR/scene.toml) with
// its overrides, each earlier resume's and this one's.
struct FrozenRun {
  std::string scene_file;  // as the first run was given it
  std::string text;
  std::vector<std::string> original, frozen;
  int threads = 0;
};

FrozenRun read_frozen_run(const fs::path& dir) {
  FrozenRun r;
  if (!fs::is_directory(dir))
    throw InputError(dir.string() + ": not a run directory (no such directory)");
  const fs::path rec = dir / "run.json";
  std::ifstream in(rec);
  if (!in) throw InputError(dir.string() + ": not a run directory (no run.json)");
  std::string hash;
  try {
    const auto j = nlohmann::json::parse(in);
    r.scene_file = j.at("scene").get<std::string>();
    r.original = j.at("overrides").get<std::vector<std::string>>();
    r.threads = j.value("threads", 0);
    if (!j.contains("scene_copy"))
      throw InputError(
          rec.string() +
          ": the run has no frozen scene copy (started by a fiberdem before "
          "0.1.0 of 2026-12-22, or built in code); it cannot be resumed safely: run it again");
    r.frozen = j.at("frozen_overrides").get<std::vector<std::string>>();
    if (j.contains("resume_overrides"))
      for (const auto& o : j.at("resume_overrides").get<std::vector<std::string>>())
        r.frozen.push_back(o);
    hash = j.at("scene_copy_hash").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(rec.string() + ": not a valid run record (corrupt or edited: " + e.what() +
                     ")");
  }
  const fs::path copy = dir / "scene.toml";
  r.text = read_scene_file(copy);
  if (content_hash(r.text) != hash)
    throw InputError(
        copy.string() +
        ": edited after the run started (its hash differs from run.json's); "
        "a resume continues the scene the run started with: restore it or start a new run");
  return r;
}

std::string quoted_command_line(const std::vector<std::string>& args) {
  std::string c;
  for (const auto& a : args) {
    const bool plain =
        !a.empty() && a.find_first_of(" \t\n'\"\\$`*?;&|<>()[]{}") == std::string::npos;
    std::string q = plain ? a : "'";
    if (!plain) {
      for (char ch : a) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      q += "'";
    }
    c += (c.empty() ? "" : " ") + q;
  }
  return c;
}

}  // namespace

int cmd_run(const RunArgs& a) {
  if (!a.resume.empty() && (!a.out.empty() || a.force))
    throw InputError(
        std::string(!a.out.empty() ? "--out" : "--force") +
        " cannot be used with --resume: a run is resumed in its own folder and never overwritten "
        "(to start over: fiberdem run SCENE --out DIR --force)");
  std::string scene_file = a.scene, text;
  std::vector<std::string> sets = a.sets, original = a.sets;
  int threads = a.threads;
  if (!a.resume.empty()) {
    refuse_resume_overrides(a.sets);
    FrozenRun fr = read_frozen_run(a.resume);
    scene_file = fr.scene_file;
    text = std::move(fr.text);
    original = fr.original;
    sets = fr.frozen;
    sets.insert(sets.end(), a.sets.begin(), a.sets.end());
    if (threads <= 0) threads = fr.threads;
  } else {
    text = read_scene_file(scene_file);
  }
  // A resume parses (and validates) the frozen copy; error lines point into it.
  const Scene scene = a.resume.empty()
                          ? parse_scene(text, scene_file, sets)
                          : parse_scene(text, (fs::path(a.resume) / "scene.toml").string(), sets);
  RunOptions opt;
  opt.resume = !a.resume.empty();
  opt.overrides = original;
  opt.out_dir = !a.resume.empty() ? fs::path(a.resume)
                : a.out.empty()   ? default_output_dir(scene)
                                  : fs::path(a.out);
  opt.force = a.force;
  opt.threads = threads;
  opt.progress = !a.quiet;
  opt.stop_flag = &g_stop;
  opt.scene_file = scene_file;
  opt.scene_text = a.resume.empty() ? text : std::string();
  opt.command_line = quoted_command_line(a.argv);
  opt.resume_overrides = a.resume.empty() ? std::vector<std::string>{} : a.sets;
  opt.stop_after_step = a.stop_after_step;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  {
    // The pre-run warnings of `fiberdem check` (docs/stability.md), also
    // kept in DIR/run.log.
    const Simulation probe(scene);
    for (const auto& w : stability_warnings(scene, probe.critical_time_step())) {
      if (!a.quiet) std::fprintf(stderr, "warning: %s\n", w.text.c_str());
      opt.warnings.push_back(w.text);
    }
  }
  const RunSummary s = run_scene(scene, opt);
  std::printf("%s\n", s.brief_report().c_str());
  std::printf(
      "results: %s (summary.json, timeseries.csv, nodes.csv, fibers.pvd, checkpoint.bin, run.json, "
      "run.log)\n",
      opt.out_dir.string().c_str());
  if (scene.packing.enabled && s.status != RunStatus::failure) {
    // (A blown-up state has no bed: its metrics are null in summary.json.)
    std::ifstream in(opt.out_dir / "summary.json");
    const auto j = nlohmann::json::parse(in);
    if (j.contains("bed") && j["bed"]["height_m"].is_number() &&
        j["bed"]["solid_fraction"].is_number() && j["bed"]["phi_times_aspect_ratio"].is_number())
      std::printf("bed: height %.4g m, solid fraction %.4f, phi x AR = %.3f (random rod packing: ~5)\n",
                  j["bed"]["height_m"].get<double>(), j["bed"]["solid_fraction"].get<double>(),
                  j["bed"]["phi_times_aspect_ratio"].get<double>());
  }
  if (s.status == RunStatus::failure) {
    std::fprintf(stderr, "error: %s\n", s.message.c_str());
    return 1;
  }
  return 0;
}

namespace {
// Costs measured on one idle core, 2026-12-15 (docs/performance.md): the
// quick-preset compression cycle 568 ns per element-step (the dense bed of
// `fiberdem bench bed`: 492), the free fibers of `fiberdem bench bonds`
// 66 ns per node-step. A shared machine is up to 2x slower.
constexpr double kBedNsPerElementStep = 570.0;
constexpr double kBondsNsPerNodeStep = 66.0;
}  // namespace

// Runtime estimate on one core from measured costs (docs/performance.md,
// 2026-12-15, 2-core AMD EPYC): the dense bed of `fiberdem bench bed`
// (contacts), the free fibers of `fiberdem bench bonds` (no contacts).
RunEstimate estimate_run(const Scene& scene) {
  Simulation est(scene);
  start_fresh(est);  // the packing and the wall placement decide when the program ends
  RunEstimate e;
  e.t_end = planned_end_time(est);
  e.steps = e.t_end / scene.dt;
  e.contacts = scene.contact.fiber_fiber;
  e.ns = e.contacts ? kBedNsPerElementStep : kBondsNsPerNodeStep;
  const double items = e.contacts ? static_cast<double>(est.bond_count()) : static_cast<double>(est.nodes().size());
  e.seconds = e.steps * items * e.ns * 1e-9;
  return e;
}

int cmd_check(const std::string& scene_file, const std::vector<std::string>& sets) {
  const Scene scene = load_scene(scene_file, sets);
  Simulation sim(scene);
  const double dtc = sim.critical_time_step();
  std::size_t nodes = sim.nodes().size(), bonds = sim.bond_count();
  double mass = 0.0;
  for (double m : sim.nodes().mass) mass += m;
  std::printf("scene: %s\n", scene.source.c_str());
  std::printf("fibers: %zu, nodes: %zu, bonds (elements): %zu, total mass: %.6g kg\n",
              sim.fibers().size(), nodes, bonds, mass);
  for (std::size_t f = 0; f < sim.fibers().size() && f < 3; ++f) {
    const auto& r = sim.fibers()[f];
    const auto& p = sim.params_of_bond(r.first_bond);
    std::printf("fiber %zu: N_n = %u, r = %.4g m, l_b = %.6g m, node mass %.4g kg (end %.4g kg), "
                "inertia %.4g kg m^2\n",
                f, r.nodes, r.radius, r.rest_length, sim.nodes().mass[r.first_node + 1],
                sim.nodes().mass[r.first_node], sim.nodes().inertia[r.first_node + 1]);
    std::printf("  bond stiffness: K_n = %.4g N/m, K_t = %.4g N/m, K_twist = %.4g N m, K_bend = %.4g N m\n",
                p.kn, p.kt, p.ktwist, p.kbend);
  }
  if (sim.fibers().size() > 3) std::printf("(%zu more fibers)\n", sim.fibers().size() - 3);
  const double steps = scene.duration / scene.dt;
  std::printf("dt = %.4g s, critical estimate %.4g s, ratio %.3f\n", scene.dt, dtc, scene.dt / dtc);
  std::printf("duration %.6g s -> %.0f steps\n", scene.duration, steps);
  // State: per node 7 Vec3 + 4 doubles + id; per bond state + loads + params index.
  const double bytes = static_cast<double>(nodes) * (7 * 24 + 4 * 8 + 4) +
                       static_cast<double>(bonds) * (3 * 24 + 8 + 3 * 24 + 8);
  std::printf("memory estimate: %.3g MB (fibers; contacts add ~200 B per candidate pair)\n",
              bytes / 1e6);
  {
    const RunEstimate e = estimate_run(scene);
    std::printf("runtime estimate: %.0f steps to t = %.6g s%s; %.3g s = %.2f h on one idle core at %.0f ns per "
                "%s (measured 2026-12-15, docs/performance.md)\n",
                e.steps, e.t_end, e.t_end < scene.duration ? " (end of the wall program)" : "", e.seconds,
                e.seconds / 3600.0, e.ns, e.contacts ? "element-step" : "node-step");
  }
  if (const QualityPreset* q = find_quality_preset(scene.quality))
    std::printf("quality preset \"%s\": dt = %g s%s; measured: %s\n", q->name, q->dt,
                scene.dt_from_quality ? "" : " (the scene's own dt is used)", q->measured);
  // Pre-run stability warnings (docs/stability.md), each with its number.
  int warnings = 0;
  for (const auto& w : stability_warnings(scene, dtc)) {
    std::printf("warning: %s\n", w.text.c_str());
    ++warnings;
  }
  try {
    validate_time_step(scene, dtc);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  std::printf("check: OK (%d warning%s)\n", warnings, warnings == 1 ? "" : "s");
  return 0;
}

namespace {
std::vector<verify::Case> all_verify_cases() {
  std::vector<verify::Case> all = verify::model_cases();
  for (auto&& v : {verify::contact_cases(), verify::fem_cases(), verify::multi_contact_cases()})
    all.insert(all.end(), v.begin(), v.end());
  return all;
}
}  // namespace

int cmd_verify_list() {
  for (const auto& c : all_verify_cases()) std::printf("%-24s %s\n", c.name.c_str(), c.description.c_str());
  return 0;
}

int cmd_verify(const std::vector<std::string>& names, const std::string& json,
               const std::string& out, int threads) {
  const std::vector<verify::Case> all = all_verify_cases();
  for (const auto& n : names) {
    if (std::none_of(all.begin(), all.end(), [&](const auto& c) { return c.name == n; })) {
      std::fprintf(stderr, "error: unknown verification case '%s'; known:", n.c_str());
      for (const auto& c : all) std::fprintf(stderr, " %s", c.name.c_str());
      std::fprintf(stderr, "\n");
      return 2;
    }
  }
  verify::Context ctx;
  ctx.out_dir = out;
  const Resources res = find_resources();
  ctx.data_dir = res.data();
  ctx.threads = threads;
  std::vector<verify::Row> rows;
  for (const auto& c : all) {
    if (!names.empty() && std::find(names.begin(), names.end(), c.name) == names.end()) continue;
    std::fprintf(stderr, "verify: %s: %s\n", c.name.c_str(), c.description.c_str());
    auto r = c.run(ctx);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  std::printf("%-22s %-44s %14s %14s %10s %s\n", "case", "metric", "value", "reference",
              "tolerance", "pass");
  int failed = 0;
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  for (const auto& r : rows) {
    std::printf("%-22s %-44s %14.7g %14.7g %9.3g%s %s\n", r.case_name.c_str(), r.metric.c_str(),
                r.value, r.reference, r.tolerance, r.relative ? "r" : "a", r.pass ? "yes" : "NO");
    failed += r.pass ? 0 : 1;
    j["cases"].push_back({{"case", r.case_name},
                          {"metric", r.metric},
                          {"value", r.value},
                          {"reference", r.reference},
                          {"tolerance", r.tolerance},
                          {"tolerance_kind", r.relative ? "relative" : "absolute"},
                          {"pass", r.pass}});
  }
  std::printf("%zu checks, %d failed (tolerance: r = relative, a = absolute)\n", rows.size(), failed);
  if (!json.empty()) write_file_atomic(json, j.dump(2) + "\n");
  // Plot of the cantilever case (paper Fig. 2b) when its CSV exists.
  const fs::path csv = fs::path(out) / "cantilever.csv";
  if (fs::exists(csv) && fs::exists(python_interpreter())) {
    std::string cmd = python_interpreter() + " " + (res.scripts() / "plot_cantilever.py").string() + " " +
                      csv.string() + " " +
                      (fs::path(out) / "cantilever.png").string();
    // Overlay the finest shipped FEM curve (issue "FEM reference").
    for (int k = 9; k >= 0; --k) {
      const fs::path fem = ctx.data_dir / "reference" / "fem" / ("cantilever_refine" + std::to_string(k) + ".csv");
      if (fs::exists(fem)) {
        cmd += " " + fem.string();
        break;
      }
    }
    if (std::system(cmd.c_str()) == 0)
      std::printf("plot: %s\n", (fs::path(out) / "cantilever.png").string().c_str());
  }
  return failed ? 1 : 0;
}

int cmd_fem(int argc, char** argv) {
  // Dispatch to the deal.II reference executable next to this one.
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  fs::path dir = n > 0 ? fs::path(std::string(self, static_cast<std::size_t>(n))).parent_path()
                       : fs::path(".");
  const fs::path exe = dir / "fiberdem-fem";
  if (!fs::exists(exe)) {
    std::fprintf(stderr, "error: %s not found (build with -DFIBERDEM_BUILD_FEM=ON)\n",
                 exe.string().c_str());
    return 2;
  }
  std::vector<char*> args;
  std::string exe_s = exe.string();
  args.push_back(exe_s.data());
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(exe_s.c_str(), args.data());
  std::perror("execv fiberdem-fem");
  return 2;
}

}  // namespace fiberdem::app
