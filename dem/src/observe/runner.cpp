#include "fiberdem/runner.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include <fstream>
#include <optional>
#include <sstream>

#include "engine/contact_engine.hpp"
#include "engine/thread_governor.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/io/output.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/version.hpp"
#include "io/run_folder.hpp"
#include "model/packing.hpp"
#include "observe/observers.hpp"

namespace fiberdem {

std::vector<std::string> timeseries_columns(const Simulation& sim) {
  std::vector<std::string> c = {"time_s",           "kinetic_energy_J", "rotational_kinetic_energy_J",
                                "bond_energy_J",    "contact_energy_J", "max_node_force_N"};
  if (sim.contacts()) {
    const auto extra = sim.contacts()->columns();
    c.insert(c.end(), extra.begin(), extra.end());
  }
  return c;
}

std::vector<double> timeseries_values(const Simulation& sim) {
  const Energies e = sim.energies();
  std::vector<double> v = {sim.time(),     e.kinetic(),       e.kinetic_rotational,
                           e.bond_elastic, e.contact_elastic, sim.max_unbalanced_force()};
  if (sim.contacts()) sim.contacts()->values(sim, v);
  return v;
}

void start_fresh(Simulation& sim) {
  const Scene& scene = sim.scene();
  if (!scene.packing.from.empty())
    load_checkpoint(sim, scene.packing.from,
                    scene.packing.resample ? RestoreMode::resample : RestoreMode::packing);
  if (sim.contacts()) {
    sim.contacts()->place_walls(sim);
    sim.recompute_forces();  // at rest: bond and friction increments are zero
  }
}

double planned_end_time(const Simulation& sim) {
  const double d = sim.scene().duration;
  return sim.contacts() ? std::min(d, sim.contacts()->motion_end_time()) : d;
}

namespace {

// Process CPU time (user + system, all threads): the cost figure that
// survives a shared machine for one-thread runs.
double process_cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// The observers of a run, in the order they see each step.
struct RunObservers {
  std::unique_ptr<ForceSampleObserver> forces;
  std::unique_ptr<TimeSeriesObserver> series;
  std::unique_ptr<VtkObserver> vtk;
  std::unique_ptr<CheckpointObserver> checkpoint;
  std::unique_ptr<ProgressObserver> progress;
  std::vector<Observer*> all() const {
    std::vector<Observer*> v;
    for (Observer* o : std::initializer_list<Observer*>{forces.get(), series.get(), vtk.get(), checkpoint.get(),
                                                        progress.get()})
      if (o) v.push_back(o);
    return v;
  }
};

RunObservers make_observers(const Simulation& sim, const RunOptions& opt,
                            const std::optional<OutputMarks>& marks,
                            std::optional<NeighborRecord> neighbor) {
  const Scene& scene = sim.scene();
  const auto& out = scene.output;
  const double dt = sim.dt();
  const bool append = opt.resume;
  RunObservers o;
  // Fiber-fiber contact force samples for PDFs (paper Fig. 13) while the
  // solid fraction lies in the chosen window.
  if (const auto every = steps_per_interval(out.force_sample_interval, dt); every && sim.contacts())
    // (A resume that turns force samples on starts the file afresh.)
    o.forces = std::make_unique<ForceSampleObserver>(
        opt.out_dir / "contact_forces.csv", every, out.force_sample_phi_min,
        out.force_sample_phi_max, append && marks && marks->sizes.count("contact_forces.csv") > 0);
  o.series = std::make_unique<TimeSeriesObserver>(opt.out_dir / "timeseries.csv", sim,
                                                  steps_per_interval(out.interval, dt), append);
  o.vtk = std::make_unique<VtkObserver>(opt.out_dir, sim,
                                        out.vtk ? steps_per_interval(out.vtk_interval, dt) : 0,
                                        out.vtk, append, marks);
  std::vector<MarkedOutput*> marked = {o.series.get(), o.vtk.get()};
  if (o.forces) marked.push_back(o.forces.get());
  o.checkpoint = std::make_unique<CheckpointObserver>(
      opt.out_dir, steps_per_interval(out.checkpoint_interval, dt), marked, marks,
      std::move(neighbor));
  // The run ends at the scene duration or, earlier, when the wall programs
  // complete (progress and ETA use the earlier of the two).
  o.progress = std::make_unique<ProgressObserver>(opt.progress, planned_end_time(sim));
  return o;
}

nlohmann::json summary_json(const Simulation& sim, const RunSummary& sum, double cpu_time,
                            const ThreadGovernor* governor, int max_threads,
                            const std::filesystem::path& ckpt, const std::string& scene_file) {
  const Scene& scene = sim.scene();
  nlohmann::json j;
  j["status"] = to_string(sum.status);
  j["termination"] = to_string(sum.termination);
  j["message"] = sum.message;
  j["steps"] = sum.steps;
  j["simulated_time_s"] = sum.simulated_time;
  // Everything that differs between two runs of the same scene (wall
  // clock, CPU time, per-process work counters) lives in this one section;
  // the rest of the file is reproducible, also across an interrupt and
  // --resume (docs/reliability.md).
  nlohmann::json tm;
  tm["about"] =
      "wall-clock and per-process figures (of the last process when resumed): they differ between "
      "runs of the same scene; everything outside this section is reproducible";
  tm["wall_time_s"] = sum.wall_time;
  tm["cpu_time_s"] = cpu_time;
  tm["ns_per_node_step"] = sum.ns_per_node_step;
  tm["ns_per_element_step"] = sim.bond_count() > 0
                                  ? sum.ns_per_node_step * static_cast<double>(sim.nodes().size()) /
                                        static_cast<double>(sim.bond_count())
                                  : 0.0;
  // Steps of this process (a resumed run counts from the resume), as the
  // wall figure above.
  tm["cpu_ns_per_element_step"] =
      sum.wall_time > 0.0 ? tm["ns_per_element_step"].get<double>() * cpu_time / sum.wall_time
                          : 0.0;
  {
    // Wall-clock share of each phase (of a resumed run: since the resume).
    const PhaseTimes& pt = sim.phase_times();
    const double tot = pt.total();
    auto share = [&](double v) { return tot > 0.0 ? v / tot : 0.0; };
    tm["phase_seconds"] = {{"neighbor", pt.neighbor},
                           {"fiber_contacts", pt.fiber_contacts},
                           {"wall_contacts", pt.wall_contacts},
                           {"bonds", pt.bonds},
                           {"integration", pt.integration}};
    tm["phase_share"] = {{"neighbor", share(pt.neighbor)},
                         {"fiber_contacts", share(pt.fiber_contacts)},
                         {"wall_contacts", share(pt.wall_contacts)},
                         {"bonds", share(pt.bonds)},
                         {"integration", share(pt.integration)},
                         {"outside_step", sum.wall_time > 0.0 ? 1.0 - tot / sum.wall_time : 0.0}};
  }
  if (const ContactEngine* eng = sim.contacts()) {
    // Candidate-pair work of this process: list rebuilds, and how many pair
    // evaluations the exact travel bound skipped.
    const double ev = static_cast<double>(eng->evaluated_pairs());
    const double sk = static_cast<double>(eng->skipped_pairs());
    tm["contact_search"] = {{"list_builds", eng->rebuilds()},
                            {"pair_evaluations", eng->evaluated_pairs()},
                            {"pairs_skipped_fraction", ev + sk > 0.0 ? sk / (ev + sk) : 0.0},
                            {"joint_carry_overs", eng->joint_carry_overs()}};
  }
  if (governor) {
    tm["threads_adaptive"] = {{"probes", governor->probes()},
                              {"steps_at_1_thread", governor->steps_at_one()},
                              {"steps_at_max_threads", governor->steps_at_many()},
                              {"last_measured_speedup", governor->last_speedup()},
                              {"probe_interval_steps", governor->interval()}};
  }
  j["timing"] = tm;
  j["dt_s"] = sim.dt();
  j["critical_dt_s"] = sim.critical_time_step();
  j["threads"] = max_threads;
  // As run.json has it (absolute), for a fresh and a resumed run alike.
  j["scene"] = scene_file.empty() ? std::string() : std::filesystem::absolute(scene_file).string();
  j["checkpoint"] = sum.status != RunStatus::failure ? ckpt.string() : "kept the last good one";
  if (scene.packing.enabled) {
    const BedMeasure b = measure_bed(sim.nodes().x, scene.packing);
    j["bed"] = {{"height_m", b.height},
                {"solid_fraction", b.solid_fraction},
                {"phi_times_aspect_ratio", b.solid_fraction * b.aspect_ratio},
                {"definition", "98th percentile node height + r above the bottom; phi = fiber volume / (pi R^2 h)"}};
  }
  nlohmann::json fin;
  const auto cols = timeseries_columns(sim);
  const auto vals = timeseries_values(sim);
  for (std::size_t i = 0; i < cols.size(); ++i)
    fin[cols[i]] = std::isfinite(vals[i]) ? nlohmann::json(vals[i]) : nlohmann::json(nullptr);
  j["final"] = fin;
  return j;
}

}  // namespace

namespace {

std::string toml_string(const std::string& v) {
  std::string q = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// A run.log line: "[2026-12-22T06:00:00Z] text".
std::string stamped(const std::string& text) {
  std::string s = "[";
  s += utc_now();
  s += "] ";
  s += text;
  return s;
}

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": not a valid run record (corrupt or edited: " + e.what() +
                     ")");
  }
}

