// Frictionless contact of two identical crossed elastic cylinders (paper
// Fig. 5), small-strain linear elasticity, in the style of the deal.II
// tutorials: one class, run() -> make_grid, setup_system, assemble_system,
// solve (condensed contact problem), output_results.
//
// Geometry (frame of cylinder A): contact point at the origin, A's axis along
// x at height z = r, B's axis at angle theta in the plane z = -r. B is the
// image of A under the rotation R by pi about the bisector m of the two axes
// (m in the plane z = 0 at angle theta/2): R(x, y, z) = (S(x, y), -z), S the
// reflection of the plan across m. Identical bodies, identical materials and
// no friction make the solution R-symmetric, u_B(R X) = R u_A(X), so only A is
// meshed and B's deformed surface is the image of A's: both bodies deform.
// Gap at plan point P (small slope, measured along z as in Hertz theory):
//   g(P) = z_A(P) + z_A(SP) + u_z(X(P)) + u_z(X(SP)),  z_A(P) = r - sqrt(r^2 - P_y^2),
// X(P) the point of A's lower surface above P. Note the interface is a saddle,
// not the symmetry plane: one cylinder on a rigid flat would be wrong.
//
// Modeled part of A: the half below its axis, z in [0, r]; the axial plane
// z = r moves rigidly by (0, 0, -delta/2) (B's by +delta/2), so delta is the
// approach of the two axes = the DEM overlap. For theta = 90 deg the planes
// x = 0 and y = 0 are symmetry planes of both bodies (quarter model).
//
// Contact (Signorini at the Q2 surface nodes of a candidate zone): nodal forces
// f >= 0 on A (upward), gaps g = q + M f >= 0, f.g = 0, with
// M = (I + W) G, G = compliance of the candidate z-DoFs (one UMFPACK
// factorization, one back-substitution per candidate), W the interpolation
// of u_z at the image points SP. Solved by a primal-dual active-set method.
#include "fiberdem_fem/crossed_cylinders.hpp"

#include <deal.II/base/parallel.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "crossed_cylinders_geometry.hpp"
#include "fe_helpers.hpp"
#include "linear_elasticity.hpp"
#include "prm_helpers.hpp"
#include "signorini.hpp"

namespace fiberdem::fem {

using namespace dealii;

double hertz_crossed_cylinders(double r, double e, double nu, double delta) {
  return 2.0 / 3.0 * e / (1 - nu * nu) * std::sqrt(r) * std::pow(delta, 1.5);
}

// Johnson (1985), Sec. 4.2, with e^2 = m = 1 - b^2/a^2 and a along the smaller
// relative curvature A:  B/A = (E(m)/(1-m) - K(m)) / (K(m) - E(m)),
// delta = (p0 b / E*) K(m),  A = p0 b (K - E) / (E* m a^2),  F = (2/3) pi a b p0.
HertzEllipse hertz_crossed_cylinders_angle(double r, double e, double nu, double theta_rad,
                                           double delta) {
  const double e_star = e / (2 * (1 - nu * nu));
  const double s = std::sin(0.5 * theta_rad), c = std::cos(0.5 * theta_rad);
  const double curv_a = s * s / r, curv_b = c * c / r;  // along / across the bisector
  HertzEllipse h{};
  if (std::abs(curv_b - curv_a) <= 1e-12 * curv_b) {  // circle, R_e = 1 / (A + B) = r
    const double re = 1.0 / (curv_a + curv_b);
    h.semi_axis_a = h.semi_axis_b = std::sqrt(re * delta);
    h.force = 4.0 / 3.0 * e_star * std::sqrt(re) * std::pow(delta, 1.5);
    h.p0 = 1.5 * h.force / (std::numbers::pi * h.semi_axis_a * h.semi_axis_a);
    h.k_e = 0.5 * std::numbers::pi;
    return h;
  }
  const double ratio = curv_b / curv_a;
  auto kk = [](double m) { return std::comp_ellint_1(std::sqrt(m)); };
  auto ee = [](double m) { return std::comp_ellint_2(std::sqrt(m)); };
  auto ratio_of = [&](double m) { return (ee(m) / (1 - m) - kk(m)) / (kk(m) - ee(m)); };
  double lo = 1e-10, hi = 1 - 1e-14;  // ratio_of increases from 1 to infinity
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratio_of(mid) < ratio ? lo : hi) = mid;
  }
  const double m = 0.5 * (lo + hi), k = kk(m), ke = ee(m);
  const double a2 = delta * (k - ke) / (curv_a * m * k);
  h.semi_axis_a = std::sqrt(a2);
  h.semi_axis_b = h.semi_axis_a * std::sqrt(1 - m);
  h.p0 = curv_a * m * a2 * e_star / ((k - ke) * h.semi_axis_b);
  h.force = 2.0 / 3.0 * std::numbers::pi * h.semi_axis_a * h.semi_axis_b * h.p0;
  h.k_e = k;
  return h;
}

