#pragma once
// Stored elastic energy of the normal laws (Eqs. 16-23): for every law,
// E(delta) = integral_0^delta F_n(x) dx at the current theta and L_c, so that
// -dE/d(delta) is the force the simulator applies (normal_laws.hpp). Used for
// `contact_energy_J` and the energy checks; never inside the force loop.
//
// Closed forms (docs/contact.md, "Stored energy"):
// - power laws F = c delta^1.5 (Eqs. 16, 17, 19, 23): E = 2/5 F delta;
// - line laws F = P L delta / D, D = 1.8864 + ln(L / 2b), b = b_f sqrt(r delta)
//   (Eqs. 18, 20, 22): with A = 1.8864 + ln(L / (2 b_f sqrt r)), D = A - ln(delta)/2
//   and, substituting w = D, integral_0^delta x / D(x) dx = 2 e^{4A} E_1(4 D(delta))
//   = 2 delta^2 [e^x E_1(x)] at x = 4 D (E_1 the exponential integral); where
//   D is clamped at 1 (normal_laws.hpp) the law is linear and its integral
//   elementary;
// - the max with the point law: F_line / F_point = P L / (c sqrt(delta) D(delta))
//   falls monotonically in delta (d(sqrt(delta) D)/d(delta) = (D - 1) / (2 sqrt(delta))
//   >= 0, and sqrt(delta) grows where D is clamped), so the two cross once, at
//   delta_x: E = E_line up to delta_x, then E_point(delta) - E_point(delta_x) on top;
// - Eq. 21 is linear in F_max and F_min at fixed theta: the same weights.
#include <cmath>

#include "fiberdem/contact/normal_laws.hpp"

