#pragma once
// A measured (or synthetic) normal force-overlap curve of one contact law, and
// the forward model that predicts it from the simulator's own law functions
// (dem/include/fiberdem/contact/normal_laws.hpp), templated on the scalar so
// Ceres' automatic differentiation goes through exactly that code.
#include <optional>
#include <string>
#include <vector>

#include "fiberdem/contact/normal_laws.hpp"

namespace fiberdem::calibration {

inline constexpr double pi = 3.14159265358979323846;

// Which law generated a curve.
enum class CurveLaw {
  skewed_cylinders,       // Eq. 19 at theta = pi/2, Eq. 21 otherwise (kappa enters)
  hemisphere_hemisphere,  // Eq. 16 (Hertz, no kappa): separates kappa from E_c
};

struct ForceCurve {
  std::string source;  // file name, for messages and reports
  CurveLaw law = CurveLaw::skewed_cylinders;
  double angle_rad = 0.5 * pi;           // acute angle between the axes (skewed only)
  std::optional<double> contact_length;  // L_c of Eqs. 20-21, needed when angle < 0.1 pi
  std::vector<double> overlap_m;
  std::vector<double> force_n;
  std::vector<double> force_std_n;  // empty: unweighted; else weights 1/sigma
  std::vector<int> lines;           // file line of each point (for messages)

  std::size_t size() const { return overlap_m.size(); }
  bool weighted() const { return !force_std_n.empty(); }
};

// Material and geometry shared by all curves of one fit.
struct ContactMaterial {
  double radius = 0.0;           // fiber radius r [m]
  double youngs = 0.0;           // E_c [Pa]
  double poisson = 0.3;          // nu [-]
  double alpha = 0.974;          // Hertz ellipticity correction, Eqs. 17, 19
  std::string validate() const;  // empty when valid
};

// Checks a curve (non-negative overlaps, positive sigmas, not all-zero forces,
// at least min_points points, angle in [0, 90] deg, L_c when the angle needs
// it) and returns "file:line: message" for the first problem, or empty.
std::string validate_curve(const ForceCurve& curve, std::size_t min_points);

// Reads a curve from CSV: columns overlap_m, force_N, optional force_std_N.
struct CurveResult {
  ForceCurve curve;
  std::string error;
  bool ok() const { return error.empty(); }
};
CurveResult load_force_curve(const std::string& path, CurveLaw law, double angle_rad,
                             std::optional<double> contact_length, std::size_t min_points);

// The points with overlap <= max_overlap (e.g. to stay in the small-overlap
// range of a law); lines are kept for messages.
ForceCurve truncate_curve(const ForceCurve& curve, double max_overlap);

// Forward model: predicted normal force at overlap delta for scaling constant
// kappa and modulus factor q (E_c = q * material.youngs). delta <= 0 gives 0
// (no contact; also keeps sqrt(0) out of the Jet derivatives).
template <class T>
T model_force(const ForceCurve& curve, const ContactMaterial& m, T kappa, T modulus_factor,
              double delta) {
  if (delta <= 0.0) return T(0.0);
  const T e_star = modulus_factor * contact::fiber_effective_modulus(m.youngs, m.poisson);
  const T r(m.radius);
  const T d(delta);
  if (curve.law == CurveLaw::hemisphere_hemisphere) {
    return contact::hemisphere_hemisphere(r, e_star, d).force;  // Eq. 16
  }
  if (curve.angle_rad == 0.5 * pi) {
    return contact::crossed_cylinders(r, e_star, d, kappa, m.alpha).force;  // Eq. 19
  }
  const T lc(curve.contact_length.value_or(0.0));
  return contact::skewed_cylinders(r, e_star, d, lc, T(curve.angle_rad), kappa, m.alpha)
      .force;  // Eq. 21
}

}  // namespace fiberdem::calibration