namespace {
using crossed::axial_plane_id;
using crossed::curved_id;
using crossed::dim;
using crossed::sym_x_id;
using crossed::sym_y_id;
using crossed::zone_stretch;

// The .prm entries (declared with their defaults and parsed by one list).
const auto entries = [](auto& v, CrossedCylindersParameters& p) {
  v.section("Geometry");
  v.entry("Radius", p.radius, "Cylinder radius r [m]");
  v.entry("Length", p.length, "Cylinder length [m]");
  v.entry("Crossing angle", p.crossing_angle_deg, "Angle between the two axes [deg], in [10, 90]");
  material_section(v, p.youngs_modulus, p.poisson_ratio,
                   "nu [-], in (-1, 0.5); Q2 elements do not lock up to 0.49");
  v.section("Mesh");
  v.entry("Axial cells", p.axial_cells, "Coarse cells along the modeled half length");
  v.entry("Contact refinements", p.contact_refinements,
          "Graded refinement levels at --refine 0 (+1 per level)");
  v.entry("Contact zone radius", p.contact_zone_radius,
          "Outer radius of the graded zone and of the candidate "
          "contact surface, in units of r (below 90 deg: "
          "ellipses stretched along the bisector like the "
          "Hertz patch, same area)");
  v.entry("Polynomial degree", p.fe_degree, "Degree of elements and mapping");
  v.section("Load");
  v.entry("Overlaps", p.overlaps,
          "Approach of the axes delta_n / r at which F_n is recorded, increasing");
  v.section("Contact");
  v.entry("Maximum active-set iterations", p.max_active_set_iterations,
          "Primal-dual active-set iterations per overlap");
  v.entry("Rigid partner", p.rigid_partner,
          "Verification mode: B rigid (Hertz with E/(1-nu^2) applies)");
  v.section("Output");
  v.entry("Write VTU", p.write_vtu,
          "Write crossed_cylinders_<angle>deg_refine<N>_<k>.vtu and a .pvd");
};
}  // namespace

std::string CrossedCylindersParameters::validate() const {
  if (!(radius > 0)) return broken_rule("Geometry/Radius", radius, "must be > 0");
  if (!(length >= 4 * radius)) return broken_rule("Geometry/Length", length, "must be >= 4 Radius");
  if (!(crossing_angle_deg >= 10 && crossing_angle_deg <= 90))
    return broken_rule("Geometry/Crossing angle", crossing_angle_deg,
                       "must be in [10, 90] deg (near-parallel contacts need a longer zone)");
  if (!(youngs_modulus > 0))
    return broken_rule("Material/Young's modulus", youngs_modulus, "must be > 0");
  if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
    return broken_rule("Material/Poisson's ratio", poisson_ratio, "must be in (-1, 0.5)");
  if (axial_cells < 2) return broken_rule("Mesh/Axial cells", axial_cells, "must be >= 2");
  if (contact_refinements > 10)
    return broken_rule("Mesh/Contact refinements", contact_refinements, "must be <= 10");
  if (!(contact_zone_radius > 0.1 && contact_zone_radius <= 1.0))
    return broken_rule("Mesh/Contact zone radius", contact_zone_radius, "must be in (0.1, 1]");
  if (fe_degree < 1 || fe_degree > 3)
    return broken_rule("Mesh/Polynomial degree", fe_degree, "must be in [1, 3]");
  if (overlaps.empty()) return "Load/Overlaps: must not be empty";
  for (std::size_t i = 0; i < overlaps.size(); ++i)
    if (!(overlaps[i] > (i ? overlaps[i - 1] : 0.0)) || overlaps[i] > 0.3)
      return broken_rule("Load/Overlaps", overlaps[i], "must be increasing, in (0, 0.3]");
  // The candidate zone (an ellipse stretched like the Hertz patch, see
  // zone_stretch) must hold the largest patch: sqrt(a b) = sqrt(r delta / sin theta).
  const double theta = crossing_angle_deg * std::numbers::pi / 180.0;
  if (std::sqrt(overlaps.back() / std::sin(theta)) * 1.25 > contact_zone_radius)
    return broken_rule(
        "Mesh/Contact zone radius", contact_zone_radius,
        "must be >= 1.25 sqrt(max overlap / (r sin theta)) to hold the contact patch");
  if (contact_zone_radius * radius * zone_stretch(theta) > 0.45 * length)
    return broken_rule("Geometry/Length", length,
                       "too short for the contact zone along the bisector at this crossing angle");
  if (max_active_set_iterations < 1)
    return broken_rule("Contact/Maximum active-set iterations", max_active_set_iterations,
                       "must be >= 1");
  return {};
}

