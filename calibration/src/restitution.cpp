#include "fiberdem/calibration/restitution.hpp"

#include <cmath>

#include "fiberdem/contact/normal_laws.hpp"

namespace fiberdem::calibration {
namespace {
constexpr double pi = 3.14159265358979323846;
}

std::string ImpactModel::validate() const {
  if (!(radius > 0.0)) return "radius: must be > 0";
  if (!(length > 2.0 * radius)) return "length: must exceed the diameter 2 r (tip-to-tip length)";
  if (!(density > 0.0)) return "density: must be > 0";
  if (nodes < 2) return "nodes: must be >= 2 (a fiber has nodes - 1 elements)";
  if (!(youngs > 0.0)) return "youngs: must be > 0";
  if (!(poisson > -1.0 && poisson < 0.5)) return "poisson: must be in (-1, 0.5)";
  if (!(dt > 0.0)) return "dt: must be > 0";
  if (max_steps < 1) return "max_steps: must be >= 1";
  return {};
}

double ImpactModel::element_mass() const {
  const double volume =
      pi * radius * radius * (length - 2.0 * radius) + 4.0 / 3.0 * pi * radius * radius * radius;
  return density * volume / (nodes - 1);
}

ImpactResult simulate_impact(const ImpactModel& model, double beta_c, double impact_speed) {
  ImpactResult res;
  if (!(impact_speed > 0.0) || !std::isfinite(impact_speed)) {
    res.message = "impact speed must be > 0";
    return res;
  }
  if (!(beta_c >= 0.0) || !std::isfinite(beta_c)) {
    res.message = "beta_c must be >= 0";
    return res;
  }
  const double m = model.effective_mass();
  const double e_star = contact::fiber_effective_modulus(model.youngs, model.poisson);
  const double r = model.radius;
  const double dt = model.dt;
  const double h = 0.5 * dt;
  // State: overlap delta and its rate u = d(delta)/dt = -v_n (v_n > 0 separating).
  // Relative acceleration of the overlap: du/dt = -(F_n + F_dn) / m*.
  const auto accel = [&](double delta, double u) {
    if (delta <= 0.0) return 0.0;                                        // no contact, no force
    const auto nf = contact::hemisphere_hemisphere(r, e_star, delta);    // Eq. 16
    const double fd = contact::normal_damping_force(beta_c, nf, m, -u);  // Eq. 27, v_n = -u
    return -(nf.force + fd) / m;
  };
  double delta = 0.0;
  double u = impact_speed;
  double a = 0.0;
  for (std::int64_t k = 1; k <= model.max_steps; ++k) {
    u += h * a;           // half kick
    delta += dt * u;      // drift
    a = accel(delta, u);  // forces from the half-step velocity, as the simulator does
    u += h * a;           // half kick
    if (!std::isfinite(delta) || !std::isfinite(u)) {
      res.message = "non-finite state after " + std::to_string(k) + " steps";
      return res;
    }
    res.max_overlap = std::max(res.max_overlap, delta);
    if (delta < 0.0) {
      // Separated: from now on the motion is free, u is the final speed.
      res.ok = true;
      res.steps = k;
      res.contact_time = static_cast<double>(k) * dt;
      res.restitution = -u / impact_speed;
      return res;
    }
  }
  res.message = "no separation within " + std::to_string(model.max_steps) + " steps";
  return res;
}

double linear_restitution(double beta_c) {
  const double zeta = beta_c / std::sqrt(2.0);
  if (zeta >= 1.0) return 0.0;
  return std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta));
}

double beta_from_linear_restitution(double e) {
  if (e >= 1.0) return 0.0;
  if (e <= 0.0) return std::sqrt(2.0);
  const double l = std::log(e);
  return std::sqrt(2.0) * (-l / std::sqrt(pi * pi + l * l));
}

}  // namespace fiberdem::calibration