// A run that has ended (SUCCESS or FAILURE in summary.json, or a final
// checkpoint) is not run again: its outputs are final.
void refuse_ended(const std::filesystem::path& dir, const std::optional<OutputMarks>& marks) {
  std::string status = marks ? marks->finished : std::string();
  const auto sum = dir / "summary.json";
  if (std::filesystem::exists(sum)) {
    const auto j = read_json(sum);
    const std::string s = j.is_object() ? j.value("status", "") : "";
    if (s == "SUCCESS" || s == "FAILURE") status = s;
  }
  if (status.empty()) return;
  throw InputError(dir.string() + ": the run has ended (" + status +
                   ", summary.json); nothing to resume, and its outputs are left as they are. "
                   "For a longer or different run, start a new one in another folder (--out)");
}

// --force over an earlier run: its outputs go, so none of them (a longer
// run's later snapshots, force samples of another setting, its summary)
// is mistaken for this run's. Other files in the folder are left.
void remove_run_outputs(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const char* f : {"summary.json", "nodes.csv", "timeseries.csv", "contact_forces.csv",
                        "fibers.pvd", "walls.pvd", "contacts.pvd", "checkpoint.bin", "checkpoint_outputs.json",
                        "checkpoint_neighbor.bin", "run.log", "scene.toml", "run.json"})
    fs::remove(dir / f, ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (e.path().extension() != ".vtp") continue;
    for (const char* stem : {"fibers_", "walls_", "contacts_"})
      if (n.rfind(stem, 0) == 0) fs::remove(e.path(), ec);
  }
}

