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

}  // namespace fiberdem::fem::crossed
