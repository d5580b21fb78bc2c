#include "fiberdem/io/output.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>

#include "fiberdem/io/scene_io.hpp"

namespace fiberdem {

namespace fs = std::filesystem;

void write_file_atomic(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) throw std::runtime_error("write failed: " + tmp.string());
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

TimeSeriesWriter::TimeSeriesWriter(const fs::path& file, std::vector<std::string> columns,
                                   bool append)
    : out_(file, append ? std::ios::app : std::ios::trunc), ncol_(columns.size()) {
  if (!out_) throw std::runtime_error("cannot write " + file.string());
  if (!append) {
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
    out_ << "\n";
  }
  out_ << std::setprecision(10);
}

void truncate_timeseries(const fs::path& file, double t) {
  std::ifstream in(file);
  if (!in) return;
  std::string line, out;
  bool header = true;
  while (std::getline(in, line)) {
    if (header || line.empty()) {
      out += line + "\n";
      header = false;
      continue;
    }
    const double ti = std::strtod(line.c_str(), nullptr);
    if (ti <= t * (1.0 + 1e-12) + 1e-15) out += line + "\n";
  }
  write_file_atomic(file, out);
}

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

VtkSeries::VtkSeries(fs::path dir, std::string stem, bool resume)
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

std::string to_string(RunStatus s) {
  switch (s) {
    case RunStatus::success: return "SUCCESS";
    case RunStatus::failure: return "FAILURE";
    case RunStatus::interrupted: return "INTERRUPTED";
  }
  return "UNKNOWN";
}

}  // namespace fiberdem
