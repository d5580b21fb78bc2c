#pragma once
// The observers of `fiberdem run` (observer.hpp), in the order run_scene
// calls them each step: force samples, time series, VTK, checkpoint,
// progress. Intervals are in steps (0: never).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fiberdem/io/output.hpp"
#include "fiberdem/observer.hpp"
#include "io/run_folder.hpp"

namespace fiberdem {

// Steps per output interval (s) at time step dt: 0 (never) for interval <= 0.
std::int64_t steps_per_interval(double interval, double dt);

// A growing output that each checkpoint records and a resume cuts back to
// that record (io/run_folder.hpp), so a resumed run's files equal an
// uninterrupted run's.
class MarkedOutput {
 public:
  virtual ~MarkedOutput() = default;
  // Flush, then each file's name in checkpoint_outputs.json and its size
  // (bytes of a CSV, snapshots of a VTK series: fibers.pvd, walls.pvd,
  // contacts.pvd). Throws std::runtime_error when a write failed (full
  // disk), before any checkpoint claims it.
  using Marks = std::vector<std::pair<std::string, std::uint64_t>>;
  virtual Marks mark() = 0;
};

// timeseries.csv: a row at the start of a fresh run, every `every` steps
// and at the end (once).
class TimeSeriesObserver final : public Observer, public MarkedOutput {
 public:
  TimeSeriesObserver(const std::filesystem::path& file, const Simulation& sim, std::int64_t every,
                     bool append);
  void start(const Simulation& sim, bool fresh) override;
  void after_step(const Simulation& sim) override;
  void finish(const Simulation& sim, const RunSummary& summary) override;
  Marks mark() override { return {{"timeseries.csv", ts_.mark()}}; }

 private:
  void row(const Simulation& sim);
  TimeSeriesWriter ts_;
  std::int64_t every_;
  std::int64_t last_step_ = -1;  // step count of the last row (-1: none by this process)
};

// contact_forces.csv: every active fiber-fiber contact's forces (paper
// Fig. 13 PDFs) every `every` steps while the solid fraction lies in
// [phi_min, phi_max].
class ForceSampleObserver final : public Observer, public MarkedOutput {
 public:
  ForceSampleObserver(const std::filesystem::path& file, std::int64_t every, double phi_min,
                      double phi_max, bool append);
  void after_step(const Simulation& sim) override;
  void finish(const Simulation& sim, const RunSummary& summary) override;
  Marks mark() override { return {{"contact_forces.csv", flushed_size(out_, file_)}}; }

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  std::int64_t every_;
  double phi_min_, phi_max_;
};

// fibers_*.vtp + fibers.pvd, and with walls walls_*.vtp + walls.pvd, with
// output.vtk_contacts contacts_*.vtp + contacts.pvd (vtk_snapshots.hpp):
// at the start of a fresh run, every `every` steps, and at the end of a run
// that did not fail (when `at_ends`) unless the last step already wrote one.
// append: a resume keeping, per series, the snapshots `marks` records at
// the checkpoint (later ones are deleted; a series without a record starts
// afresh).
class VtkObserver final : public Observer, public MarkedOutput {
 public:
  VtkObserver(const std::filesystem::path& dir, const Simulation& sim, std::int64_t every,
              bool at_ends, bool append, const std::optional<OutputMarks>& marks);
  Marks mark() override;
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
  bool stepped_ = false;         // this process made a step (a resume's records need one)
};

// checkpoint.bin: at the start of a fresh run (a good state to return to
// exists from the start), every `every` steps of a healthy state, and at the
// end unless the run failed (a blown-up run keeps its last good one). Each
// output is flushed and its size recorded first (checkpoint_outputs.json),
// so a resume cuts every output back to exactly this checkpoint; a failed
// write throws before the checkpoint is replaced. At the end of an
// interrupted run, call finish() before the other observers' finish (their
// end-of-run rows and snapshot are then not part of the record).
class CheckpointObserver final : public Observer {
 public:
  CheckpointObserver(std::filesystem::path dir, std::int64_t every,
                     std::vector<MarkedOutput*> outputs, std::optional<OutputMarks> last,
                     std::optional<NeighborRecord> last_neighbor);
  void start(const Simulation& sim, bool fresh) override;
  void after_step(const Simulation& sim) override;
  void finish(const Simulation& sim, const RunSummary& summary) override;

 private:
  void save(const Simulation& sim, const std::string& finished);
  std::filesystem::path dir_;
  std::int64_t every_;
  std::vector<MarkedOutput*> outputs_;
  std::optional<OutputMarks> last_;
  std::optional<NeighborRecord> last_neighbor_;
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