ParameterList CrossedCylindersParameters::as_list() const {
  const std::string ov = format_doubles(overlaps);
  ParameterList l{{"radius", format_double(radius) + " m"},
                  {"length", format_double(length) + " m"},
                  {"crossing_angle", format_double(crossing_angle_deg) + " deg"},
                  {"youngs_modulus", format_double(youngs_modulus) + " Pa"},
                  {"poisson_ratio", format_double(poisson_ratio)},
                  {"axial_cells", std::to_string(axial_cells)},
                  {"contact_refinements_refine0", std::to_string(contact_refinements)},
                  {"contact_zone_radius", format_double(contact_zone_radius) + " r"},
                  {"fe_degree", std::to_string(fe_degree)},
                  {"overlaps", ov + " (delta_n / r)"},
                  {"friction", "none"},
                  {"rigid_partner", rigid_partner ? "true (verification mode)" : "false"},
                  {"kinematics", "small strain, gap along the common normal z (Hertz-type)"},
                  {"loading", "axial plane of each cylinder moves rigidly by delta/2"}};
  if (distributed)
    l.push_back({"contact_solver",
                 "distributed primal-dual active set (p4est, Trilinos AMG-CG), gap rows on one "
                 "side of the bisector, no compliance matrix"});
  return l;
}

CrossedCylindersParameters read_crossed_cylinders_parameters(const std::string& prm_file) {
  return read_parameters<CrossedCylindersParameters>(prm_file, entries);
}

std::string default_crossed_cylinders_prm() {
  return default_parameters_text<CrossedCylindersParameters>(entries);
}

namespace {

class CrossedCylindersProblem {
 public:
  CrossedCylindersProblem(const CrossedCylindersParameters& p, unsigned refinement,
                          std::string out_dir);
  CrossedCylindersResult run();

 private:
  void make_grid();
  void setup_system();
  void assemble_system();
  void find_contact_candidates();
  void compute_compliance();
  bool solve(double delta, CrossedCylindersPoint& point);  // active-set LCP
  void finite_body_check(CrossedCylindersPoint& point) const;
  void output_results(unsigned step, double delta);

  // Plan coordinates along / across the bisector of the axes.
  double along(const Point<dim>& p) const { return mx_ * p[0] + my_ * p[1]; }
  double across(const Point<dim>& p) const { return -my_ * p[0] + mx_ * p[1]; }
  // Distance from the contact point in the metric of the zone (the plan
  // stretched by zone_stretch along the bisector; z unscaled). 90 deg: |p|.
  double zone_distance(const Point<dim>& p, bool with_depth) const {
    const double d =
        quarter_ ? std::hypot(p[0], p[1]) : std::hypot(along(p) / stretch_, across(p) * stretch_);
    return with_depth ? std::hypot(d, p[2]) : d;
  }

  struct Candidate {
    types::global_dof_index dof;  // z-DoF of a surface node
    Point<dim> position;
    double area;                                     // tributary area int N_i dA
    std::vector<std::pair<unsigned, double>> image;  // candidate index, weight
  };

  // Face quadrature of the candidate surface, for the prescribed Hertz
  // pressure of finite_body_check: plan position, projected JxW, and the
  // weights N_i(x_q) of the candidates (hanging nodes resolved).
  struct LoadPoint {
    Point<dim> x;
    double jxw;
    std::vector<std::pair<unsigned, double>> shape;
  };

  CrossedCylindersParameters params_;
  unsigned refinement_;
  std::string out_dir_;
  bool quarter_;
  double theta_;
  double multiplicity_;  // 4 for the quarter model, 1 otherwise
  double stretch_;       // zone_stretch(theta)
  double mx_, my_;       // unit bisector of the axes
  unsigned centre_ = 0;  // candidate at the contact point
  std::vector<LoadPoint> load_points_;

