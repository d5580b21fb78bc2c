#pragma once
// Run output: time-series CSV, nodes.csv, VTK PolyData snapshots (+ .pvd
// index), summary.json. Files are written to a temporary name and renamed,
// so a reader never sees half a file.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fiberdem/simulation.hpp"

namespace fiberdem {

// Write `content` to `path` atomically (temporary file in the same folder, rename).
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

// Prepare an output directory: refuse an existing non-empty one unless force.
// Throws InputError when refused.
void prepare_output_dir(const std::filesystem::path& dir, bool force);

class TimeSeriesWriter {
 public:
  // append: continue an existing file, e.g. after --resume (the header is
  // written only when the file is empty or absent).
  TimeSeriesWriter(const std::filesystem::path& file, std::vector<std::string> columns,
                   bool append = false);
  void row(const std::vector<double>& values);
  void flush() { out_.flush(); }
  // Flush, then the bytes written so far; throws std::runtime_error when a
  // write failed (full disk), so no checkpoint claims rows that are lost.
  std::uint64_t mark();

 private:
  std::filesystem::path file_;
  std::ofstream out_;
  std::size_t ncol_;
};

// Flush `out`, then its size in bytes; throws std::runtime_error naming
// `file` when a write to it failed (a full disk, a file size limit).
std::uint64_t flushed_size(std::ofstream& out, const std::filesystem::path& file);

// nodes.csv: fiber,node,x,y,z (17 significant digits: round-trip exact)
void write_nodes_csv(const Simulation& sim, const std::filesystem::path& file);

// A series of VTK PolyData snapshots STEM_NNNNNN.vtp indexed by STEM.pvd
// (the snapshots themselves: output/vtk_snapshots.hpp).
class VtkSeries {
 public:
  // resume: continue after the first `keep` snapshots of the folder's .pvd
  // (the checkpoint's count; later ones are deleted), numbering on from there.
  VtkSeries(std::filesystem::path dir, std::string stem, bool resume = false,
            std::size_t keep = static_cast<std::size_t>(-1));
  // Write the next snapshot (the .vtp file's content) for time t and add it
  // to the index.
  void write(double t, const std::string& vtp);
  void finish();  // rewrite the .pvd index
  std::size_t count() const { return entries_.size(); }
 private:
  std::filesystem::path dir_;
  std::string stem_;
  std::vector<std::pair<double, std::string>> entries_;
};

// to_string(RunStatus) is declared with RunStatus in fiberdem/simulation.hpp.

}  // namespace fiberdem
