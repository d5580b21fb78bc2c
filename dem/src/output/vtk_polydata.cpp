#include "output/vtk_polydata.hpp"

#include <bit>
#include <cassert>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace fiberdem::vtk {

std::size_t DataArray::tuples() const {
  const std::size_t n = type == Type::float64 ? real.size() : integer.size();
  return n / static_cast<std::size_t>(components);
}

void PolyData::add_cell(const std::vector<std::int64_t>& ids) {
  connectivity_.insert(connectivity_.end(), ids.begin(), ids.end());
  offsets_.push_back(static_cast<std::int64_t>(connectivity_.size()));
}

DataArray& PolyData::point_data(std::string name, DataArray::Type type, int components) {
  point_data_.push_back(DataArray{std::move(name), type, components, {}, {}});
  return point_data_.back();
}

DataArray& PolyData::cell_data(std::string name, DataArray::Type type, int components) {
  cell_data_.push_back(DataArray{std::move(name), type, components, {}, {}});
  return cell_data_.back();
}

namespace {

const char* type_name(DataArray::Type t) {
  switch (t) {
    case DataArray::Type::float64:
      return "Float64";
    case DataArray::Type::int32:
      return "Int32";
    case DataArray::Type::int64:
      return "Int64";
  }
  return "Float64";
}

// Writes the DataArray elements; in binary mode collects the raw blocks.
class Renderer {
 public:
  explicit Renderer(VtkFormat f) : binary_(f == VtkFormat::binary) { os_ << std::setprecision(9); }

  void array(const DataArray& a, std::size_t expected_tuples) {
    if (a.tuples() != expected_tuples ||
        (a.type == DataArray::Type::float64 ? a.real.size() : a.integer.size()) !=
            expected_tuples * static_cast<std::size_t>(a.components))
      throw std::logic_error("vtk: array " + a.name + " has the wrong length");
    os_ << "<DataArray type=\"" << type_name(a.type) << "\" Name=\"" << a.name << "\"";
    if (a.components != 1) os_ << " NumberOfComponents=\"" << a.components << "\"";
    if (binary_) {
      os_ << " format=\"appended\" offset=\"" << blob_.size() << "\"/>\n";
      if (a.type == DataArray::Type::float64) {
        block(a.real.data(), a.real.size() * sizeof(double));
      } else if (a.type == DataArray::Type::int64) {
        block(a.integer.data(), a.integer.size() * sizeof(std::int64_t));
      } else {
        std::vector<std::int32_t> v(a.integer.begin(), a.integer.end());
        block(v.data(), v.size() * sizeof(std::int32_t));
      }
      return;
    }
    os_ << " format=\"ascii\">\n";
    const std::size_t n = a.type == DataArray::Type::float64 ? a.real.size() : a.integer.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (a.type == DataArray::Type::float64)
        os_ << a.real[i];
      else
        os_ << a.integer[i];
      os_ << ((i + 1) % static_cast<std::size_t>(a.components) == 0 ? "\n" : " ");
    }
    os_ << "</DataArray>\n";
  }
  std::ostringstream& xml() { return os_; }
  std::string finish() {
    os_ << "</Piece>\n</PolyData>\n";
    if (binary_) {
      os_ << "<AppendedData encoding=\"raw\">\n_";
      os_.write(blob_.data(), static_cast<std::streamsize>(blob_.size()));
      os_ << "\n</AppendedData>\n";
    }
    os_ << "</VTKFile>\n";
    return os_.str();
  }

 private:
  void block(const void* data, std::size_t bytes) {
    const std::uint64_t n = bytes;  // header_type="UInt64"
    const std::size_t at = blob_.size();
    blob_.resize(at + sizeof n + bytes);
    std::memcpy(blob_.data() + at, &n, sizeof n);
    if (bytes) std::memcpy(blob_.data() + at + sizeof n, data, bytes);
  }
  bool binary_;
  std::ostringstream os_;
  std::string blob_;
};

}  // namespace

std::string PolyData::render(VtkFormat format) const {
  Renderer r(format);
  auto& os = r.xml();
  // Raw blocks are written in the machine's byte order, and say so.
  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"" << order
     << "\" header_type=\"UInt64\">\n<PolyData>\n";
  const char* tag = kind_ == CellKind::verts   ? "Verts"
                    : kind_ == CellKind::lines ? "Lines"
                                               : "Polys";
  os << "<Piece NumberOfPoints=\"" << points_.size() << "\" NumberOfVerts=\""
     << (kind_ == CellKind::verts ? cells() : 0) << "\" NumberOfLines=\""
     << (kind_ == CellKind::lines ? cells() : 0) << "\" NumberOfStrips=\"0\" NumberOfPolys=\""
     << (kind_ == CellKind::polys ? cells() : 0) << "\">\n";
  os << "<PointData>\n";
  for (const auto& a : point_data_) r.array(a, points_.size());
  os << "</PointData>\n<CellData>\n";
  for (const auto& a : cell_data_) r.array(a, cells());
  os << "</CellData>\n<Points>\n";
  DataArray pts{"Points", DataArray::Type::float64, 3, {}, {}};
  pts.real.reserve(3 * points_.size());
  for (const auto& x : points_) push3(pts, x);
  r.array(pts, points_.size());
  os << "</Points>\n<" << tag << ">\n";
  DataArray conn{"connectivity", DataArray::Type::int64, 1, {}, connectivity_};
  DataArray offs{"offsets", DataArray::Type::int64, 1, {}, offsets_};
  r.array(conn, connectivity_.size());
  r.array(offs, offsets_.size());
  os << "</" << tag << ">\n";
  return r.finish();
}

}  // namespace fiberdem::vtk
