#include "stack_bed.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fiberdem::app {

StackedBed stack_bed(std::span<const Vec3> x, std::span<const BondState> bonds, std::size_t nodes,
                     double radius, std::size_t count, double clearance, double angle) {
  if (nodes < 2) throw std::invalid_argument("stack_bed: fewer than 2 nodes per fiber");
  if (x.empty() || x.size() % nodes != 0)
    throw std::invalid_argument("stack_bed: " + std::to_string(x.size()) + " nodes are not fibers of " +
                                std::to_string(nodes));
  const std::size_t fibers = x.size() / nodes, per_bonds = nodes - 1;
  if (bonds.size() != fibers * per_bonds)
    throw std::invalid_argument("stack_bed: " + std::to_string(bonds.size()) + " bonds for " +
                                std::to_string(fibers) + " fibers of " + std::to_string(nodes) + " nodes");
  if (count == 0) throw std::invalid_argument("stack_bed: count must be > 0");
  if (!(radius >= 0.0) || !(clearance >= 0.0))
    throw std::invalid_argument("stack_bed: radius and clearance must be >= 0");

  double zlo = x[0].z(), zhi = x[0].z();
  for (const Vec3& p : x) {
    zlo = std::min(zlo, p.z());
    zhi = std::max(zhi, p.z());
  }
  StackedBed out;
  // Copy k spans [zlo - r, zhi + r] + k shift: consecutive copies' envelopes
  // are `clearance` apart, and every fiber centre of copy k lies below every
  // fiber centre of copy k + 1.
  out.shift = (zhi - zlo) + 2.0 * radius + clearance;
  out.copies = (count + fibers - 1) / fibers;

  // Fiber centres of the stack; keep the `count` lowest (ties by stack order).
  std::vector<double> centre(fibers);
  for (std::size_t f = 0; f < fibers; ++f) {
    double s = 0.0;
    for (std::size_t k = 0; k < nodes; ++k) s += x[f * nodes + k].z();
    centre[f] = s / static_cast<double>(nodes);
  }
  const std::size_t total = out.copies * fibers;
  std::vector<std::size_t> order(total);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto height = [&](std::size_t s) {
    return centre[s % fibers] + static_cast<double>(s / fibers) * out.shift;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return height(a) < height(b); });
  order.resize(count);
  std::sort(order.begin(), order.end());  // stack order

  out.x.reserve(count * nodes);
  out.bonds.reserve(count * per_bonds);
  for (const std::size_t s : order) {
    const std::size_t c = s / fibers, f = s % fibers;
    const double a = angle * static_cast<double>(c);
    const double ca = std::cos(a), sa = std::sin(a);
    const auto turn = [&](const Vec3& v) { return Vec3(ca * v.x() - sa * v.y(), sa * v.x() + ca * v.y(), v.z()); };
    const Vec3 up(0.0, 0.0, static_cast<double>(c) * out.shift);
    for (std::size_t k = 0; k < nodes; ++k) out.x.push_back(turn(x[f * nodes + k]) + up);
    for (std::size_t k = 0; k < per_bonds; ++k) {
      BondState b = bonds[f * per_bonds + k];
      b.shear_force = turn(b.shear_force);
      b.bend_moment = turn(b.bend_moment);
      b.axis = turn(b.axis);
      out.bonds.push_back(b);
    }
    out.source.push_back(f);
    out.copy.push_back(c);
  }
  return out;
}

}  // namespace fiberdem::app
