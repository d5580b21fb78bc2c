// The crossed-cylinder mesh, shared by the dense and the distributed solver.
#include "crossed_cylinders_geometry.hpp"

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <vector>

#include "fe_helpers.hpp"

namespace fiberdem::fem::crossed {

using namespace dealii;

// Cross-section of the lower half of A (quarter disk for theta = 90 deg, half
// disk otherwise) extruded along the axis, then refined in nested balls around
// the contact point with radii graded geometrically from the zone radius to
// 0.05 r: more levels (--refine) make every ring finer, not only the centre.
// For theta < 90 deg the "balls" are ellipsoids stretched along the bisector
// like the Hertz patch (zone_distance), with the same plan area.
void make_grid(const CrossedCylindersParameters& params, const Geometry& geo, unsigned refinement,
               Triangulation<dim>& tria) {
  const double r = params.radius;
  Triangulation<2> section;
  if (geo.quarter)
    GridGenerator::quarter_hyper_ball(section, Point<2>(), r);
  else
    GridGenerator::half_hyper_ball(section, Point<2>(), r);
  bool flip = false;  // half_hyper_ball must be a >= 0; rotate by pi if not
  for (const auto& v : section.get_vertices()) flip = flip || v[0] < -1e-12 * r;
  Triangulation<2> flat;
  GridGenerator::flatten_triangulation(section, flat);
  const double half = 0.5 * params.length;
  std::vector<double> slices;
  const unsigned n = params.axial_cells;
  for (unsigned i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    slices.push_back(geo.quarter ? half * t : half * (2 * t - 1));
  }
  Triangulation<dim> coarse;
  GridGenerator::extrude_triangulation(flat, slices, coarse);
  // (a, b, s) -> (x, y, z) = (s, b, r - a): orientation preserving.
  GridTools::transform(
      [&](const Point<dim>& p) {
        const double a = flip ? -p[0] : p[0];
        const double b = flip ? -p[1] : p[1];
        return Point<dim>(p[2], b, r - a);
      },
      coarse);
  const double tol = 1e-8 * r;
  for (const auto& cell : coarse.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      bool on_circle = true;
      for (const auto v : face->vertex_indices()) {
        const Point<dim>& x = face->vertex(v);
        on_circle = on_circle && std::abs(std::hypot(x[1], x[2] - r) - r) < 1e-6 * r;
      }
      const Point<dim> c = face->center();
      if (std::abs(c[2] - r) < tol)
        face->set_boundary_id(axial_plane_id);
      else if (geo.quarter && std::abs(c[1]) < tol)
        face->set_boundary_id(sym_y_id);
      else if (geo.quarter && std::abs(c[0]) < tol)
        face->set_boundary_id(sym_x_id);
      else if (std::abs(std::abs(c[0]) - half) < tol)
        face->set_boundary_id(end_id);
      else if (on_circle) {
        face->set_boundary_id(curved_id);
        face->set_all_manifold_ids(curved_manifold_id);
      }
    }
  tria.copy_triangulation(coarse);
  tria.set_manifold(curved_manifold_id,
                    CylindricalManifold<dim>(Tensor<1, dim>({1., 0., 0.}), Point<dim>(0, 0, r)));
  refine_graded(tria, params.contact_refinements + refinement, params.contact_zone_radius * r,
                0.05 * r, [&](const auto& cell, double radius) {
                  const double reach = 0.5 * cell->diameter() * geo.stretch;
                  return cell->is_locally_owned() &&
                         geo.zone_distance(cell->center(), true) - reach < radius;
                });
}

std::string mesh_description(const CrossedCylindersParameters& p, bool quarter, unsigned refinement,
                             std::size_t n_candidates) {
  return std::string(quarter ? "quarter" : "half") + " cylinder below the axis, " +
         std::to_string(p.contact_refinements + refinement) + " graded contact levels, " +
         std::to_string(n_candidates) + " candidate contact nodes, Q" + std::to_string(p.fe_degree);
}

}  // namespace fiberdem::fem::crossed
