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

void VtkSeries::write(const Simulation& sim) {
  const auto& nd = sim.nodes();
  const std::size_t np = nd.size();
  const std::size_t nf = sim.fibers().size();
  std::ostringstream os;
  os << std::setprecision(9);
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
     << "<PolyData><Piece NumberOfPoints=\"" << np << "\" NumberOfLines=\"" << nf << "\">\n"
     << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < np; ++i) os << nd.x[i].x() << " " << nd.x[i].y() << " " << nd.x[i].z() << "\n";
  os << "</DataArray></Points>\n<PointData Scalars=\"radius\">\n"
     << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < np; ++i) os << sim.fibers()[nd.fiber[i]].radius << "\n";
  os << "</DataArray>\n<DataArray type=\"Float64\" Name=\"force_N\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < np; ++i) os << nd.f[i].norm() << "\n";
  os << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < np; ++i) os << nd.v[i].x() << " " << nd.v[i].y() << " " << nd.v[i].z() << "\n";
  os << "</DataArray></PointData>\n<CellData Scalars=\"fiber\">\n"
     << "<DataArray type=\"Int32\" Name=\"fiber\" format=\"ascii\">\n";
  for (std::size_t f = 0; f < nf; ++f) os << f << "\n";
  os << "</DataArray></CellData>\n<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& r : sim.fibers()) {
    for (std::uint32_t k = 0; k < r.nodes; ++k) os << r.first_node + k << " ";
    os << "\n";
  }
  os << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::size_t off = 0;
  for (const auto& r : sim.fibers()) {
    off += r.nodes;
    os << off << "\n";
  }
  os << "</DataArray>\n</Lines>\n</Piece></PolyData></VTKFile>\n";
  char name[64];
  std::snprintf(name, sizeof name, "_%06zu.vtp", entries_.size());
  const std::string file = stem_ + name;
  write_file_atomic(dir_ / file, os.str());
  entries_.emplace_back(sim.time(), file);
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
