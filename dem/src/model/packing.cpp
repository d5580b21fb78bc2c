#include "model/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "neighbor/segment_distance.hpp"
#include "fiberdem/model/fiber_state.hpp"  // Vec3
#include "fiberdem/model/lumping.hpp"

namespace fiberdem {


std::vector<FiberSpec> place_fibers(const PackingSpec& spec, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double pi = std::numbers::pi;
  const double axis_len = spec.length - 2.0 * spec.radius;
  const double vol = fiber_volume(spec.length, spec.radius);
  const double area = pi * spec.container_radius * spec.container_radius;
  // Height of column per batch at the requested loose solid fraction.
  const double dz_batch = spec.batch * vol / (spec.column_fraction * area);
  const double max_tilt = spec.max_tilt_deg * pi / 180.0;
  std::vector<FiberSpec> out;
  std::vector<std::pair<Vec3, Vec3>> axes;
  const int batches = (spec.count + spec.batch - 1) / spec.batch;
  for (int b = 0; b < batches; ++b) {
    const double z_lo = spec.bottom + spec.radius + spec.gap + b * dz_batch;
    for (int k = 0; k < spec.batch && static_cast<int>(out.size()) < spec.count; ++k) {
      bool placed = false;
      for (int attempt = 0; attempt < 20000 && !placed; ++attempt) {
        // Tilt from the horizontal: uniform in sin(tilt) (isotropic when max 90 deg).
        const double st = u(rng) * std::sin(max_tilt);
        const double ct = std::sqrt(1.0 - st * st);
        const double az = 2.0 * pi * u(rng);
        const Vec3 dir(ct * std::cos(az), ct * std::sin(az), (u(rng) < 0.5 ? -1.0 : 1.0) * st);
        const double half_h = 0.5 * axis_len * ct;  // horizontal half extent of the axis
        const double rmax = spec.container_radius - spec.radius - spec.gap - half_h;
        if (rmax <= 0.0) continue;
        const double rr = rmax * std::sqrt(u(rng));
        const double th = 2.0 * pi * u(rng);
        const double half_v = 0.5 * axis_len * st;
        const double zc = z_lo + half_v + u(rng) * std::max(dz_batch, 1e-9);
        const Vec3 c(rr * std::cos(th), rr * std::sin(th), zc);
        const Vec3 p0 = c - 0.5 * axis_len * dir, p1 = c + 0.5 * axis_len * dir;
        if (std::hypot(p0.x(), p0.y()) > spec.container_radius - spec.radius - spec.gap ||
            std::hypot(p1.x(), p1.y()) > spec.container_radius - spec.radius - spec.gap)
          continue;
        bool ok = true;
        for (std::size_t i = axes.size(); i-- > 0 && ok;) {
          const auto& [q0, q1] = axes[i];
          if (std::min(q0.z(), q1.z()) > std::max(p0.z(), p1.z()) + 2 * spec.radius + spec.gap) continue;
          if (std::max(q0.z(), q1.z()) < std::min(p0.z(), p1.z()) - 2 * spec.radius - spec.gap) continue;
          ok = std::sqrt(neighbor::segment_distance_squared(p0, p1, q0, q1)) > 2.0 * spec.radius + spec.gap;
        }
        if (!ok) continue;
        FiberSpec f;
        f.material = spec.material;
        f.length = spec.length;
        f.radius = spec.radius;
        f.nodes = spec.nodes;
        f.direction = dir;
        f.start = p0 - spec.radius * dir;  // the tip (hemisphere pole)
        out.push_back(f);
        axes.emplace_back(p0, p1);
        placed = true;
      }
      if (!placed)
        throw std::runtime_error("packing: could not place fiber " + std::to_string(out.size()) +
                                 " without overlap; lower packing.column_fraction");
    }
  }
  return out;
}

BedMeasure measure_bed(const std::vector<Eigen::Vector3d>& nodes, const PackingSpec& spec) {
  BedMeasure m;
  std::vector<double> z;
  z.reserve(nodes.size());
  for (const auto& x : nodes) z.push_back(x.z());
  if (z.empty()) return m;
  std::sort(z.begin(), z.end());
  const std::size_t k = static_cast<std::size_t>(0.98 * static_cast<double>(z.size() - 1));
  m.height = z[k] + spec.radius - spec.bottom;
  const double vol = spec.count * fiber_volume(spec.length, spec.radius);
  m.solid_fraction = vol / (std::numbers::pi * spec.container_radius * spec.container_radius * m.height);
  m.aspect_ratio = spec.length / (2.0 * spec.radius);
  return m;
}

}  // namespace fiberdem
