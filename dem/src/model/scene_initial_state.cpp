// Scene::check_initial_state(): the fibers at t = 0 neither overlap each other
// nor cross a wall beyond a tolerance (docs/scene-format.md, "Validation").
// Two coincident fibers would otherwise be thrown apart at tens of m/s by the
// first step's contact force.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "fiberdem/model/scene.hpp"
#include "neighbor/segment_distance.hpp"

namespace fiberdem {
namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4);
  return std::string(buf, r.ptr);
}

// Node positions at t = 0 as the Simulation constructor places them: evenly
// spaced from r behind the tip (rest bond length (L - 2r) / (N - 1)).
std::vector<Eigen::Vector3d> node_positions(const FiberSpec& f) {
  if (!f.positions.empty()) return f.positions;
  std::vector<Eigen::Vector3d> x;
  const Eigen::Vector3d dir = f.direction.normalized();
  const double lb = (f.length - 2.0 * f.radius) / (f.nodes - 1);
  x.reserve(static_cast<std::size_t>(f.nodes));
  for (int i = 0; i < f.nodes; ++i) x.emplace_back(f.start + dir * (f.radius + lb * i));
  return x;
}

std::string fiber_name(std::size_t i) { return "fibers[" + std::to_string(i) + "]"; }
std::string wall_name(const Wall& w, std::size_t i) {
  return "walls[" + std::to_string(i) + "]" + (w.name.empty() ? "" : " ('" + w.name + "')");
}

}  // namespace

std::optional<SceneIssue> Scene::check_initial_state() const {
  if (validate()) return std::nullopt;  // validate() reports first
  // A scene that starts from a checkpoint (packing.from) takes its fibers'
  // state from it at the start of the run (start_fresh): the positions here
  // are only the parse-time placement, so there is nothing to check (the
  // bench bed starts with its piston on the densified bed).
  if (!packing.from.empty()) return std::nullopt;
  std::vector<std::vector<Eigen::Vector3d>> x(fibers.size());
  std::vector<Eigen::AlignedBox3d> box(fibers.size());
  for (std::size_t i = 0; i < fibers.size(); ++i) {
    x[i] = node_positions(fibers[i]);
    for (const auto& p : x[i]) box[i].extend(p);
    box[i].min().array() -= fibers[i].radius;
    box[i].max().array() += fibers[i].radius;
  }
  // Walls. A wall placed by start_gap at the start of the run is not checked.
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    if (wall.start_gap) continue;
    const Eigen::Vector3d n = wall.normal.normalized();
    for (std::size_t i = 0; i < fibers.size(); ++i) {
      const double r = fibers[i].radius, tol = kInitialOverlapTolerance * r;
      for (std::size_t k = 0; k < x[i].size(); ++k) {
        const Eigen::Vector3d d = x[i][k] - wall.point;
        double overlap = 0.0;
        std::string where;
        if (wall.kind == Wall::Kind::plane) {
          const double h = d.dot(n);  // height of the node above the plane
          overlap = r - h;
          where = h < 0.0 ? "is " + num(-h) + " m behind (below) the plane" : "overlaps the plane by " + num(overlap) + " m";
        } else {
          const double rho = (d - d.dot(n) * n).norm();  // distance from the axis
          overlap = rho + r - wall.radius;
          where = rho > wall.radius ? "is outside the container, " + num(rho) + " m from its axis (radius " +
                                          num(wall.radius) + " m)"
                                    : "overlaps the container wall by " + num(overlap) + " m";
        }
        if (overlap > tol)
          return SceneIssue{fiber_name(i), "",
                            "node " + std::to_string(k) + " at t = 0 " + where + " of " + wall_name(wall, w) +
                                "; at most " + num(tol) + " m (" + num(kInitialOverlapTolerance) +
                                " r) of overlap is allowed at the start"};
      }
    }
  }
  if (!contact.fiber_fiber) return std::nullopt;
  for (std::size_t i = 0; i < fibers.size(); ++i) {
    for (std::size_t j = i + 1; j < fibers.size(); ++j) {
      if (!box[i].intersects(box[j])) continue;
      const double reach = fibers[i].radius + fibers[j].radius;
      const double tol = kInitialOverlapTolerance * std::min(fibers[i].radius, fibers[j].radius);
      for (std::size_t a = 0; a + 1 < x[i].size(); ++a) {
        for (std::size_t b = 0; b + 1 < x[j].size(); ++b) {
          const double d = std::sqrt(neighbor::segment_distance_squared(x[i][a], x[i][a + 1], x[j][b], x[j][b + 1]));
          if (reach - d > tol)
            return SceneIssue{fiber_name(j), "",
                              "overlaps " + fiber_name(i) + " at t = 0 by " + num(reach - d) + " m (element " +
                                  std::to_string(b) + " with element " + std::to_string(a) + "); at most " +
                                  num(tol) + " m (" + num(kInitialOverlapTolerance) +
                                  " r) of overlap is allowed at the start"};
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace fiberdem