// run.json of a fresh run: the scene and overrides (read by --resume and
// by fiberdem sweep), the frozen scene copy and the provenance.
nlohmann::json run_record(const Scene& scene, const RunOptions& opt, int threads) {
  namespace fs = std::filesystem;
  nlohmann::json run;
  const std::string file = !opt.scene_file.empty() ? opt.scene_file : scene.source;
  run["scene"] = file.empty() ? std::string() : fs::absolute(file).string();
  run["overrides"] = opt.overrides;
  run["threads"] = threads;
  if (!opt.scene_text.empty()) {
    // What --resume parses: the copy, these overrides (a relative
    // packing.from resolved as at the first run) and each resume's own.
    std::vector<std::string> frozen;
    for (const auto& o : opt.overrides)
      if (o.rfind("packing.from", 0) != 0) frozen.push_back(o);
    if (!scene.packing.from.empty())
      frozen.push_back("packing.from=" +
                       toml_string(fs::absolute(scene.packing.from).lexically_normal().string()));
    run["scene_copy"] = "scene.toml";
    run["scene_copy_hash"] = content_hash(opt.scene_text);
    run["frozen_overrides"] = frozen;
  }
  run["provenance"] = {{"fiberdem_version", std::string(version())},
                       {"git_commit", std::string(git_commit())},
                       {"build_type", std::string(build_type())},
                       {"started_utc", utc_now()},
                       {"command_line", opt.command_line},
                       {"working_directory", fs::current_path().string()}};
  run["resumes"] = nlohmann::json::array();
  return run;
}

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& opt) {
  namespace fs = std::filesystem;
  Simulation sim(scene);
  // Every parallel region of the run takes its thread count from sim (each
  // has a num_threads clause): nothing process-wide is set, so simulations
  // in one process (calibration) do not see each other's setting.
  sim.set_threads(opt.threads > 0 ? opt.threads : scene.threads);
  const fs::path ckpt = opt.out_dir / "checkpoint.bin";
  const std::string scene_file = !opt.scene_file.empty() ? opt.scene_file : scene.source;
  std::optional<FolderLock> lock;
  std::optional<OutputMarks> marks;
  std::optional<NeighborRecord> neighbor;
  std::vector<std::string> log = {
      stamped(std::string(opt.resume ? "resume: " : "run: ") +
              (opt.command_line.empty() ? scene_file : opt.command_line))};
  if (opt.resume) {
    // Every check before anything in the folder changes.
    lock.emplace(opt.out_dir);
    load_checkpoint(sim, ckpt, RestoreMode::resume);
    marks = find_output_marks(opt.out_dir, sim.step_count());
    refuse_ended(opt.out_dir, marks);
    if (!marks)
      throw InputError(
          (opt.out_dir / "checkpoint_outputs.json").string() +
          ": no record of the outputs at the checkpoint (step " + std::to_string(sim.step_count()) +
          "): the folder was written by an older fiberdem or edited; it cannot be resumed "
          "with complete outputs");
    const auto total = std::llround(scene.duration / scene.dt);
    if (sim.step_count() >= total) {
      std::ostringstream os;
      os << opt.out_dir.string() << ": the checkpoint is at t = " << sim.time()
         << " s, at or after simulation.duration = " << scene.duration
         << " s: nothing to run (--set simulation.duration=... extends it)";
      throw InputError(os.str());
    }
    // The neighbor list as the uninterrupted run had it (bookkeeping columns).
    if (ContactEngine* ce = sim.contacts()) {
      neighbor = find_neighbor_record(opt.out_dir, sim.step_count());
      if (neighbor) ce->restore_neighbor(neighbor->reference, neighbor->builds);
    }
    for (const auto& [name, size] : marks->sizes)
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".csv") == 0)
        truncate_csv_output(opt.out_dir, name, size);
    nlohmann::json run = read_json(opt.out_dir / "run.json");
    nlohmann::json& ro = run["resume_overrides"];
    if (!ro.is_array()) ro = nlohmann::json::array();
    for (const auto& o : opt.resume_overrides) ro.push_back(o);
    if (!run["resumes"].is_array()) run["resumes"] = nlohmann::json::array();
    run["resumes"].push_back({{"utc", utc_now()},
                              {"command_line", opt.command_line},
                              {"from_step", sim.step_count()},
                              {"from_time_s", sim.time()},
                              {"overrides", opt.resume_overrides}});
    write_file_atomic(opt.out_dir / "run.json", run.dump(2) + "\n");
  } else {
    validate_time_step(scene, sim.critical_time_step());
    start_fresh(sim);
    prepare_output_dir(opt.out_dir, opt.force);
    lock.emplace(opt.out_dir);
    if (opt.force) remove_run_outputs(opt.out_dir);
    if (!opt.scene_text.empty()) write_file_atomic(opt.out_dir / "scene.toml", opt.scene_text);
    write_file_atomic(opt.out_dir / "run.json",
                      run_record(scene, opt, sim.threads()).dump(2) + "\n");
  }
  for (const auto& w : opt.warnings) log.push_back("warning: " + w);
  append_run_log(opt.out_dir, log);
  try {
    RunObservers observers = make_observers(sim, opt, marks, std::move(neighbor));
    const std::vector<Observer*> all = observers.all();
    for (Observer* o : all) o->start(sim, !opt.resume);

    // More than one thread: let the governor keep the run on the faster of 1
    // and N threads (thread_governor.hpp; results do not depend on it). It is
    // given the time of the step alone, without the observers' output work.
    const int max_threads = sim.threads();
    const bool adaptive = max_threads > 1 && scene.threads_adaptive && opt.adaptive_threads;
    ThreadGovernor governor(adaptive ? max_threads : 1);
    if (adaptive) sim.set_threads(governor.threads());
    auto step_start = std::chrono::steady_clock::now();
    const auto hook = [&](const Simulation& s) {
      if (adaptive) {
        governor.record(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count());
        if (governor.threads() != sim.threads()) sim.set_threads(governor.threads());
      }
      for (Observer* o : all) o->after_step(s);
      step_start = std::chrono::steady_clock::now();
      return opt.stop_after_step <= 0 || s.step_count() != opt.stop_after_step;
    };
    const double cpu0 = process_cpu_seconds();
    RunSummary sum = sim.run(hook, opt.stop_flag);
    const double cpu_time = process_cpu_seconds() - cpu0;
    // An interrupted run is checkpointed before the end-of-run row and
    // snapshot are written: a resume cuts them away, and the resumed outputs
    // equal an uninterrupted run's.
    Observer* ck = observers.checkpoint.get();
    const bool interrupted = sum.status == RunStatus::interrupted;
    if (interrupted) ck->finish(sim, sum);
    for (Observer* o : all)
      if (o != ck || !interrupted) o->finish(sim, sum);
    write_nodes_csv(sim, opt.out_dir / "nodes.csv");
    const nlohmann::json j = summary_json(sim, sum, cpu_time, adaptive ? &governor : nullptr,
                                          max_threads, ckpt, scene_file);
    write_file_atomic(opt.out_dir / "summary.json", j.dump(2) + "\n");
    append_run_log(opt.out_dir, {stamped(sum.brief_report())});
    return sum;
  } catch (const std::exception& e) {
    append_run_log(opt.out_dir, {stamped(std::string("error: ") + e.what())});
    throw;
  }
}

}  // namespace fiberdem
