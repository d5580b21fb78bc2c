#pragma once
// Large-deflection (inextensible Euler-Bernoulli) cantilever with a vertical
// dead load at its free end: the reference of paper Fig. 2b, computed by the
// project itself (shooting method), so that no table is copied from elsewhere.
//
// In arc length s~ = s/L and theta the angle of the tangent from the initial
// axis: theta'' = -alpha cos(theta), theta(0) = 0 (clamp), theta'(1) = 0 (no
// tip moment), alpha = F L^2 / (E I). Tip deflection y0/L = int sin(theta),
// tip abscissa x0/L = int cos(theta), shortening = 1 - x0/L.
// Header-only and dependency-free so the deal.II reference can use it too.
#include <cmath>
#include <stdexcept>

namespace fiberdem {

struct ElasticaTip {
  double y0_over_L;          // vertical tip deflection / L
  double shortening_over_L;  // (L - horizontal tip position) / L
  double tip_angle;          // rad
  double root_curvature;     // theta'(0), i.e. root moment / (F L)  * alpha
};

namespace detail {
struct ElasticaState {
  double theta, dtheta, x, y;
};
// Integrate from s = 0 to 1 with classical RK4 on n uniform steps.
inline ElasticaState elastica_shoot(double alpha, double kappa0, int n) {
  ElasticaState s{0.0, kappa0, 0.0, 0.0};
  const double h = 1.0 / n;
  auto rhs = [alpha](const ElasticaState& q) {
    return ElasticaState{q.dtheta, -alpha * std::cos(q.theta), std::cos(q.theta),
                         std::sin(q.theta)};
  };
  auto axpy = [](const ElasticaState& a, double f, const ElasticaState& b) {
    return ElasticaState{a.theta + f * b.theta, a.dtheta + f * b.dtheta, a.x + f * b.x,
                         a.y + f * b.y};
  };
  for (int i = 0; i < n; ++i) {
    const auto k1 = rhs(s);
    const auto k2 = rhs(axpy(s, 0.5 * h, k1));
    const auto k3 = rhs(axpy(s, 0.5 * h, k2));
    const auto k4 = rhs(axpy(s, h, k3));
    s.theta += h / 6.0 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
    s.dtheta += h / 6.0 * (k1.dtheta + 2 * k2.dtheta + 2 * k3.dtheta + k4.dtheta);
    s.x += h / 6.0 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    s.y += h / 6.0 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
  }
  return s;
}
}  // namespace detail

// Solve to ~1e-10 in y0/L (RK4 with 4000 steps: error ~ h^4 ~ 1e-14; the root
// is bracketed on theta'(0) in [0, alpha] and bisected to machine precision).
inline ElasticaTip elastica_tip_load(double alpha, int steps = 4000) {
  if (!(alpha >= 0.0)) throw std::invalid_argument("elastica: alpha must be >= 0");
  if (alpha == 0.0) return {0.0, 0.0, 0.0, 0.0};
  double lo = 0.0, hi = alpha;  // theta'(1) < 0 at lo, >= 0 at hi
  for (int it = 0; it < 200 && hi - lo > 1e-15 * alpha; ++it) {
    const double mid = 0.5 * (lo + hi);
    (detail::elastica_shoot(alpha, mid, steps).dtheta < 0.0 ? lo : hi) = mid;
  }
  const double k0 = 0.5 * (lo + hi);
  const auto s = detail::elastica_shoot(alpha, k0, steps);
  return {s.y, 1.0 - s.x, s.theta, k0};
}

}  // namespace fiberdem
