#pragma once
// Geometry of the crossed-cylinder model (internal to fem_reference), shared
// by the dense-compliance solver (crossed_cylinders.cpp) and the distributed
// active-set solver (crossed_cylinders_mpi.cpp): the frame, the symmetry map
// S of the plan, the gap offset, and the graded mesh. See crossed_cylinders.md.
#include <deal.II/base/point.h>
#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <cmath>
#include <numbers>
#include <string>

#include "fiberdem_fem/crossed_cylinders.hpp"

namespace fiberdem::fem::crossed {

constexpr unsigned dim = 3;
constexpr dealii::types::boundary_id curved_id = 0;
constexpr dealii::types::boundary_id axial_plane_id = 1;
constexpr dealii::types::boundary_id sym_y_id = 2;  // y = 0, u_y = 0 (quarter model)
constexpr dealii::types::boundary_id sym_x_id = 3;  // x = 0, u_x = 0 (quarter model)
constexpr dealii::types::boundary_id end_id = 4;
constexpr dealii::types::manifold_id curved_manifold_id = 1;

// Stretch of the graded zone and of the candidate surface along the bisector
// (and 1/stretch across it): sqrt(a/b) of the Hertz ellipse, so that the zone
// has the shape of the patch and the area of the 90 deg circle.
inline double zone_stretch(double theta_rad) {
  if (std::abs(theta_rad - 0.5 * std::numbers::pi) < 1e-12) return 1.0;
  const auto h = hertz_crossed_cylinders_angle(1.0, 1.0, 0.0, theta_rad, 1e-4);
  return std::sqrt(h.semi_axis_a / h.semi_axis_b);
}

struct Geometry {
  explicit Geometry(const CrossedCylindersParameters& p)
      : r(p.radius),
        quarter(std::abs(p.crossing_angle_deg - 90.0) < 1e-9),
        theta(p.crossing_angle_deg * std::numbers::pi / 180.0),
        multiplicity(quarter ? 4.0 : 1.0),
        stretch(zone_stretch(theta)),
        mx(std::cos(0.5 * theta)),
        my(std::sin(0.5 * theta)) {}
  double r;
  bool quarter;         // 90 deg: quarter model
  double theta;         // crossing angle [rad]
  double multiplicity;  // 4 for the quarter model, 1 otherwise
  double stretch;       // zone_stretch(theta)
  double mx, my;        // unit bisector of the axes

  // Plan coordinates along / across the bisector of the axes.
  double along(const dealii::Point<dim>& p) const { return mx * p[0] + my * p[1]; }
  double across(const dealii::Point<dim>& p) const { return -my * p[0] + mx * p[1]; }
  // Distance from the contact point in the metric of the zone (the plan
  // stretched by zone_stretch along the bisector; z unscaled). 90 deg: |p|.
  double zone_distance(const dealii::Point<dim>& p, bool with_depth) const {
    const double d =
        quarter ? std::hypot(p[0], p[1]) : std::hypot(along(p) / stretch, across(p) * stretch);
    return with_depth ? std::hypot(d, p[2]) : d;
  }
  // z_A(P) + z_A(SP), z_A(P) = r - sqrt(r^2 - P_y^2): the gap at zero overlap
  // and zero displacement (the q of g = q - delta + u_z(P) + u_z(SP)).
  double gap_offset(const dealii::Point<dim>& p) const {
    const double sy = std::sin(theta) * p[0] - std::cos(theta) * p[1];
    return (r - std::sqrt(r * r - p[1] * p[1])) + (r - std::sqrt(std::max(r * r - sy * sy, 0.0)));
  }
  // The image point SP on A's (exact, circular) surface.
  dealii::Point<dim> image(const dealii::Point<dim>& p) const {
    const double c2 = std::cos(theta), s2 = std::sin(theta);
    const double sx = c2 * p[0] + s2 * p[1], sy = s2 * p[0] - c2 * p[1];
    return {sx, sy, r - std::sqrt(std::max(r * r - sy * sy, 0.0))};
  }
};

// The mesh of A (crossed_cylinders.md, "Mesh"): the coarse extruded section
// is built serially and copied into `tria` (a serial or a p4est
// triangulation), then refined in nested graded balls around the contact
// point. Only locally owned cells are flagged (all cells of a serial mesh).
void make_grid(const CrossedCylindersParameters& p, const Geometry& geo, unsigned refinement,
               dealii::Triangulation<dim>& tria);

// The result's mesh line: quarter or half model, graded levels, candidate
// contact nodes, element degree.
std::string mesh_description(const CrossedCylindersParameters& p, bool quarter, unsigned refinement,
                             std::size_t n_candidates);

// The finite-body check of a crossed-cylinder point (crossed_cylinders.md):
// F solves delta = delta_H(F) + c F, with the bulk compliance c = 2 (w(0) -
// w_hs(0)) of the modeled body under the unit-force Hertz pressure and w_hs
// its half-space value (Johnson 1985, Sec. 4.2); the patch is taken from
// Hertz at delta_H and iterated with F (4 passes). centre_displacement(h, p0)
// is the solver's w(0) under the pressure p0 sqrt(1 - u^2/a^2 - v^2/b^2) of
// the Hertz ellipse h: the only part the dense and distributed solvers do
// differently.
struct FiniteBodyHertz {
  double bulk_compliance = 0.0;  // c (m/N)
  double force = 0.0;            // F at the point's overlap (N)
};
template <class CentreDisplacement>
FiniteBodyHertz finite_body_hertz(double r, double e, double nu, double theta, double delta,
                                  const CentreDisplacement& centre_displacement) {
  double force = hertz_crossed_cylinders_angle(r, e, nu, theta, delta).force;
  double c = 0.0;
  for (int pass = 0; pass < 4; ++pass) {
    // Hertz geometry at the Hertz approach of the current force estimate.
    const auto h1 = hertz_crossed_cylinders_angle(r, e, nu, theta, delta);
    const double delta_h = delta * std::pow(force / h1.force, 2.0 / 3.0);
    const auto h = hertz_crossed_cylinders_angle(r, e, nu, theta, delta_h);
    const double p0 = 1.5 / (std::numbers::pi * h.semi_axis_a * h.semi_axis_b);
    const double w0 = centre_displacement(h, p0);
    const double e_star = e / (2 * (1 - nu * nu));
    const double w_hs = 0.5 * p0 * h.semi_axis_b * h.k_e / e_star;
    c = 2 * (w0 - w_hs);
    // Solve delta = delta_H(F) + c F for F (bisection; increasing for a << r).
    const auto dh = [&](double f) { return delta * std::pow(f / h1.force, 2.0 / 3.0); };
    double lo = 0, hi = 4 * h1.force;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (dh(mid) + c * mid < delta ? lo : hi) = mid;
    }
    force = 0.5 * (lo + hi);
  }
  return {c, force};
}

}  // namespace fiberdem::fem::crossed