  Triangulation<dim> triangulation_;
  FESystem<dim> fe_;
  MappingQCache<dim> mapping_;
  DoFHandler<dim> dof_handler_;
  AffineConstraints<double> constraints_;  // homogeneous: Dirichlet moves rigidly
  SparsityPattern sparsity_;
  SparseMatrix<double> stiffness_;
  SparseDirectUMFPACK direct_;
  std::vector<Candidate> candidates_;
  FullMatrix<double> compliance_;  // G
  Vector<double> forces_;          // nodal contact forces of the last solve
  Vector<double> solution_;
  double min_cell_size_ = 0.0;
  std::vector<std::pair<double, std::string>> pvd_records_;
};

CrossedCylindersProblem::CrossedCylindersProblem(const CrossedCylindersParameters& p,
                                                 unsigned refinement, std::string out_dir)
    : params_(p),
      refinement_(refinement),
      out_dir_(std::move(out_dir)),
      quarter_(std::abs(p.crossing_angle_deg - 90.0) < 1e-9),
      theta_(p.crossing_angle_deg * std::numbers::pi / 180.0),
      multiplicity_(quarter_ ? 4.0 : 1.0),
      stretch_(zone_stretch(theta_)),
      mx_(std::cos(0.5 * theta_)),
      my_(std::sin(0.5 * theta_)),
      fe_(FE_Q<dim>(p.fe_degree), dim),
      mapping_(p.fe_degree),
      dof_handler_(triangulation_) {}

// The graded mesh (crossed_cylinders_geometry.cpp).
void CrossedCylindersProblem::make_grid() {
  crossed::make_grid(params_, crossed::Geometry(params_), refinement_, triangulation_);
  min_cell_size_ = GridTools::minimal_cell_diameter(triangulation_);
}

void CrossedCylindersProblem::setup_system() {
  mapping_.initialize(MappingQ<dim>(params_.fe_degree), triangulation_);
  dof_handler_.distribute_dofs(fe_);
  constraints_.clear();
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  // The axial plane moves rigidly (all components): it also fixes the rigid
  // modes of the half model. (A sliding plane changes F by < 1 % for
  // delta/r <= 0.01 and by -10 % at 0.2 on the 90 deg refine-0 mesh.)
  VectorTools::interpolate_boundary_values(mapping_, dof_handler_, axial_plane_id,
                                           Functions::ZeroFunction<dim>(dim), constraints_);
  if (quarter_) {
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, sym_y_id,
                                             Functions::ZeroFunction<dim>(dim), constraints_,
                                             fe_.component_mask(FEValuesExtractors::Scalar(1)));
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, sym_x_id,
                                             Functions::ZeroFunction<dim>(dim), constraints_,
                                             fe_.component_mask(FEValuesExtractors::Scalar(0)));
  }
  close_and_size_system(dof_handler_, constraints_, sparsity_, stiffness_);
  solution_.reinit(dof_handler_.n_dofs());
  forces_.reinit(dof_handler_.n_dofs());
}

// Small-strain elasticity (linear_elasticity.hpp).
void CrossedCylindersProblem::assemble_system() {
  assemble_linear_elastic_stiffness(mapping_, dof_handler_, params_.fe_degree,
                                    params_.youngs_modulus, params_.poisson_ratio, constraints_,
                                    stiffness_);
  direct_.initialize(stiffness_);
}

