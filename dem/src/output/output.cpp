#include "fiberdem/io/output.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>

#include "fiberdem/model/scene.hpp"  // InputError

namespace fiberdem {

namespace fs = std::filesystem;

void write_file_atomic(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) {
      // A full disk: leave the previous file (e.g. the last good
      // checkpoint) and no partial temporary behind.
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("write failed: " + tmp.string() +
                               " (disk full or file size limit?)");
    }
  }
  fs::rename(tmp, path);
}

void prepare_output_dir(const fs::path& dir, bool force) {
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir)) throw InputError(dir.string() + ": exists and is not a directory");
    if (!fs::is_empty(dir) && !force)
      throw InputError(dir.string() + ": output directory exists; use --force to overwrite");
  }
  fs::create_directories(dir);
}

std::uint64_t flushed_size(std::ofstream& out, const fs::path& file) {
  out.flush();
  if (!out)
    throw std::runtime_error("write failed: " + file.string() + " (disk full or file size limit?)");
  const auto pos = out.tellp();
  if (pos < 0)
    throw std::runtime_error("write failed: " + file.string() + " (cannot tell its size)");
  return static_cast<std::uint64_t>(pos);
}

TimeSeriesWriter::TimeSeriesWriter(const fs::path& file, std::vector<std::string> columns,
                                   bool append)
    : file_(file), ncol_(columns.size()) {
  std::error_code ec;
  const bool empty = !fs::exists(file, ec) || fs::file_size(file, ec) == 0;
  // Opened for appending at the end (not ios::app: tellp is then the size).
  out_.open(file, append && !empty ? std::ios::in | std::ios::out | std::ios::ate
                                   : std::ios::out | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  if (!append || empty) {
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
    out_ << "\n";
  }
  out_ << std::setprecision(10);
}

std::uint64_t TimeSeriesWriter::mark() { return flushed_size(out_, file_); }

void TimeSeriesWriter::row(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size() && i < ncol_; ++i) out_ << (i ? "," : "") << values[i];
  out_ << "\n";
}

void write_nodes_csv(const Simulation& sim, const fs::path& file) {
  std::ostringstream os;
  os << std::setprecision(17) << "fiber,node,x,y,z\n";
  const auto& nd = sim.nodes();
  for (std::size_t f = 0; f < sim.fibers().size(); ++f) {
    const auto& r = sim.fibers()[f];
    for (std::uint32_t k = 0; k < r.nodes; ++k) {
      const auto& x = nd.x[r.first_node + k];
      os << f << "," << k << "," << x.x() << "," << x.y() << "," << x.z() << "\n";
    }
  }
  write_file_atomic(file, os.str());
}

VtkSeries::VtkSeries(fs::path dir, std::string stem, bool resume, std::size_t keep)
    : dir_(std::move(dir)), stem_(std::move(stem)) {
  if (!resume) return;
  // Re-read the index so the .pvd keeps the snapshots written before.
  std::ifstream in(dir_ / (stem_ + ".pvd"));
  std::string line;
  while (std::getline(in, line)) {
    const auto a = line.find("timestep=\""), b = line.find("file=\"");
    if (a == std::string::npos || b == std::string::npos) continue;
    const double t = std::strtod(line.c_str() + a + 10, nullptr);
    const auto e = line.find('"', b + 6);
    entries_.emplace_back(t, line.substr(b + 6, e - b - 6));
  }
  if (keep >= entries_.size()) return;
  // Snapshots written after the checkpoint: a resumed run writes them again.
  for (std::size_t i = keep; i < entries_.size(); ++i) {
    std::error_code ec;
    fs::remove(dir_ / entries_[i].second, ec);
  }
  entries_.resize(keep);
  finish();
}

void VtkSeries::write(double t, const std::string& vtp) {
  char name[64];
  std::snprintf(name, sizeof name, "_%06zu.vtp", entries_.size());
  const std::string file = stem_ + name;
  write_file_atomic(dir_ / file, vtp);
  entries_.emplace_back(t, file);
  finish();
}

void VtkSeries::finish() {
  std::ostringstream os;
  os << std::setprecision(12)
     << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [t, f] : entries_)
    os << "  <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
  os << "</Collection>\n</VTKFile>\n";
  write_file_atomic(dir_ / (stem_ + ".pvd"), os.str());
}

}  // namespace fiberdem
