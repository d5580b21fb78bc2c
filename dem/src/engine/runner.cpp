#include "fiberdem/runner.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/contact_engine.hpp"
#include "engine/thread_governor.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/io/output.hpp"
#include "fiberdem/model/packing.hpp"
#include "fiberdem/io/scene_io.hpp"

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

namespace {

class Progress {
 public:
  explicit Progress(bool on) : on_(on), tty_(isatty(2) != 0) {}
  void update(const Simulation& sim, double duration) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (since < (tty_ ? 0.5 : 5.0)) return;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double frac = duration > 0 ? sim.time() / duration : 0.0;
    const double rate = static_cast<double>(sim.step_count() - steps0_) / std::max(elapsed, 1e-9);
    const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
    std::fprintf(stderr, "%s%5.1f%%  t = %.4g s  %.3g steps/s  ETA %.0f s%s", tty_ ? "\r" : "",
                 100.0 * frac, sim.time(), rate, eta, tty_ ? "   " : "\n");
    last_ = now;
  }
  void done() {
    if (on_ && tty_) std::fprintf(stderr, "\n");
  }
  void mark(const Simulation& sim) { steps0_ = sim.step_count(); }

 private:
  bool on_, tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
  std::int64_t steps0_ = 0;
};

}  // namespace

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

RunSummary run_scene(const Scene& scene, const RunOptions& opt) {
  namespace fs = std::filesystem;
  Simulation sim(scene);
  sim.set_threads(opt.threads > 0 ? opt.threads : scene.threads);
  // Every OpenMP region of the run (including library code such as the
  // neighbor search) uses this many threads; with 1 no worker thread exists
  // that could spin-wait and steal the core on a shared machine.
  omp_set_num_threads(sim.threads());
  const fs::path ckpt = opt.out_dir / "checkpoint.bin";
  if (opt.resume) {
    load_checkpoint(sim, ckpt, RestoreMode::resume);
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

  const bool append = opt.resume;
  if (append) truncate_timeseries(opt.out_dir / "timeseries.csv", sim.time());
  TimeSeriesWriter ts(opt.out_dir / "timeseries.csv", timeseries_columns(sim), append);
  VtkSeries vtk(opt.out_dir, "fibers", append);
  const auto every = [&](double interval) {
    return interval > 0.0 ? std::max<std::int64_t>(1, std::llround(interval / scene.dt)) : 0;
  };
  const std::int64_t ts_every = every(scene.output.interval);
  const std::int64_t vtk_every = scene.output.vtk ? every(scene.output.vtk_interval) : 0;
  const std::int64_t ck_every = every(scene.output.checkpoint_interval);
  if (!append) {
    ts.row(timeseries_values(sim));
    if (scene.output.vtk) vtk.write(sim);
    save_checkpoint(sim, ckpt);  // a good state to return to exists from the start
  }
  // The run ends at the scene duration or, earlier, when the wall programs
  // complete (progress and ETA use the earlier of the two).
  const double run_end =
      sim.contacts() ? std::min(scene.duration, sim.contacts()->motion_end_time()) : scene.duration;
  Progress progress(opt.progress);
  progress.mark(sim);
  // Fiber-fiber contact force samples for PDFs (paper Fig. 13) while the
  // solid fraction lies in the chosen window.
  const std::int64_t fs_every = every(scene.output.force_sample_interval);
  std::unique_ptr<std::ofstream> fs_out;
  const ContactEngine* ce = sim.contacts();
  if (fs_every && ce) {
    fs_out = std::make_unique<std::ofstream>(opt.out_dir / "contact_forces.csv",
                                             append ? std::ios::app : std::ios::trunc);
    if (!append) *fs_out << "time_s,solid_fraction,type,normal_force_N,tangential_force_N,static\n";
  }
  const auto sample_forces = [&](const Simulation& s) {
    // Only the solid fraction is needed, not the whole time-series row.
    const double phi = ce->solid_fraction(s);
    if (!std::isfinite(phi)) return;
    if (phi < scene.output.force_sample_phi_min || phi > scene.output.force_sample_phi_max) return;
    for (const auto& p : ce->pairs())
      if (p.active)
        *fs_out << s.time() << "," << phi << "," << static_cast<int>(p.type) << "," << p.fn << ","
                << p.ft << "," << (p.sticking ? 1 : 0) << "\n";
  };
  // More than one thread: let the governor keep the run on the faster of 1
  // and N threads (thread_governor.hpp; results do not depend on it). It is
  // given the time of the step alone, without this hook's output work.
  const int max_threads = sim.threads();
  const bool adaptive = max_threads > 1 && scene.threads_adaptive && opt.adaptive_threads;
  ThreadGovernor governor(adaptive ? max_threads : 1);
  auto step_start = std::chrono::steady_clock::now();
  if (adaptive) {
    sim.set_threads(governor.threads());
    omp_set_num_threads(governor.threads());
  }
  const auto hook = [&](const Simulation& s) {
    if (adaptive) {
      governor.record(std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count());
      if (governor.threads() != sim.threads()) {
        sim.set_threads(governor.threads());
        omp_set_num_threads(governor.threads());
      }
    }
    if (fs_out && s.step_count() % fs_every == 0) sample_forces(s);
    if (ts_every && s.step_count() % ts_every == 0) ts.row(timeseries_values(s));
    if (vtk_every && s.step_count() % vtk_every == 0) vtk.write(s);
    // Never checkpoint an unhealthy state: the run's own check (every
    // stop.check_interval steps) may not have seen it yet, and a blown-up run
    // must keep its last good checkpoint.
    if (ck_every && s.step_count() % ck_every == 0 && s.health_diagnostic().empty()) {
      ts.flush();
      save_checkpoint(s, ckpt);
    }
    progress.update(s, run_end);
    step_start = std::chrono::steady_clock::now();
    return true;
  };
  // Process CPU time of the stepping (user + system, all threads): the cost
  // figure that survives a shared machine for one-thread runs.
  const auto cpu_now = [] {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  };
  const double cpu0 = cpu_now();
  RunSummary sum = sim.run(hook, opt.stop_flag);
  const double cpu_time = cpu_now() - cpu0;
  progress.done();
  if (!ts_every || sim.step_count() % ts_every != 0) ts.row(timeseries_values(sim));
  ts.flush();
  // A blown-up run keeps its last good checkpoint; otherwise save the end
  // state (also on SIGINT/SIGTERM, so the run can be resumed).
  if (sum.status != RunStatus::failure) {
    save_checkpoint(sim, ckpt);
    if (scene.output.vtk) vtk.write(sim);
  }
  write_nodes_csv(sim, opt.out_dir / "nodes.csv");

  nlohmann::json j;
  j["status"] = to_string(sum.status);
  j["termination"] = sum.termination;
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
  j["dt_s"] = scene.dt;
  j["critical_dt_s"] = sim.critical_time_step();
  j["threads"] = max_threads;
  if (adaptive) {
    j["threads_adaptive"] = {{"probes", governor.probes()},
                             {"steps_at_1_thread", governor.steps_at_one()},
                             {"steps_at_max_threads", governor.steps_at_many()},
                             {"last_measured_speedup", governor.last_speedup()},
                             {"probe_interval_steps", governor.interval()}};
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
  write_file_atomic(opt.out_dir / "summary.json", j.dump(2) + "\n");
  return sum;
}

}  // namespace fiberdem