// Candidate nodes: unconstrained z-DoFs of curved faces inside the zone. For
// each, the tributary area and the interpolation weights of u_z at its image.
void CrossedCylindersProblem::find_contact_candidates() {
  const double r = params_.radius;
  const double zone = params_.contact_zone_radius * r;
  const QGauss<dim - 1> qf(params_.fe_degree + 1);
  FEFaceValues<dim> fv(mapping_, fe_, qf, update_values | update_JxW_values);
  std::map<types::global_dof_index, unsigned> index;
  const std::vector<Point<dim>> support = [&] {
    std::map<types::global_dof_index, Point<dim>> m;
    DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, m);
    std::vector<Point<dim>> v(dof_handler_.n_dofs());
    for (const auto& [d, p] : m) v[d] = p;
    return v;
  }();
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != curved_id) continue;
      const Point<dim> c = cell->face(f)->center();
      if (zone_distance(c, false) > zone) continue;
      cell->get_dof_indices(dofs);
      fv.reinit(cell, f);
      for (unsigned i = 0; i < dofs.size(); ++i) {
        if (fe_.system_to_component_index(i).first != 2) continue;
        if (!fe_.has_support_on_face(i, f) || constraints_.is_constrained(dofs[i])) continue;
        const Point<dim>& x = support[dofs[i]];
        if (zone_distance(x, false) > zone) continue;
        double a = 0.0;
        for (unsigned q = 0; q < qf.size(); ++q) a += fv.shape_value(i, q) * fv.JxW(q);
        auto [it, inserted] = index.emplace(dofs[i], static_cast<unsigned>(candidates_.size()));
        if (inserted) candidates_.push_back({dofs[i], support[dofs[i]], 0.0, {}});
        candidates_[it->second].area += a;
      }
    }
  // Image points SP on A's surface, nudged towards the axis so the point search
  // finds them inside the discrete (Q2) surface.
  const double c2 = std::cos(theta_), s2 = std::sin(theta_);
  for (auto& cand : candidates_) {
    const Point<dim>& p = cand.position;
    const double sx = c2 * p[0] + s2 * p[1], sy = s2 * p[0] - c2 * p[1];
    const double sz = r - std::sqrt(std::max(r * r - sy * sy, 0.0));
    Point<dim> img(sx, sy, sz);
    const Tensor<1, dim> to_axis = Point<dim>(sx, 0, r) - img;
    // Nudge towards the axis until the point search finds the point inside
    // the discrete (Q2) surface, which lies up to ~3e-4 r inside the circle on
    // the coarsest faces; then snap the reference point back onto the curved
    // face so that only the face's nodes carry weight.
    std::pair<DoFHandler<dim>::active_cell_iterator, Point<dim>> found{dof_handler_.end(), {}};
    for (const double nudge : {1e-6, 1e-5, 1e-4, 1e-3}) {
      try {
        found = GridTools::find_active_cell_around_point(mapping_, dof_handler_,
                                                         img + nudge * to_axis, {}, 1e-6);
      } catch (const std::exception&) {
        found.first = dof_handler_.end();
      }
      if (found.first != dof_handler_.end()) break;
    }
    auto [cell, unit] = found;
    if (cell == dof_handler_.end())
      throw std::runtime_error("image point (" + format_double(img[0]) + ", " +
                               format_double(img[1]) + ", " + format_double(img[2]) +
                               ") not found in the mesh");
    double best = 1e9;
    unsigned best_face = 0;
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == curved_id) {
        const double d = std::abs(unit[f / 2] - (f % 2));
        if (d < best) best = d, best_face = f;
      }
    if (best > 0.5) throw std::runtime_error("image point not next to the curved surface");
    unit[best_face / 2] = best_face % 2;
    std::vector<types::global_dof_index> cdofs(fe_.n_dofs_per_cell());
    cell->get_dof_indices(cdofs);
    for (unsigned i = 0; i < cdofs.size(); ++i) {
      if (fe_.system_to_component_index(i).first != 2) continue;
      const double w = fe_.shape_value(i, unit);
      if (std::abs(w) < 1e-14) continue;
      // The image depends on DoFs outside the candidate set only where the
      // zone boundary is crossed; there u_z is taken as part of the set if it
      // is a candidate, else through constraints (hanging nodes) or dropped.
      const auto add = [&](types::global_dof_index d, double weight) {
        const auto it = index.find(d);
        if (it != index.end()) cand.image.emplace_back(it->second, weight);
      };
      if (constraints_.is_constrained(cdofs[i])) {
        if (const auto* line = constraints_.get_constraint_entries(cdofs[i]))
          for (const auto& [d, v] : *line) add(d, w * v);
      } else {
        add(cdofs[i], w);
      }
    }
  }
  // The candidate at the contact point, and the face quadrature (high order:
  // the Hertz pressure has a square-root edge) for finite_body_check.
  double best_centre = 1e9;
  for (unsigned k = 0; k < candidates_.size(); ++k) {
    const double d = candidates_[k].position.norm();
    if (d < best_centre) best_centre = d, centre_ = k;
  }
  if (best_centre > 1e-9 * r) throw std::runtime_error("no candidate node at the contact point");
  const QGauss<dim - 1> qload(2 * params_.fe_degree + 4);
  FEFaceValues<dim> fl(
      mapping_, fe_, qload,
      update_values | update_JxW_values | update_normal_vectors | update_quadrature_points);
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != curved_id) continue;
      if (zone_distance(cell->face(f)->center(), false) > zone) continue;
      cell->get_dof_indices(dofs);
      fl.reinit(cell, f);
      for (unsigned q = 0; q < qload.size(); ++q) {
        LoadPoint lp{fl.quadrature_point(q), fl.JxW(q) * std::abs(fl.normal_vector(q)[2]), {}};
        for (unsigned i = 0; i < dofs.size(); ++i) {
          if (fe_.system_to_component_index(i).first != 2 || !fe_.has_support_on_face(i, f))
            continue;
          const double w = fl.shape_value(i, q);
          const auto add = [&](types::global_dof_index d, double weight) {
            if (const auto it = index.find(d); it != index.end())
              lp.shape.emplace_back(it->second, weight);
          };
          if (constraints_.is_constrained(dofs[i])) {
            if (const auto* line = constraints_.get_constraint_entries(dofs[i]))
              for (const auto& [d, v] : *line) add(d, w * v);
          } else {
            add(dofs[i], w);
          }
        }
        load_points_.push_back(std::move(lp));
      }
    }
}

