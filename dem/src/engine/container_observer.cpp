#include "engine/container_observer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fiberdem {

double wetted_height(const WallSet& walls, const NodeArrays& nd,
                     const std::vector<FiberRange>& fibers) {
  const WallState* cyl = nullptr;
  for (const auto& w : walls.walls())
    if (w.spec.kind == Wall::Kind::cylinder) cyl = &w;
  const Eigen::Vector3d ax = cyl ? cyl->spec.normal : Eigen::Vector3d::UnitZ();
  double bottom = -std::numeric_limits<double>::infinity();
  double top = std::numeric_limits<double>::infinity();
  for (const auto& w : walls.walls()) {
    if (w.spec.kind != Wall::Kind::plane) continue;
    const double c = w.spec.normal.dot(ax);
    const double h = w.spec.point.dot(ax);
    if (c > 0.5) bottom = std::max(bottom, h);
    if (c < -0.5) top = std::min(top, h);
  }
  if (!std::isfinite(top)) {
    top = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < nd.size(); ++i)
      top = std::max(top, nd.x[i].dot(ax) + fibers[nd.fiber[i]].radius);
  }
  if (!std::isfinite(bottom)) bottom = cyl ? cyl->spec.point.dot(ax) : 0.0;
  return top - bottom;
}

double solid_fraction(const WallSet& walls, const NodeArrays& nd,
                      const std::vector<FiberRange>& fibers, double fiber_volume) {
  for (const auto& w : walls.walls())
    if (w.spec.kind == Wall::Kind::cylinder)
      return fiber_volume /
             (std::numbers::pi * w.spec.radius * w.spec.radius * wetted_height(walls, nd, fibers));
  return std::numeric_limits<double>::quiet_NaN();
}

bool observe_container(const WallSet& walls, const NodeArrays& nd,
                       const std::vector<FiberRange>& fibers, double fiber_volume,
                       ContainerState& out) {
  const WallState* cyl = nullptr;
  for (const auto& w : walls.walls())
    if (w.spec.kind == Wall::Kind::cylinder) cyl = &w;
  if (!cyl) return false;
  const double h = wetted_height(walls, nd, fibers);
  const double r = cyl->spec.radius;
  const double area = 2.0 * std::numbers::pi * r * h;
  out.wetted_height = h;
  out.solid_fraction = solid_fraction(walls, nd, fibers, fiber_volume);
  out.sigma_rr = area > 0 ? cyl->normal_force / area : 0.0;
  out.sigma_ry = area > 0 ? cyl->shear_axial / area : 0.0;
  out.stress_ratio = out.sigma_rr != 0.0 ? out.sigma_ry / out.sigma_rr : 0.0;
  return true;
}

}  // namespace fiberdem
