#include "observe/observers.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/contact_engine.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/runner.hpp"
#include "output/vtk_snapshots.hpp"

namespace fiberdem {

std::int64_t steps_per_interval(double interval, double dt) {
  return interval > 0.0 ? std::max<std::int64_t>(1, std::llround(interval / dt)) : 0;
}

namespace {
bool due(const Simulation& sim, std::int64_t every) {
  return every && sim.step_count() % every == 0;
}
}  // namespace

TimeSeriesObserver::TimeSeriesObserver(const std::filesystem::path& file, const Simulation& sim,
                                       std::int64_t every, bool append)
    : ts_(file, timeseries_columns(sim), append), every_(every) {}

void TimeSeriesObserver::start(const Simulation& sim, bool fresh) {
  if (fresh) row(sim);
}

void TimeSeriesObserver::after_step(const Simulation& sim) {
  if (due(sim, every_)) row(sim);
}

void TimeSeriesObserver::finish(const Simulation& sim, const RunSummary&) {
  // The end row unless this state has one: a run that ends early (motion
  // done, stop criterion) on an interval step gets no after_step for it.
  if (last_step_ != sim.step_count()) row(sim);
  ts_.flush();
}

void TimeSeriesObserver::row(const Simulation& sim) {
  ts_.row(timeseries_values(sim));
  last_step_ = sim.step_count();
}

ForceSampleObserver::ForceSampleObserver(const std::filesystem::path& file, std::int64_t every,
                                         double phi_min, double phi_max, bool append)
    : out_(file, append ? std::ios::app : std::ios::trunc),
      every_(every),
      phi_min_(phi_min),
      phi_max_(phi_max) {
  if (!append) out_ << "time_s,solid_fraction,type,normal_force_N,tangential_force_N,static\n";
}

void ForceSampleObserver::after_step(const Simulation& sim) {
  if (!due(sim, every_) || !sim.contacts()) return;
  const ContactEngine& ce = *sim.contacts();
  // Only the solid fraction is needed, not the whole time-series row.
  const double phi = ce.solid_fraction(sim);
  if (!std::isfinite(phi)) return;
  if (phi < phi_min_ || phi > phi_max_) return;
  for (const auto& p : ce.pairs())
    if (p.active)
      out_ << sim.time() << "," << phi << "," << static_cast<int>(p.type) << "," << p.fn << ","
           << p.ft << "," << (p.sticking ? 1 : 0) << "\n";
}

VtkObserver::VtkObserver(const std::filesystem::path& dir, const Simulation& sim, std::int64_t every,
                         bool at_ends, bool append)
    : format_(sim.scene().output.vtk_format),
      fibers_(dir, "fibers", append),
      every_(every),
      at_ends_(at_ends) {
  if (sim.contacts() && !sim.contacts()->walls().empty())
    walls_ = std::make_unique<VtkSeries>(dir, "walls", append);
  if (sim.contacts() && sim.scene().output.vtk_contacts)
    contacts_ = std::make_unique<VtkSeries>(dir, "contacts", append);
}

void VtkObserver::write(const Simulation& sim) {
  fibers_.write(sim.time(), vtk::fibers_vtp(sim, format_));
  if (walls_) walls_->write(sim.time(), vtk::walls_vtp(sim, format_));
  if (contacts_) contacts_->write(sim.time(), vtk::contacts_vtp(sim, format_));
  last_step_ = sim.step_count();
}

void VtkObserver::start(const Simulation& sim, bool fresh) {
  if (fresh && at_ends_) write(sim);
}

void VtkObserver::after_step(const Simulation& sim) {
  if (due(sim, every_)) write(sim);
}

void VtkObserver::finish(const Simulation& sim, const RunSummary& summary) {
  // Not twice for one state: the last step may have been a due one (or the
  // run made no step after the first snapshot).
  if (summary.status != RunStatus::failure && at_ends_ && last_step_ != sim.step_count()) write(sim);
}

CheckpointObserver::CheckpointObserver(std::filesystem::path file, std::int64_t every,
                                       TimeSeriesObserver* series)
    : file_(std::move(file)), every_(every), series_(series) {}

void CheckpointObserver::start(const Simulation& sim, bool fresh) {
  if (fresh) save_checkpoint(sim, file_);
}

void CheckpointObserver::after_step(const Simulation& sim) {
  // Never checkpoint an unhealthy state: the run's own check (every
  // stop.check_interval steps) may not have seen it yet, and a blown-up run
  // must keep its last good checkpoint.
  if (due(sim, every_) && sim.health_diagnostic().empty()) {
    if (series_) series_->flush();
    save_checkpoint(sim, file_);
  }
}

void CheckpointObserver::finish(const Simulation& sim, const RunSummary& summary) {
  // Also on SIGINT/SIGTERM, so the run can be resumed.
  if (summary.status != RunStatus::failure) save_checkpoint(sim, file_);
}

ProgressObserver::ProgressObserver(bool on, double end_time)
    : on_(on), tty_(isatty(2) != 0), end_time_(end_time) {}

void ProgressObserver::start(const Simulation& sim, bool) { steps0_ = sim.step_count(); }

void ProgressObserver::after_step(const Simulation& sim) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.5 : 5.0)) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double frac = end_time_ > 0 ? sim.time() / end_time_ : 0.0;
  const double rate = static_cast<double>(sim.step_count() - steps0_) / std::max(elapsed, 1e-9);
  const double eta = frac > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
  std::fprintf(stderr, "%s%5.1f%%  t = %.4g s  %.3g steps/s  ETA %.0f s%s", tty_ ? "\r" : "",
               100.0 * frac, sim.time(), rate, eta, tty_ ? "   " : "\n");
  last_ = now;
}

void ProgressObserver::finish(const Simulation&, const RunSummary&) {
  if (on_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace fiberdem