void debug_weights(const std::vector<std::vector<std::pair<unsigned, double>>>& imgs) {
  double lo = 1e9, hi = -1e9;
  for (const auto& im : imgs) {
    double sum = 0;
    for (const auto& [k, w] : im) sum += w;
    lo = std::min(lo, sum);
    hi = std::max(hi, sum);
  }
  std::cerr << "image weight sums in [" << lo << ", " << hi << "] over " << imgs.size() << "\n";
}

// G(:, j) = z-DoFs of the candidates of K^-1 e_j: one back-substitution each,
// the dominant cost (~90 % of a run). Columns are independent and the UMFPACK
// factors are only read (solve() is const): split them over deal.II's threads
// (DEAL_II_NUM_THREADS limits them).
void CrossedCylindersProblem::compute_compliance() {
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  compliance_.reinit(nc, nc);
  parallel::apply_to_subranges(
      0u, nc,
      [&](const unsigned begin, const unsigned end) {
        Vector<double> rhs(dof_handler_.n_dofs());
        for (unsigned j = begin; j < end; ++j) {
          rhs = 0;
          rhs(candidates_[j].dof) = 1.0;
          direct_.solve(rhs);
          for (unsigned i = 0; i < nc; ++i) compliance_(i, j) = rhs(candidates_[i].dof);
        }
      },
      8);
}

// Primal-dual active set for f >= 0, g = q + M f >= 0, f g = 0 with
// q_i = h_i - delta (the rigid motion -delta/2 of each body) and M = (I + W) G.
bool CrossedCylindersProblem::solve(double delta, CrossedCylindersPoint& point) {
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  const double r = params_.radius;
  FullMatrix<double> m(nc, nc);
  Vector<double> q(nc);
  const double c2 = std::cos(theta_), s2 = std::sin(theta_);
  for (unsigned i = 0; i < nc; ++i) {
    const Point<dim>& p = candidates_[i].position;
    const double sy = s2 * p[0] - c2 * p[1];
    q(i) = (r - std::sqrt(r * r - p[1] * p[1])) + (r - std::sqrt(std::max(r * r - sy * sy, 0.0))) -
           delta;
    for (unsigned j = 0; j < nc; ++j) m(i, j) = compliance_(i, j);
    if (!params_.rigid_partner)
      for (const auto& [k, w] : candidates_[i].image)
        for (unsigned j = 0; j < nc; ++j) m(i, j) += w * compliance_(k, j);
  }
  // The continuous operator is symmetric (the image map is an involution and
  // preserves area); the discrete M is not, only because the nodes are not
  // mapped onto nodes. Use its symmetric part: PDAS and PGS below need it.
  for (unsigned i = 0; i < nc; ++i)
    for (unsigned j = 0; j < i; ++j) m(i, j) = m(j, i) = 0.5 * (m(i, j) + m(j, i));
  const SignoriniSolution sol = solve_signorini(m, q, params_.max_active_set_iterations);
  const Vector<double>& f = sol.f;
  const Vector<double>& g = sol.g;
  const unsigned it = sol.iterations;
  const bool converged = sol.converged;
  double force = 0, area = 0, ext_m = 0, ext_p = 0, pen = 0;
  for (unsigned i = 0; i < nc; ++i) {
    force += f(i);
    pen = std::max(pen, -g(i));
    if (f(i) > 0) {
      const Point<dim>& p = candidates_[i].position;
      area += candidates_[i].area;
      // The quarter model holds one quadrant: its mirror images (+-x, +-y)
      // are in contact too, so the extents are those of |x|, |y|.
      const Point<dim> pa = quarter_ ? Point<dim>(std::abs(p[0]), std::abs(p[1]), p[2]) : p;
      const Point<dim> pb = quarter_ ? Point<dim>(-std::abs(p[0]), std::abs(p[1]), p[2]) : p;
      ext_m = std::max({ext_m, std::abs(along(pa)), std::abs(along(pb))});
      ext_p = std::max({ext_p, std::abs(across(pa)), std::abs(across(pb))});
    }
  }
  point = {delta, multiplicity_ * force, multiplicity_ * area, ext_m, ext_p, pen, it, 0.0, 0.0};
  forces_ = 0;
  for (unsigned i = 0; i < nc; ++i) forces_(candidates_[i].dof) = f(i);
  return converged;
}

