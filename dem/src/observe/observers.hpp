#pragma once
// The observers of `fiberdem run` (observer.hpp), in the order run_scene
// calls them each step: force samples, time series, VTK, checkpoint,
// progress. Intervals are in steps (0: never).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>

#include "fiberdem/io/output.hpp"
#include "fiberdem/observer.hpp"

namespace fiberdem {

// Steps per output interval (s) at time step dt: 0 (never) for interval <= 0.
std::int64_t steps_per_interval(double interval, double dt);

// timeseries.csv: a row at the start of a fresh run, every `every` steps
// and at the end (once).
class TimeSeriesObserver final : public Observer {
 public:
  TimeSeriesObserver(const std::filesystem::path& file, const Simulation& sim, std::int64_t every,
                     bool append);
  void start(const Simulation& sim, bool fresh) override;
  void after_step(const Simulation& sim) override;
  void finish(const Simulation& sim, const RunSummary& summary) override;
  void flush() { ts_.flush(); }

 private:
  void row(const Simulation& sim);
  TimeSeriesWriter ts_;
  std::int64_t every_;
  std::int64_t last_step_ = -1;  // step count of the last row (-1: none by this process)
};

// contact_forces.csv: every active fiber-fiber contact's forces (paper
// Fig. 13 PDFs) every `every` steps while the solid fraction lies in
// [phi_min, phi_max].
class ForceSampleObserver final : public Observer {
 public:
  ForceSampleObserver(const std::filesystem::path& file, std::int64_t every, double phi_min,
                      double phi_max, bool append);
  void after_step(const Simulation& sim) override;

 private:
  std::ofstream out_;
  std::int64_t every_;
  double phi_min_, phi_max_;
};

// fibers_*.vtp + fibers.pvd, and with walls walls_*.vtp + walls.pvd, with
// output.vtk_contacts contacts_*.vtp + contacts.pvd (vtk_snapshots.hpp):
// at the start of a fresh run, every `every` steps, and at the end of a run
// that did not fail (when `at_ends`) unless the last step already wrote one.
class VtkObserver final : public Observer {
 public:
  VtkObserver(const std::filesystem::path& dir, const Simulation& sim, std::int64_t every,
              bool at_ends, bool append);
  void start(const Simulation& sim, bool fresh) override;
  void after_step(const Simulation& sim) override;
  void finish(const Simulation& sim, const RunSummary& summary) override;

 private:
  void write(const Simulation& sim);
  VtkFormat format_;
  VtkSeries fibers_;
  std::unique_ptr<VtkSeries> walls_, contacts_;
  std::int64_t every_;
  bool at_ends_;
  std::int64_t last_step_ = -1;  // step count of the last snapshot (-1: none by this process)
};

// checkpoint.bin: at the start of a fresh run (a good state to return to
// exists from the start), every `every` steps of a healthy state, and at the
// end unless the run failed (a blown-up run keeps its last good one). The
// time series is flushed first, so a resume finds every row it truncates to.
class CheckpointObserver final : public Observer {
 public:
  CheckpointObserver(std::filesystem::path file, std::int64_t every, TimeSeriesObserver* series);
  void start(const Simulation& sim, bool fresh) override;
  void after_step(const Simulation& sim) override;
  void finish(const Simulation& sim, const RunSummary& summary) override;

 private:
  std::filesystem::path file_;
  std::int64_t every_;
  TimeSeriesObserver* series_;
};

// The progress line on stderr (every 0.5 s on a terminal, 5 s otherwise).
class ProgressObserver final : public Observer {
 public:
  ProgressObserver(bool on, double end_time);
  void start(const Simulation& sim, bool fresh) override;
  void after_step(const Simulation& sim) override;
  void finish(const Simulation& sim, const RunSummary& summary) override;

 private:
  bool on_, tty_;
  double end_time_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
  std::int64_t steps0_ = 0;
};

}  // namespace fiberdem
