#pragma once
// Normal contact laws of paper Section 3 (Eqs. 16-23), templated on the scalar
// type so that Ceres' automatic differentiation (calibration/) goes through
// exactly the code the simulator runs. Pure functions: parameters and a
// read-only description of the contact in, force and stiffness out.
//
// Conventions (docs/model.md): SI units; delta > 0 is penetration; e_star is
// the effective modulus (fiber-fiber: E_c / (1 - nu^2); fiber-wall: the
// combination written in Eqs. 22-23, see wall_effective_modulus).
#include <cmath>

#include "fiberdem/contact/types.hpp"

namespace fiberdem::contact {

struct NormalLawParams {
  double kappa = 2.5;    // scaling constant of the line-contact laws, Eqs. 18-22
  double alpha = 0.974;  // Hertz ellipticity correction, Eqs. 17, 19
  NormalModel model = NormalModel::geometry_dependent;
};

// Normal force, its stiffness K_n = dF_n/d(delta) (Eq. 27), and the damping
// factor c of Eq. 27 (1 for linear laws, sqrt(5/6) for delta^1.5 laws).
template <class T>
struct NormalForce {
  T force;
  T stiffness;
  double damping_c;
};

inline constexpr double log_term_constant = 1.8864;  // Eqs. 18, 20, 22
// The line laws F ~ L_c / (1.8864 + ln(L_c / 2b)) are only meaningful while
// their log denominator D stays above 1: below that F would grow as L_c
// shrinks and diverge at D = 0 (model-notes). We evaluate the line law with
// D clamped at 1 and never return less than the point-contact law of the same
// pair (Eq. 19 for fiber-fiber, Eq. 23 for a wall): finite, repulsive and
// continuous in L_c. Documented in docs/model.md.
inline constexpr double min_log_denominator = 1.0;

inline double fiber_effective_modulus(double e, double nu) { return e / (1.0 - nu * nu); }
inline double wall_effective_modulus(double e_c, double nu_c, double e_w, double nu_w) {
  return e_c * e_w / ((1.0 - nu_w * nu_w) * e_c + (1.0 - nu_c * nu_c) * e_w);
}

namespace detail {
template <class T>
NormalForce<T> power15(T coeff, T delta) {
  using std::sqrt;
  const T s = sqrt(delta);
  return {coeff * delta * s, T(1.5) * coeff * s, 0.9128709291752769};  // sqrt(5/6)
}
// Line law F = pre * L_c / D * delta with D = 1.8864 + ln(L_c / (2 b)),
// b = b_factor * sqrt(r delta). dD/d(delta) = -1/(2 delta) while D is not clamped.
template <class T>
NormalForce<T> line_law(T pre, T contact_length, T b_factor, T r, T delta) {
  using std::log;
  using std::sqrt;
  const T b = b_factor * sqrt(r * delta);
  T d = T(log_term_constant) + log(contact_length / (T(2) * b));
  const bool clamped = d < T(min_log_denominator);
  if (clamped) d = T(min_log_denominator);
  const T f = pre * contact_length / d * delta;
  const T k = clamped ? f / delta : f / delta + f / (T(2) * delta * d);
  return {f, k, 1.0};
}
template <class T>
NormalForce<T> max_force(const NormalForce<T>& a, const NormalForce<T>& b) {
  return a.force >= b.force ? a : b;
}
}  // namespace detail

// Eq. 16: hemisphere-hemisphere, Hertz for two equal spheres of radius r.
template <class T>
NormalForce<T> hemisphere_hemisphere(T r, T e_star, T delta) {
  using std::sqrt;
  return detail::power15(sqrt(T(2) * r) / T(3) * e_star, delta);
}

// Eq. 17: hemisphere-cylinder.
template <class T>
NormalForce<T> hemisphere_cylinder(T r, T e_star, T delta, double alpha) {
  using std::pow;
  using std::sqrt;
  return detail::power15(sqrt(T(8) * r / T(27)) * T(1.0 / (alpha * std::sqrt(alpha))) * e_star,
                         delta);
}

// Eq. 19: F_n^min, crossed (perpendicular) cylinders.
template <class T>
NormalForce<T> crossed_cylinders(T r, T e_star, T delta, T kappa, double alpha) {
  using std::sqrt;
  return detail::power15(
      T(2) / T(3) * kappa * sqrt(r) * T(1.0 / (alpha * std::sqrt(alpha))) * e_star, delta);
}

// The two line laws F = pre L_c delta / D, b = b_factor sqrt(r delta)
// (detail::line_law): Eqs. 18 / 20 and Eq. 22. One place for their
// coefficients, shared with normal_energy.hpp.
template <class T>
struct LineLawCoefficients {
  T pre;
  T b_factor;
};
template <class T>
LineLawCoefficients<T> parallel_line_coefficients(T e_star, T kappa) {  // Eqs. 18, 20
  using std::sqrt;
  const T pi = T(3.14159265358979323846);
  return {kappa * pi / T(2) * e_star, T(sqrt(2.0))};
}
template <class T>
LineLawCoefficients<T> wall_line_coefficients(T e_star_w, T kappa) {  // Eq. 22
  const T pi = T(3.14159265358979323846);
  return {kappa * pi * e_star_w, T(2)};
}

// Eqs. 18 / 20: parallel cylinders over contact length L_c, b = sqrt(2 r delta),
// with the log-term guard described above (floor: Eq. 19).
template <class T>
NormalForce<T> parallel_cylinders(T r, T e_star, T delta, T contact_length, T kappa, double alpha) {
  const auto c = parallel_line_coefficients(e_star, kappa);
  const auto line = detail::line_law(c.pre, contact_length, c.b_factor, r, delta);
  return detail::max_force(line, crossed_cylinders(r, e_star, delta, kappa, alpha));
}

// Eq. 21: skewed cylinders, bilinear in the acute angle theta in [0, pi/2].
template <class T>
NormalForce<T> skewed_cylinders(T r, T e_star, T delta, T contact_length, T theta, T kappa,
                                double alpha) {
  const T pi = T(3.14159265358979323846);
  const auto fmin = crossed_cylinders(r, e_star, delta, kappa, alpha);
  if (theta >= T(0.1) * pi) {
    const T w = T(2) - T(5) / (T(2) * pi) * (theta - T(0.1) * pi);
    return {w * fmin.force, w * fmin.stiffness, fmin.damping_c};
  }
  const auto fmax = parallel_cylinders(r, e_star, delta, contact_length, kappa, alpha);
  const T s = T(10) * theta / pi;  // 0 at theta = 0, 1 at theta = 0.1 pi
  // F = Fmax - s (Fmax - 2 Fmin); the stiffness follows the same weights.
  const T f = fmax.force - s * (fmax.force - T(2) * fmin.force);
  const T k = fmax.stiffness - s * (fmax.stiffness - T(2) * fmin.stiffness);
  // Damping c: Eq. 27 names only pure linear or pure power laws; the blend uses
  // the law that dominates the force.
  const double c = (s < T(0.5)) ? fmax.damping_c : fmin.damping_c;
  return {f, k, c};
}

// Eq. 23: element end (hemisphere) on a flat wall.
template <class T>
NormalForce<T> wall_end(T r, T e_star_w, T delta) {
  using std::sqrt;
  return detail::power15(T(4) * sqrt(r) / T(3) * e_star_w, delta);
}

// Eq. 22: element parallel to a flat wall, L_c = cylinder length of the
// element, b = 2 sqrt(r delta); floor: Eq. 23.
template <class T>
NormalForce<T> wall_parallel(T r, T e_star_w, T delta, T contact_length, T kappa) {
  const auto c = wall_line_coefficients(e_star_w, kappa);
  const auto line = detail::line_law(c.pre, contact_length, c.b_factor, r, delta);
  return detail::max_force(line, wall_end(r, e_star_w, delta));
}

// Dispatch by contact type. theta: acute angle between axes (skewed only);
// contact_length: L_c (parallel/skewed cylinder and wall_parallel).
// NormalModel::simplified replaces every fiber-fiber law by Eq. 16 (paper
// Fig. 7); wall laws are unchanged.
template <class T>
NormalForce<T> normal_force(ContactType type, const NormalLawParams& p, T r, T e_star, T delta,
                            T theta, T contact_length) {
  const T kappa = T(p.kappa);
  const bool fiber_pair = type != ContactType::wall_parallel && type != ContactType::wall_end;
  if (fiber_pair && p.model == NormalModel::simplified) {
    return hemisphere_hemisphere(r, e_star, delta);
  }
  switch (type) {
    case ContactType::hemisphere_hemisphere:
      return hemisphere_hemisphere(r, e_star, delta);
    case ContactType::hemisphere_cylinder:
      return hemisphere_cylinder(r, e_star, delta, p.alpha);
    case ContactType::cylinder_parallel:
      return parallel_cylinders(r, e_star, delta, contact_length, kappa, p.alpha);
    case ContactType::cylinder_skewed:
      return skewed_cylinders(r, e_star, delta, contact_length, theta, kappa, p.alpha);
    case ContactType::wall_parallel:
      return wall_parallel(r, e_star, delta, contact_length, kappa);
    case ContactType::wall_end:
      return wall_end(r, e_star, delta);
  }
  return {T(0), T(0), 1.0};
}

// Eq. 27: normal damping force magnitude along the normal (positive = pushes
// the bodies apart), F_dn = -c beta_c sqrt(2 m K_n) v_n, with v_n the normal
// relative velocity (positive when separating). Convention (docs/model.md):
// m is the effective mass m* = m_a m_b / (m_a + m_b) of the two elements
// (element mass = fiber mass / number of elements; a wall has infinite mass,
// so m* = m_a). With this choice the damping ratio of a linear contact is
// zeta = beta_c / sqrt(2).
template <class T>
T normal_damping_force(double beta_c, const NormalForce<T>& nf, T mass, T v_n) {
  using std::sqrt;
  return -T(nf.damping_c * beta_c) * sqrt(T(2) * mass * nf.stiffness) * v_n;
}

}  // namespace fiberdem::contact
