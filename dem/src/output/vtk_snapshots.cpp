#include "output/vtk_snapshots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/contact_engine.hpp"
#include "fiberdem/contact_records.hpp"
#include "output/vtk_polydata.hpp"

namespace fiberdem::vtk {

using Type = DataArray::Type;

std::string fibers_vtp(const Simulation& sim, VtkFormat format) {
  const auto& nd = sim.nodes();
  PolyData pd(PolyData::CellKind::lines);
  DataArray& radius = pd.point_data("radius", Type::float64);
  DataArray& force = pd.point_data("force_N", Type::float64);
  DataArray& vel = pd.point_data("velocity", Type::float64, 3);
  for (std::size_t i = 0; i < nd.size(); ++i) {
    pd.add_point(nd.x[i]);
    radius.real.push_back(sim.fibers()[nd.fiber[i]].radius);
    force.real.push_back(nd.f[i].norm());
    push3(vel, nd.v[i]);
  }
  DataArray& fiber = pd.cell_data("fiber", Type::int32);
  for (std::size_t f = 0; f < sim.fibers().size(); ++f) {
    const auto& r = sim.fibers()[f];
    std::vector<std::int64_t> ids(r.nodes);
    for (std::uint32_t k = 0; k < r.nodes; ++k)
      ids[k] = static_cast<std::int64_t>(r.first_node + k);
    pd.add_cell(ids);
    fiber.integer.push_back(static_cast<std::int64_t>(f));
  }
  return pd.render(format);
}

namespace {

// Two unit vectors completing n to an orthonormal basis.
void basis(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d t =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = n.cross(t).normalized();
  v = n.cross(u);
}

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  double max_radius = 0.0;
  bool empty() const { return !(lo.x() <= hi.x()); }
};

Box fiber_box(const Simulation& sim) {
  Box b;
  for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
    b.lo = b.lo.cwiseMin(sim.nodes().x[i]);
    b.hi = b.hi.cwiseMax(sim.nodes().x[i]);
  }
  for (const auto& f : sim.fibers()) b.max_radius = std::max(b.max_radius, f.radius);
  return b;
}

}  // namespace

