#include "fiberdem/model/lumping.hpp"

#include <cmath>
#include <numbers>

namespace fiberdem {

double fiber_volume(double length, double radius) {
  const double pi = std::numbers::pi;
  return pi * radius * radius * (length - 2.0 * radius) + 4.0 / 3.0 * pi * std::pow(radius, 3);
}

LumpedFiber lump_fiber(const FiberSpec& f, const Material& mat, NodeInertia inertia) {
  LumpedFiber out;
  const auto n = static_cast<std::size_t>(f.nodes);
  out.rest_length = (f.length - 2.0 * f.radius) / static_cast<double>(n - 1);  // tip to tip L
  out.total_mass = mat.density * fiber_volume(f.length, f.radius);
  out.mass.resize(n);
  out.inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool end = (i == 0 || i + 1 == n);
    const double share = end ? 0.5 * out.rest_length + f.radius : out.rest_length;
    const double m = out.total_mass * share / f.length;
    out.mass[i] = m;
    // rod: transverse inertia of the rod piece the node stands for,
    // m (l^2/12 + r^2/4); sphere: 2/5 m r^2 (model-notes: ~5x smaller dt).
    out.inertia[i] = inertia == NodeInertia::rod
                         ? m * (share * share / 12.0 + f.radius * f.radius / 4.0)
                         : 0.4 * m * f.radius * f.radius;
  }
  return out;
}

}  // namespace fiberdem