// Finite-body check. Hertz's delta is the approach of points far away in two
// half-spaces; here delta is the approach of the axial planes at depth r. For
// a small patch the difference is linear in F: delta = delta_H(F) + C F, with
// C = 2 (w(0) - w_hs(0)) / F, w(0) the centre displacement of A (relative to
// its axial plane) under the Hertz pressure p0 sqrt(1 - u^2/a^2 - v^2/b^2)
// computed with the compliance G (no contact), w_hs(0) = delta_H / 2 the same
// in a half-space (Johnson 1985, Sec. 4.2: p0 b K(e) / (2 E*)). The patch size
// is taken from Hertz at delta_H and iterated with F. Valid while a << r.
void CrossedCylindersProblem::finite_body_check(CrossedCylindersPoint& point) const {
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  // w(0) from the compliance G under the nodal loads of the pressure on the
  // modeled part of A.
  const auto w_centre = [&](const HertzEllipse& h, double p0) {
    Vector<double> load(nc);
    for (const auto& lp : load_points_) {
      const double u = along(lp.x) / h.semi_axis_a, v = across(lp.x) / h.semi_axis_b;
      const double rho2 = u * u + v * v;
      if (rho2 >= 1) continue;
      const double p = p0 * std::sqrt(1 - rho2) * lp.jxw;
      for (const auto& [k, w] : lp.shape) load(k) += w * p;
    }
    double w0 = 0;
    for (unsigned j = 0; j < nc; ++j) w0 += compliance_(centre_, j) * load(j);
    return w0;
  };
  const auto fb =
      crossed::finite_body_hertz(params_.radius, params_.youngs_modulus, params_.poisson_ratio,
                                 theta_, point.overlap, w_centre);
  point.bulk_compliance = fb.bulk_compliance;
  point.hertz_finite_body = fb.force;
}

void CrossedCylindersProblem::output_results(unsigned step, double delta) {
  if (out_dir_.empty() || !params_.write_vtu) return;
  solution_ = forces_;
  direct_.solve(solution_);
  constraints_.distribute(solution_);
  std::vector<bool> zdofs(dof_handler_.n_dofs(), false);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    std::vector<types::global_dof_index> d(fe_.n_dofs_per_cell());
    cell->get_dof_indices(d);
    for (unsigned i = 0; i < d.size(); ++i)
      if (fe_.system_to_component_index(i).first == 2) zdofs[d[i]] = true;
  }
  for (unsigned i = 0; i < solution_.size(); ++i)
    if (zdofs[i]) solution_(i) -= 0.5 * delta;
  DataOut<dim> data_out;
  data_out.attach_dof_handler(dof_handler_);
  add_vector_field(data_out, solution_, "displacement");
  add_vector_field(data_out, forces_, "contact_force");
  data_out.build_patches(mapping_, params_.fe_degree);
  const std::string stem = "crossed_cylinders_" + format_double(params_.crossing_angle_deg) +
                           "deg_refine" + std::to_string(refinement_);
  write_vtu_step(data_out, out_dir_, stem, step, delta, pvd_records_);
}

CrossedCylindersResult CrossedCylindersProblem::run() {
  Timer timer;
  CrossedCylindersResult res;
  res.refinement = refinement_;
  make_grid();
  setup_system();
  assemble_system();
  find_contact_candidates();
  res.setup_time_s = timer.wall_time();
  compute_compliance();
  res.compliance_time_s = timer.wall_time() - res.setup_time_s;
  if (params_.verbose) {
    std::vector<std::vector<std::pair<unsigned, double>>> imgs;
    for (const auto& c : candidates_) imgs.push_back(c.image);
    debug_weights(imgs);
  }
  res.n_cells = triangulation_.n_active_cells();
  res.n_dofs = dof_handler_.n_dofs();
  res.n_candidates = static_cast<unsigned>(candidates_.size());
  res.min_cell_size = min_cell_size_;
  res.mesh = crossed::mesh_description(params_, quarter_, refinement_, candidates_.size());
  unsigned step = 0;
  for (const double ov : params_.overlaps) {
    CrossedCylindersPoint pt{};
    const bool ok = solve(ov * params_.radius, pt);
    finite_body_check(pt);
    res.points.push_back(pt);
    output_results(step++, ov * params_.radius);
    if (!ok) {
      res.finish(false, "active set did not settle at delta/r = " + format_double(ov),
                 timer.wall_time());
      return res;
    }
  }
  res.finish(true, "active set converged at all overlaps", timer.wall_time());
  res.contact_time_s = res.wall_time_s - res.setup_time_s - res.compliance_time_s;
  return res;
}

}  // namespace