std::string walls_vtp(const Simulation& sim, VtkFormat format) {
  const auto& walls = sim.contacts()->walls();
  const Box box = fiber_box(sim);
  const WallState* container = nullptr;  // the first cylinder
  for (const auto& w : walls)
    if (w.spec.kind == Wall::Kind::cylinder && !container) container = &w;

  PolyData pd(PolyData::CellKind::polys);
  DataArray& id = pd.cell_data("wall", Type::int32);
  DataArray& fn = pd.cell_data("normal_force_N", Type::float64);
  DataArray& fv = pd.cell_data("force_N", Type::float64, 3);
  auto tag = [&](std::size_t w) {
    id.integer.push_back(static_cast<std::int64_t>(w));
    fn.real.push_back(walls[w].normal_force);
    push3(fv, walls[w].force);
  };
  const double pi = std::numbers::pi;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& s = walls[w].spec;
    if (s.kind == Wall::Kind::plane) {
      const Eigen::Vector3d n = s.normal.normalized();
      Eigen::Vector3d u, v;
      basis(n, u, v);
      const bool disc = container && std::abs(n.dot(container->spec.normal.normalized())) > 0.5;
      std::vector<std::int64_t> ids;
      if (disc) {
        // Where the container's axis meets the plane, its radius.
        const Eigen::Vector3d a = container->spec.point, d = container->spec.normal.normalized();
        const Eigen::Vector3d c = a + (n.dot(s.point - a) / n.dot(d)) * d;
        for (int k = 0; k < kRoundSides; ++k) {
          const double phi = 2.0 * pi * k / kRoundSides;
          ids.push_back(static_cast<std::int64_t>(
              pd.add_point(c + container->spec.radius * (std::cos(phi) * u + std::sin(phi) * v))));
        }
      } else {
        // A square around the fibers' projection (or a 0.1 m square at the
        // wall's point without fibers).
        Eigen::Vector3d c = s.point;
        double h = 0.05;
        if (!box.empty()) {
          const Eigen::Vector3d m = 0.5 * (box.lo + box.hi);
          c = m - n.dot(m - s.point) * n;
          h = std::max(0.6 * (box.hi - box.lo).norm(), 10.0 * box.max_radius);
        }
        for (const auto& [a, b] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
          ids.push_back(static_cast<std::int64_t>(pd.add_point(c + h * (a * u + b * v))));
      }
      pd.add_cell(ids);
      tag(w);
      continue;
    }
    // Cylinder: along its axis from the lowest to the highest flat wall
    // across it and the fibers' extent.
    const Eigen::Vector3d d = s.normal.normalized();
    Eigen::Vector3d u, v;
    basis(d, u, v);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& o : walls) {
      if (o.spec.kind != Wall::Kind::plane || std::abs(o.spec.normal.normalized().dot(d)) <= 0.5)
        continue;
      const Eigen::Vector3d n = o.spec.normal.normalized();
      const double t = n.dot(o.spec.point - s.point) / n.dot(d);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
      const double t = d.dot(sim.nodes().x[i] - s.point);
      lo = std::min(lo, t - box.max_radius);
      hi = std::max(hi, t + box.max_radius);
    }
    if (!(lo < hi)) {  // nothing along the axis: one diameter tall
      lo = std::isfinite(lo) ? lo : -s.radius;
      hi = lo + 2.0 * s.radius;
    }
    const std::int64_t first = static_cast<std::int64_t>(pd.points());
    for (int k = 0; k < kRoundSides; ++k) {
      const double phi = 2.0 * pi * k / kRoundSides;
      const Eigen::Vector3d r = s.radius * (std::cos(phi) * u + std::sin(phi) * v);
      pd.add_point(s.point + lo * d + r);
      pd.add_point(s.point + hi * d + r);
    }
    for (int k = 0; k < kRoundSides; ++k) {
      const std::int64_t k0 = first + 2 * k, k1 = first + 2 * ((k + 1) % kRoundSides);
      pd.add_cell({k0, k1, k1 + 1, k0 + 1});
      tag(w);
    }
  }
  return pd.render(format);
}

std::string contacts_vtp(const Simulation& sim, VtkFormat format) {
  // The records the Python module reads (fiberdem/contact_records.hpp):
  // fiber pairs (ascending pair) then wall contacts.
  const auto records = contact_records(sim);
  PolyData pd(PolyData::CellKind::verts);
  DataArray& force = pd.point_data("force_N", Type::float64, 3);
  DataArray& normal = pd.point_data("normal", Type::float64, 3);
  DataArray& fn = pd.point_data("normal_force_N", Type::float64);
  DataArray& ft = pd.point_data("tangential_force_N", Type::float64);
  DataArray& type = pd.point_data("type", Type::int32);
  DataArray& stick = pd.point_data("sticking", Type::int32);
  DataArray& wall = pd.point_data("wall", Type::int32);
  DataArray& ea = pd.point_data("element_a", Type::int64);
  DataArray& eb = pd.point_data("element_b", Type::int64);
  for (const ContactRecord& c : records) {
    pd.add_cell({static_cast<std::int64_t>(pd.add_point(c.point))});
    push3(force, Eigen::Vector3d(c.normal_force + c.tangential_force));
    push3(normal, c.normal);
    fn.real.push_back(c.fn);
    ft.real.push_back(c.ft);
    type.integer.push_back(static_cast<std::int64_t>(c.type));
    stick.integer.push_back(c.sticking ? 1 : 0);
    wall.integer.push_back(c.wall);
    ea.integer.push_back(c.a);
    eb.integer.push_back(c.b);
  }
  return pd.render(format);
}

}  // namespace fiberdem::vtk
