#include "model/resample.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fiberdem {

void resample_chain(std::span<const Vec3> x_old, std::span<const BondState> b_old,
                    std::span<Vec3> x_new, std::span<BondState> b_new) {
  const std::size_t n_old = x_old.size(), n_new = x_new.size();
  if (n_old < 2 || n_new < 2 || b_old.size() + 1 != n_old || b_new.size() + 1 != n_new)
    throw std::invalid_argument("resample_chain: a chain has >= 2 nodes and one bond fewer");
  const double scale = static_cast<double>(n_old - 1) / static_cast<double>(n_new - 1);
  // Node j at u_j = j * scale: integer u (every node of a subsample by an
  // integer factor) copies the old node, bit for bit.
  auto at = [&](std::size_t j) -> Vec3 {
    if (j + 1 == n_new) return x_old[n_old - 1];
    const double u = static_cast<double>(j) * scale;
    const auto k = std::min(static_cast<std::size_t>(u), n_old - 2);
    const double a = u - static_cast<double>(k);
    if (a == 0.0) return x_old[k];
    return (1.0 - a) * x_old[k] + a * x_old[k + 1];
  };
  for (std::size_t j = 0; j < n_new; ++j) x_new[j] = at(j);
  for (std::size_t j = 0; j + 1 < n_new; ++j) {
    // Old bond k covers [k, k + 1] in u; the new bond covers [u0, u1].
    const double u0 = static_cast<double>(j) * scale;
    const double u1 = (j + 2 == n_new) ? static_cast<double>(n_old - 1)
                                       : static_cast<double>(j + 1) * scale;
    Vec3 shear = Vec3::Zero(), bend = Vec3::Zero();
    double twist = 0.0, weight = 0.0;
    const auto k0 = std::min(static_cast<std::size_t>(u0), n_old - 2);
    for (std::size_t k = k0; k + 1 < n_old && static_cast<double>(k) < u1; ++k) {
      const double w = std::min(u1, static_cast<double>(k + 1)) - std::max(u0, static_cast<double>(k));
      if (w <= 0.0) continue;
      shear += w * b_old[k].shear_force;
      bend += w * b_old[k].bend_moment;
      twist += w * b_old[k].twist_moment;
      weight += w;
    }
    BondState& s = b_new[j];
    const Vec3 d = x_new[j + 1] - x_new[j];
    const double len = d.norm();
    if (!(len > 0.0) || !std::isfinite(len))
      throw std::invalid_argument("resample_chain: two resampled nodes coincide");
    s.axis = d / len;
    shear /= weight;
    bend /= weight;
    s.shear_force = shear - shear.dot(s.axis) * s.axis;
    s.bend_moment = bend - bend.dot(s.axis) * s.axis;
    s.twist_moment = twist / weight;
  }
}

}  // namespace fiberdem
