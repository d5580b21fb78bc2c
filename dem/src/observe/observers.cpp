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
  if (fresh)
    row(sim);
  else if (due(sim, every_))
    last_step_ = sim.step_count();  // the checkpoint's row is in the kept file
}

void TimeSeriesObserver::after_step(const Simulation& sim) {
  if (due(sim, every_)) row(sim);
}

void TimeSeriesObserver::finish(const Simulation& sim, const RunSummary&) {
  // The end row unless this state has one: a run that ends early (motion
  // done, stop criterion) on an interval step gets no after_step for it.
  if (last_step_ != sim.step_count()) row(sim);
  ts_.mark();  // throws when a write failed
}

void TimeSeriesObserver::row(const Simulation& sim) {
  ts_.row(timeseries_values(sim));
  last_step_ = sim.step_count();
}

ForceSampleObserver::ForceSampleObserver(const std::filesystem::path& file, std::int64_t every,
                                         double phi_min, double phi_max, bool append)
    : file_(file), every_(every), phi_min_(phi_min), phi_max_(phi_max) {
  std::error_code ec;
  const bool empty =
      !std::filesystem::exists(file, ec) || std::filesystem::file_size(file, ec) == 0;
  // Appending at the end (not ios::app: tellp is then the file size).
  out_.open(file, append && !empty ? std::ios::in | std::ios::out | std::ios::ate
                                   : std::ios::out | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  if (!append || empty)
    out_ << "time_s,solid_fraction,type,normal_force_N,tangential_force_N,static\n";
}

void ForceSampleObserver::finish(const Simulation&, const RunSummary&) {
  flushed_size(out_, file_);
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

namespace {
// Snapshots of STEM.pvd a resume keeps: the checkpoint's record, none for a
// series the checkpoint did not record (switched on by the resume), all
// without a resume.
std::size_t keep_of(const std::optional<OutputMarks>& marks, const std::string& pvd) {
  if (!marks) return static_cast<std::size_t>(-1);
  const auto it = marks->sizes.find(pvd);
  return it != marks->sizes.end() ? static_cast<std::size_t>(it->second) : 0;
}
}  // namespace

VtkObserver::VtkObserver(const std::filesystem::path& dir, const Simulation& sim,
                         std::int64_t every, bool at_ends, bool append,
                         const std::optional<OutputMarks>& marks)
    : format_(sim.scene().output.vtk_format),
      fibers_(dir, "fibers", append, keep_of(marks, "fibers.pvd")),
      every_(every),
      at_ends_(at_ends) {
  if (sim.contacts() && !sim.contacts()->walls().empty())
    walls_ = std::make_unique<VtkSeries>(dir, "walls", append, keep_of(marks, "walls.pvd"));
  if (sim.contacts() && sim.scene().output.vtk_contacts)
    contacts_ =
        std::make_unique<VtkSeries>(dir, "contacts", append, keep_of(marks, "contacts.pvd"));
}

MarkedOutput::Marks VtkObserver::mark() {
  Marks m = {{"fibers.pvd", fibers_.count()}};
  if (walls_) m.emplace_back("walls.pvd", walls_->count());
  if (contacts_) m.emplace_back("contacts.pvd", contacts_->count());
  return m;
}

void VtkObserver::write(const Simulation& sim) {
  fibers_.write(sim.time(), vtk::fibers_vtp(sim, format_));
  if (walls_) walls_->write(sim.time(), vtk::walls_vtp(sim, format_));
  if (contacts_) contacts_->write(sim.time(), vtk::contacts_vtp(sim, format_));
  last_step_ = sim.step_count();
}

void VtkObserver::start(const Simulation& sim, bool fresh) {
  stepped_ = fresh;
  if (fresh && at_ends_) write(sim);
}

void VtkObserver::after_step(const Simulation& sim) {
  stepped_ = true;
  if (due(sim, every_)) write(sim);
}

void VtkObserver::finish(const Simulation& sim, const RunSummary& summary) {
  // Not twice for one state: the last step may have been a due one (or the
  // run made no step after the first snapshot). A resume interrupted before
  // its first step writes none: the stages hold no loads yet (contact
  // records need a step) and the snapshot would lie past the checkpoint's
  // record anyway.
  if (summary.status != RunStatus::failure && at_ends_ && stepped_ &&
      last_step_ != sim.step_count())
    write(sim);
}

CheckpointObserver::CheckpointObserver(std::filesystem::path dir, std::int64_t every,
                                       std::vector<MarkedOutput*> outputs,
                                       std::optional<OutputMarks> last,
                                       std::optional<NeighborRecord> last_neighbor)
    : dir_(std::move(dir)),
      every_(every),
      outputs_(std::move(outputs)),
      last_(std::move(last)),
      last_neighbor_(std::move(last_neighbor)) {}

void CheckpointObserver::save(const Simulation& sim, const std::string& finished) {
  OutputMarks m;
  m.step = sim.step_count();
  m.time = sim.time();
  m.finished = finished;
  // An output not written now (its interval set to 0 on a resume) keeps
  // its recorded size.
  if (last_) m.sizes = last_->sizes;
  for (MarkedOutput* o : outputs_)
    for (auto& [name, size] : o->mark()) m.sizes[name] = size;
  // The records first: a crash in between leaves the previous checkpoint
  // with its records (each file keeps the last two).
  if (const ContactEngine* ce = sim.contacts(); ce && ce->neighbor_builds() > 0) {
    NeighborRecord n;
    n.step = m.step;
    n.builds = ce->neighbor_builds();
    const auto ref = ce->neighbor_reference();
    n.reference.assign(ref.begin(), ref.end());
    write_neighbor_records(dir_, last_neighbor_, n);
    last_neighbor_ = std::move(n);
  }
  write_output_marks(dir_, last_, m);
  save_checkpoint(sim, dir_ / "checkpoint.bin");
  last_ = std::move(m);
}

void CheckpointObserver::start(const Simulation& sim, bool fresh) {
  if (fresh) save(sim, "");
}

void CheckpointObserver::after_step(const Simulation& sim) {
  // Never checkpoint an unhealthy state: the run's own check (every
  // stop.check_interval steps) may not have seen it yet, and a blown-up run
  // must keep its last good checkpoint.
  if (due(sim, every_) && sim.health_diagnostic().empty()) save(sim, "");
}

void CheckpointObserver::finish(const Simulation& sim, const RunSummary& summary) {
  // Also on SIGINT/SIGTERM, so the run can be resumed; a run that ended is
  // marked finished (a resume refuses it).
  if (summary.status == RunStatus::interrupted)
    save(sim, "");
  else if (summary.status == RunStatus::success)
    save(sim, to_string(summary.status));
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
