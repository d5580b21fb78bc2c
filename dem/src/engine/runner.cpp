#include "fiberdem/runner.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/contact_engine.hpp"
#include "engine/thread_governor.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/io/output.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/model/packing.hpp"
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
  if (!scene.packing.from.empty()) load_checkpoint(sim, scene.packing.from, RestoreMode::packing);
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

RunObservers make_observers(const Simulation& sim, const RunOptions& opt, const std::filesystem::path& ckpt) {
  const Scene& scene = sim.scene();
  const auto& out = scene.output;
  const double dt = sim.dt();
  const bool append = opt.resume;
  RunObservers o;
  // Fiber-fiber contact force samples for PDFs (paper Fig. 13) while the
  // solid fraction lies in the chosen window.
  if (const auto every = steps_per_interval(out.force_sample_interval, dt); every && sim.contacts())
    o.forces = std::make_unique<ForceSampleObserver>(opt.out_dir / "contact_forces.csv", every,
                                                     out.force_sample_phi_min, out.force_sample_phi_max, append);
  o.series = std::make_unique<TimeSeriesObserver>(opt.out_dir / "timeseries.csv", sim,
                                                  steps_per_interval(out.interval, dt), append);
  o.vtk = std::make_unique<VtkObserver>(opt.out_dir, sim, out.vtk ? steps_per_interval(out.vtk_interval, dt) : 0,
                                        out.vtk, append);
  o.checkpoint =
      std::make_unique<CheckpointObserver>(ckpt, steps_per_interval(out.checkpoint_interval, dt), o.series.get());
  // The run ends at the scene duration or, earlier, when the wall programs
  // complete (progress and ETA use the earlier of the two).
  o.progress = std::make_unique<ProgressObserver>(opt.progress, planned_end_time(sim));
  return o;
}

nlohmann::json summary_json(const Simulation& sim, const RunSummary& sum, double cpu_time,
                            const ThreadGovernor* governor, int max_threads, const std::filesystem::path& ckpt) {
  const Scene& scene = sim.scene();
  nlohmann::json j;
  j["status"] = to_string(sum.status);
  j["termination"] = to_string(sum.termination);
  j["message"] = sum.message;
  j["steps"] = sum.steps;
  j["simulated_time_s"] = sum.simulated_time;
  j["wall_time_s"] = sum.wall_time;
  j["cpu_time_s"] = cpu_time;
  j["ns_per_node_step"] = sum.ns_per_node_step;
  j["ns_per_element_step"] = sim.bond_count() > 0
                                 ? sum.ns_per_node_step * static_cast<double>(sim.nodes().size()) /
                                       static_cast<double>(sim.bond_count())
                                 : 0.0;
  // Steps of this process (a resumed run counts from the resume), as the
  // wall figure above.
  j["cpu_ns_per_element_step"] =
      sum.wall_time > 0.0 ? j["ns_per_element_step"].get<double>() * cpu_time / sum.wall_time : 0.0;
  {
    // Wall-clock share of each phase (of a resumed run: since the resume).
    const PhaseTimes& pt = sim.phase_times();
    const double tot = pt.total();
    auto share = [&](double v) { return tot > 0.0 ? v / tot : 0.0; };
    j["phase_seconds"] = {{"neighbor", pt.neighbor},           {"fiber_contacts", pt.fiber_contacts},
                          {"wall_contacts", pt.wall_contacts}, {"bonds", pt.bonds},
                          {"integration", pt.integration}};
    j["phase_share"] = {{"neighbor", share(pt.neighbor)},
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
    j["contact_search"] = {{"list_builds", eng->rebuilds()},
                           {"pair_evaluations", eng->evaluated_pairs()},
                           {"pairs_skipped_fraction", ev + sk > 0.0 ? sk / (ev + sk) : 0.0},
                           {"joint_carry_overs", eng->joint_carry_overs()}};
  }
  j["dt_s"] = sim.dt();
  j["critical_dt_s"] = sim.critical_time_step();
  j["threads"] = max_threads;
  if (governor) {
    j["threads_adaptive"] = {{"probes", governor->probes()},
                             {"steps_at_1_thread", governor->steps_at_one()},
                             {"steps_at_max_threads", governor->steps_at_many()},
                             {"last_measured_speedup", governor->last_speedup()},
                             {"probe_interval_steps", governor->interval()}};
  }
  j["scene"] = scene.source;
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

RunSummary run_scene(const Scene& scene, const RunOptions& opt) {
  namespace fs = std::filesystem;
  Simulation sim(scene);
  // Every parallel region of the run takes its thread count from sim (each
  // has a num_threads clause): nothing process-wide is set, so simulations
  // in one process (calibration) do not see each other's setting.
  sim.set_threads(opt.threads > 0 ? opt.threads : scene.threads);
  const fs::path ckpt = opt.out_dir / "checkpoint.bin";
  if (opt.resume) {
    load_checkpoint(sim, ckpt, RestoreMode::resume);
    truncate_timeseries(opt.out_dir / "timeseries.csv", sim.time());
  } else {
    validate_time_step(scene, sim.critical_time_step());
    start_fresh(sim);
    prepare_output_dir(opt.out_dir, opt.force);
    nlohmann::json run;
    run["scene"] = scene.source.empty() ? std::string() : fs::absolute(scene.source).string();
    run["overrides"] = opt.overrides;
    run["threads"] = sim.threads();
    write_file_atomic(opt.out_dir / "run.json", run.dump(2) + "\n");
  }
  RunObservers observers = make_observers(sim, opt, ckpt);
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
      governor.record(std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count());
      if (governor.threads() != sim.threads()) sim.set_threads(governor.threads());
    }
    for (Observer* o : all) o->after_step(s);
    step_start = std::chrono::steady_clock::now();
    return true;
  };
  const double cpu0 = process_cpu_seconds();
  RunSummary sum = sim.run(hook, opt.stop_flag);
  const double cpu_time = process_cpu_seconds() - cpu0;
  for (Observer* o : all) o->finish(sim, sum);
  write_nodes_csv(sim, opt.out_dir / "nodes.csv");
  const nlohmann::json j = summary_json(sim, sum, cpu_time, adaptive ? &governor : nullptr, max_threads, ckpt);
  write_file_atomic(opt.out_dir / "summary.json", j.dump(2) + "\n");
  return sum;
}

}  // namespace fiberdem
