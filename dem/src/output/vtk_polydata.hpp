#pragma once
// A VTK XML PolyData (.vtp) file built in memory: points, one kind of cells
// (vertices, lines or polygons), point and cell data arrays; rendered as
// inline ASCII or as raw appended binary (VTK XML 1.0: each array's bytes
// after the "_" of <AppendedData encoding="raw">, preceded by a UInt64 byte
// count; an array's `offset` counts from the first byte after the "_").
// Internal to the run output (output.hpp's VtkSeries writes the result).
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "fiberdem/model/scene.hpp"

namespace fiberdem::vtk {

struct DataArray {
  enum class Type { float64, int32, int64 };
  std::string name;
  Type type = Type::float64;
  int components = 1;
  std::vector<double> real;           // float64
  std::vector<std::int64_t> integer;  // int32 / int64
  std::size_t tuples() const;
};

class PolyData {
 public:
  enum class CellKind { verts, lines, polys };
  explicit PolyData(CellKind kind) : kind_(kind) {}

  std::size_t add_point(const Eigen::Vector3d& x) {
    points_.push_back(x);
    return points_.size() - 1;
  }
  // A cell through the given point ids (a vertex, polyline or polygon).
  void add_cell(const std::vector<std::int64_t>& ids);
  std::size_t points() const { return points_.size(); }
  std::size_t cells() const { return offsets_.size(); }

  // Arrays with one tuple per point / per cell (checked when rendered).
  DataArray& point_data(std::string name, DataArray::Type type, int components = 1);
  DataArray& cell_data(std::string name, DataArray::Type type, int components = 1);

  std::string render(VtkFormat format) const;

 private:
  CellKind kind_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<std::int64_t> connectivity_, offsets_;
  std::deque<DataArray> point_data_, cell_data_;  // deque: the references handed out stay valid
};

// Append a 3-vector to a 3-component float64 array.
inline void push3(DataArray& a, const Eigen::Vector3d& v) {
  a.real.insert(a.real.end(), {v.x(), v.y(), v.z()});
}

}  // namespace fiberdem::vtk