CrossedCylindersResult run_crossed_cylinders(const CrossedCylindersParameters& params,
                                             unsigned refinement, const std::string& out_dir) {
  if (const auto msg = params.validate(); !msg.empty())
    return refused_run<CrossedCylindersResult>(msg);
  CrossedCylindersProblem problem(params, refinement, out_dir);
  return problem.run();
}

CsvTable crossed_cylinders_table(const CrossedCylindersParameters& params,
                                 const CrossedCylindersResult& result) {
  CsvTable t;
  t.comments.push_back(
      "fiberdem-fem crossed-cylinders: two identical elastic cylinders, "
      "frictionless, R-symmetric reduction (both bodies deform)");
  add_run_comments(t, params.as_list(), result);
  t.comments.push_back(
      "hertz_N = (2/3) E/(1-nu^2) sqrt(r) delta^1.5 (90 deg formula, "
      "delta as Hertz's approach of distant points); hertz_angle_N = Hertz for "
      "the elliptical contact at this angle (Johnson 4.2); patch_area_m2 = area "
      "with positive nodal force; patch_extent_* = half extents along / across "
      "the bisector of the axes; bulk_compliance_m_per_N = C in "
      "delta = delta_Hertz(F) + C F (finite body: axial planes at depth r, "
      "from a prescribed-Hertz-pressure solve, no contact); "
      "hertz_finite_body_N = F solving that equation");
  t.header = {"overlap_m",
              "force_N",
              "hertz_N",
              "hertz_angle_N",
              "patch_area_m2",
              "patch_extent_bisector_m",
              "patch_extent_cross_m",
              "max_penetration_m",
              "bulk_compliance_m_per_N",
              "hertz_finite_body_N"};
  const double theta = params.crossing_angle_deg * std::numbers::pi / 180.0;
  for (const auto& p : result.points)
    t.rows.push_back({p.overlap, p.force,
                      hertz_crossed_cylinders(params.radius, params.youngs_modulus,
                                              params.poisson_ratio, p.overlap),
                      hertz_crossed_cylinders_angle(params.radius, params.youngs_modulus,
                                                    params.poisson_ratio, theta, p.overlap)
                          .force,
                      p.patch_area, p.patch_radius_x, p.patch_radius_y, p.max_penetration,
                      p.bulk_compliance, p.hertz_finite_body});
  return t;
}

std::string crossed_cylinders_summary_json(const CrossedCylindersParameters& params,
                                           const CrossedCylindersResult& result) {
  std::ostringstream s;
  open_summary_json(s, "crossed-cylinders", result);
  s << ",\n  \"crossing_angle_deg\": " << format_double(params.crossing_angle_deg);
  summary_json_mesh(s, result);
  summary_json_phases(s, result);
  if (params.distributed)
    s << ",\n  \"contact_solver\": \"distributed\",\n  \"mpi_ranks\": " << result.n_ranks
      << ",\n  \"cg_iterations\": " << result.linear_iterations
      << ",\n  \"amg_setup_time_s\": " << format_double(result.amg_setup_time_s);
  open_summary_json_points(s);
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const auto& p = result.points[i];
    const double h = hertz_crossed_cylinders(params.radius, params.youngs_modulus,
                                             params.poisson_ratio, p.overlap);
    s << (i ? "," : "") << "\n    {\"overlap_m\": " << format_double(p.overlap)
      << ", \"force_N\": " << format_double(p.force) << ", \"hertz_N\": " << format_double(h)
      << ", \"force_over_hertz\": " << format_double(p.force / h)
      << ", \"patch_area_m2\": " << format_double(p.patch_area)
      << ", \"max_penetration_m\": " << format_double(p.max_penetration)
      << ", \"force_over_hertz_finite_body\": " << format_double(p.force / p.hertz_finite_body)
      << ", \"bulk_compliance_m_per_N\": " << format_double(p.bulk_compliance)
      << ", \"active_set_iterations\": " << p.iterations << "}";
  }
  close_summary_json(s);
  return s.str();
}

}  // namespace fiberdem::fem
