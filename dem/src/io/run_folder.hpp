#pragma once
// The output folder of `fiberdem run` as a unit that a resume can trust
// (docs/reliability.md, "Resume"):
//   - FolderLock: one writer per folder (flock on DIR/.fiberdem.lock);
//   - OutputMarks: what each growing output held when a checkpoint was
//     written (bytes of a CSV, snapshots of a VTK series), kept for the last
//     two checkpoints in DIR/checkpoint_outputs.json, so a resume cuts every
//     output back to its checkpoint exactly;
//   - the run log (DIR/run.log).
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "fiberdem/io/run_record.hpp"

namespace fiberdem {

class FolderLock {
 public:
  // Throws InputError naming the folder (and the holder's pid) when another
  // process holds the lock; std::filesystem_error-like text for an
  // unwritable folder (also InputError).
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

struct OutputMarks {
  std::int64_t step = 0;  // the checkpoint's step count (identifies it)
  double time = 0.0;
  std::map<std::string, std::uint64_t>
      sizes;             // "timeseries.csv" -> bytes, "fibers.pvd" -> snapshots
  std::string finished;  // run status when the run had ended ("" while running)
};

// DIR/checkpoint_outputs.json: `previous` (if any) and `current`. Written
// before checkpoint.bin, so whichever checkpoint survives a crash between
// the two finds its record.
void write_output_marks(const std::filesystem::path& dir,
                        const std::optional<OutputMarks>& previous, const OutputMarks& current);
// The record of the checkpoint at `step`, or nullopt (no file, no record).
// Throws InputError for an unreadable file.
std::optional<OutputMarks> find_output_marks(const std::filesystem::path& dir, std::int64_t step);

// The Verlet list's last build before a checkpoint (positions and build
// count; ContactEngine::restore_neighbor), in DIR/checkpoint_neighbor.bin for
// the last two checkpoints, written before checkpoint.bin like the marks.
struct NeighborRecord {
  std::int64_t step = 0;
  std::uint64_t builds = 0;
  std::vector<Eigen::Vector3d> reference;
};
void write_neighbor_records(const std::filesystem::path& dir,
                            const std::optional<NeighborRecord>& previous,
                            const NeighborRecord& current);
// nullopt when absent, corrupt (checksum) or without this step: the resume
// then rebuilds the list at the checkpoint's positions (same results; the
// two bookkeeping columns differ).
std::optional<NeighborRecord> find_neighbor_record(const std::filesystem::path& dir,
                                                   std::int64_t step);

// Cut DIR/<name> (a CSV of marks.sizes) back to its recorded size. Throws
// InputError when the file is shorter than recorded (lost or edited data).
void truncate_csv_output(const std::filesystem::path& dir, const std::string& name,
                         std::uint64_t bytes);

// Append lines to DIR/run.log (best effort: a full disk must not hide the
// run's real error).
void append_run_log(const std::filesystem::path& dir, const std::vector<std::string>& lines);

// 64-bit FNV-1a of `bytes` (the checkpoint checksum); as 16 hex digits it
// is content_hash (fiberdem/io/run_record.hpp, with utc_now).
std::uint64_t fnv1a(std::string_view bytes);

}  // namespace fiberdem