namespace fiberdem::contact {

namespace detail {

// e^x E_1(x) for x >= 4 (D >= 1) by its continued fraction
// 1 / (x + 1 - 1 / (x + 3 - 4 / (x + 5 - ...))), evaluated backwards with 30
// terms: relative error below 1e-18 at x = 4 against mpmath, smaller above.
template <class T>
T scaled_exp_integral(T x) {
  constexpr int terms = 30;
  T f = x + T(2 * terms + 1);
  for (int k = terms; k >= 1; --k) f = x + T(2 * k - 1) - T(double(k) * k) / f;
  return T(1) / f;
}

// Integral of the (clamped) line law F = pre L x / max(D(x), 1) from 0 to delta.
template <class T>
T line_law_energy(T pre, T contact_length, T b_factor, T r, T delta) {
  using std::exp;
  using std::log;
  using std::sqrt;
  const T a = T(log_term_constant) + log(contact_length / (T(2) * b_factor * sqrt(r)));
  const T d = a - T(0.5) * log(delta);
  const T pl = pre * contact_length;
  if (!(d < T(min_log_denominator)))
    return pl * T(2) * delta * delta * scaled_exp_integral(T(4) * d);
  // Clamped above delta_c (D(delta_c) = 1): linear there.
  const T dc = exp(T(2) * (a - T(min_log_denominator)));
  return pl * (T(2) * dc * dc * scaled_exp_integral(T(4 * min_log_denominator)) +
               T(0.5) * (delta * delta - dc * dc));
}

// Overlap where the clamped line law (pre, b_factor) meets the point law
// c x^1.5: sqrt(x) max(D(x), 1) = pre L / c, increasing in x (see the top).
// Bisection in ln(x) between a bracket that holds it: 200 halvings of a
// range of 2 ln(1e200) reach below one ulp of ln(x).
template <class T>
T line_point_crossover(T pre, T contact_length, T b_factor, T r, T c_point) {
  using std::exp;
  using std::log;
  using std::sqrt;
  const T k0 = pre * contact_length / c_point;
  const T a = T(log_term_constant) + log(contact_length / (T(2) * b_factor * sqrt(r)));
  const auto excess = [&](T y) {  // sqrt(x) max(D, 1) - k0 at x = e^y
    T d = a - T(0.5) * y;
    if (d < T(min_log_denominator)) d = T(min_log_denominator);
    return exp(T(0.5) * y) * d - k0;
  };
  T lo = T(-460.0), hi = T(460.0);  // ln(1e-200), ln(1e200)
  for (int i = 0; i < 200; ++i) {
    const T mid = T(0.5) * (lo + hi);
    if (excess(mid) < T(0))
      lo = mid;
    else
      hi = mid;
  }
  return exp(T(0.5) * (lo + hi));
}

// Energy of max(line law, point law c x^1.5) up to delta.
template <class T>
T line_or_point_energy(T pre, T contact_length, T b_factor, T r, T delta, T c_point) {
  using std::sqrt;
  const auto point = [&](T x) { return T(0.4) * c_point * x * x * sqrt(x); };
  if (!(contact_length > T(0))) return point(delta);  // the line law is 0: point law
  const NormalForce<T> line = line_law(pre, contact_length, b_factor, r, delta);
  if (line.force >= c_point * delta * sqrt(delta))
    return line_law_energy(pre, contact_length, b_factor, r, delta);
  const T dx = line_point_crossover(pre, contact_length, b_factor, r, c_point);
  return line_law_energy(pre, contact_length, b_factor, r, dx) + point(delta) - point(dx);
}

}  // namespace detail

// Eq. 18 (and the Eq. 20 / Eq. 21 F_max): parallel cylinders, floor Eq. 19.
template <class T>
T parallel_cylinders_energy(T r, T e_star, T delta, T contact_length, T kappa, double alpha) {
  // The point law's c = F(delta = 1 m) (power15: c 1 sqrt(1) = c exactly).
  const T c_point = crossed_cylinders(r, e_star, T(1), kappa, alpha).force;
  const auto c = parallel_line_coefficients(e_star, kappa);
  return detail::line_or_point_energy(c.pre, contact_length, c.b_factor, r, delta, c_point);
}

// Eq. 21: the same weights as the force, E = w E_min, or (1 - s) E_max + 2 s E_min.
template <class T>
T skewed_cylinders_energy(T r, T e_star, T delta, T contact_length, T theta, T kappa,
                          double alpha) {
  const T pi = T(3.14159265358979323846);
  const T e_min = T(0.4) * crossed_cylinders(r, e_star, delta, kappa, alpha).force * delta;
  if (theta >= T(0.1) * pi) return (T(2) - T(5) / (T(2) * pi) * (theta - T(0.1) * pi)) * e_min;
  const T s = T(10) * theta / pi;
  const T e_max = parallel_cylinders_energy(r, e_star, delta, contact_length, kappa, alpha);
  return e_max - s * (e_max - T(2) * e_min);
}

// Eq. 22: element parallel to a flat wall, floor Eq. 23.
template <class T>
T wall_parallel_energy(T r, T e_star_w, T delta, T contact_length, T kappa) {
  const T c_point = wall_end(r, e_star_w, T(1)).force;  // c of Eq. 23
  const auto c = wall_line_coefficients(e_star_w, kappa);
  return detail::line_or_point_energy(c.pre, contact_length, c.b_factor, r, delta, c_point);
}

// Dispatch as normal_force (same arguments): the stored elastic energy of
// the law at overlap delta > 0 (0 for delta <= 0).
template <class T>
T normal_energy(ContactType type, const NormalLawParams& p, T r, T e_star, T delta, T theta,
                T contact_length) {
  if (!(delta > T(0))) return T(0);
  const T kappa = T(p.kappa);
  const bool fiber_pair = type != ContactType::wall_parallel && type != ContactType::wall_end;
  const auto power = [&](const NormalForce<T>& f) { return T(0.4) * f.force * delta; };
  if (fiber_pair && p.model == NormalModel::simplified)
    return power(hemisphere_hemisphere(r, e_star, delta));
  switch (type) {
    case ContactType::hemisphere_hemisphere:
      return power(hemisphere_hemisphere(r, e_star, delta));
    case ContactType::hemisphere_cylinder:
      return power(hemisphere_cylinder(r, e_star, delta, p.alpha));
    case ContactType::cylinder_parallel:
      return parallel_cylinders_energy(r, e_star, delta, contact_length, kappa, p.alpha);
    case ContactType::cylinder_skewed:
      return skewed_cylinders_energy(r, e_star, delta, contact_length, theta, kappa, p.alpha);
    case ContactType::wall_parallel:
      return wall_parallel_energy(r, e_star, delta, contact_length, kappa);
    case ContactType::wall_end:
      return power(wall_end(r, e_star, delta));
  }
  return T(0);
}

}  // namespace fiberdem::contact
