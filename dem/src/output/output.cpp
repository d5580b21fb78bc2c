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

}  // namespace fiberdem
