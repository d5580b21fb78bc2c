// Frictionless contact of two identical parallel elastic cylinders, plane
// strain, small-strain linear elasticity (deal.II tutorial style: one class,
// make_grid, setup_system, assemble_system, contact solve).
//
// Reduction: identical bodies, no friction -> the interface is the mid-plane
// y = 0 and stays flat, so one cylinder on a rigid frictionless flat is exact
// (unlike crossed cylinders, whose interface is a saddle). The vertical plane
// x = 0 through both axes is a symmetry plane (u_x = 0). Modeled: the quarter
// disc below the axis, x >= 0, centre (0, r), contact point at the origin.
//
// Loading: the diametral plane y = r (through the axis) moves rigidly by
// (0, -delta/2): delta is the approach of the two axes, measured at the axes
// with the whole diameter held rigid (the same BC as the 3D crossed-cylinder
// model). In 2D the approach of two points depends logarithmically on their
// distance from the contact, so this choice enters F'(delta) through the
// constant of the log term (see parallel_cylinders.md).
//
// Contact: Signorini at the Q2 surface y-DoFs of the candidate zone x <= zone r:
// nodal forces f >= 0 (upwards on the disc), gaps g = y0 - delta/2 + G f >= 0,
// f g = 0, G the compliance of the candidate y-DoFs (one UMFPACK factorization,
// one back-substitution per candidate). Primal-dual active set, projected
// Gauss-Seidel if it cycles. F' = 2 sum f (the half model).
#include "fiberdem_fem/parallel_cylinders.hpp"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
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
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "fe_helpers.hpp"
#include "linear_elasticity.hpp"
#include "prm_helpers.hpp"
#include "signorini.hpp"

namespace fiberdem::fem {

using namespace dealii;

double hertz_2d_half_width(double r, double e, double nu, double force_per_length) {
  const double r_eff = 0.5 * r;                   // 1/R = 1/r + 1/r
  const double e_star = e / (2 * (1 - nu * nu));  // 1/E* = (1-nu^2)/E + (1-nu^2)/E
  return std::sqrt(4 * force_per_length * r_eff / (std::numbers::pi * e_star));
}

double eq18_force_per_length(double r, double e, double nu, double contact_length, double kappa,
                             double delta) {
  const double b = std::sqrt(2 * r * delta);
  return kappa * std::numbers::pi * e / (1 - nu * nu) * delta /
         (2 * (1.8864 + std::log(contact_length / (2 * b))));
}

namespace {
constexpr unsigned dim = 2;
constexpr types::boundary_id curved_id = 0;
constexpr types::boundary_id axial_plane_id = 1;
constexpr types::boundary_id sym_x_id = 2;
constexpr types::manifold_id curved_manifold_id = 1;

// The .prm entries (declared with their defaults and parsed by one list).
const auto entries = [](auto& v, ParallelCylindersParameters& p) {
  v.section("Geometry");
  v.entry("Radius", p.radius, "Cylinder radius r [m]");
  v.entry("Eq. 18 contact length", p.eq18_contact_length,
          "L_c of the Eq. 18 comparison columns [m]");
  v.entry("Eq. 18 kappa", p.eq18_kappa, "kappa of the eq18_force_per_length column");
  material_section(v, p.youngs_modulus, p.poisson_ratio);
  v.section("Mesh");
  v.entry("Global refinements", p.global_refinements,
          "Uniform refinements of the 3-cell quarter disc");
  v.entry("Contact refinements", p.contact_refinements,
          "Graded levels at --refine 0 (+1 per --refine)");
  v.entry("Contact zone", p.contact_zone,
          "Candidate surface x <= zone r and outer graded radius [r]");
  v.entry("Inner radius", p.inner_radius, "Radius of the innermost graded ring [r]");
  v.entry("Polynomial degree", p.fe_degree, "Degree of elements and mapping, 1-4");
  v.section("Load");
  v.entry("Overlaps", p.overlaps, "delta / r, increasing, <= 0.1");
  v.section("Contact");
  v.entry("Maximum active-set iterations", p.max_active_set_iterations,
          "Primal-dual active-set iterations per overlap");
};
}  // namespace

std::string ParallelCylindersParameters::validate() const {
  if (!(radius > 0)) return broken_rule("Geometry/Radius", radius, "must be > 0");
  if (!(eq18_contact_length > 0))
    return broken_rule("Geometry/Eq. 18 contact length", eq18_contact_length, "must be > 0");
  if (!(eq18_kappa > 0)) return broken_rule("Geometry/Eq. 18 kappa", eq18_kappa, "must be > 0");
  if (!(youngs_modulus > 0))
    return broken_rule("Material/Young's modulus", youngs_modulus, "must be > 0");
  if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
    return broken_rule("Material/Poisson's ratio", poisson_ratio, "must be in (-1, 0.5)");
  if (global_refinements > 6)
    return broken_rule("Mesh/Global refinements", global_refinements, "must be <= 6");
  if (contact_refinements < 1 || contact_refinements > 16)
    return broken_rule("Mesh/Contact refinements", contact_refinements, "must be in [1, 16]");
  if (!(contact_zone > 0 && contact_zone <= 0.9))
    return broken_rule("Mesh/Contact zone", contact_zone, "must be in (0, 0.9]");
  if (!(inner_radius > 0 && inner_radius < contact_zone))
    return broken_rule("Mesh/Inner radius", inner_radius, "must be in (0, Contact zone)");
  if (fe_degree < 1 || fe_degree > 4)
    return broken_rule("Mesh/Polynomial degree", fe_degree, "must be in [1, 4]");
  if (overlaps.empty()) return "Load/Overlaps: must not be empty";
  for (std::size_t i = 0; i < overlaps.size(); ++i) {
    if (!(overlaps[i] > 0 && overlaps[i] <= 0.1))
      return broken_rule("Load/Overlaps", overlaps[i], "must be in (0, 0.1]");
    if (i > 0 && !(overlaps[i] > overlaps[i - 1]))
      return broken_rule("Load/Overlaps", overlaps[i], "must be increasing");
  }
  // The Hertz half-width is about sqrt(2 r delta) / 2 (parallel_cylinders.md):
  // the candidate zone must hold it with margin.
  if (!(contact_zone >= 1.25 * std::sqrt(0.5 * overlaps.back())))
    return broken_rule("Mesh/Contact zone", contact_zone,
                       "must be >= 1.25 sqrt(max overlap / 2) (contact must fit in the zone)");
  if (max_active_set_iterations < 1)
    return broken_rule("Contact/Maximum active-set iterations", max_active_set_iterations,
                       "must be >= 1");
  return "";
}

ParameterList ParallelCylindersParameters::as_list() const {
  const std::string ov = format_doubles(overlaps);
  return {{"radius", format_double(radius) + " m"},
          {"youngs_modulus", format_double(youngs_modulus) + " Pa"},
          {"poisson_ratio", format_double(poisson_ratio)},
          {"eq18_contact_length", format_double(eq18_contact_length) + " m"},
          {"eq18_kappa", format_double(eq18_kappa)},
          {"global_refinements", std::to_string(global_refinements)},
          {"contact_refinements_refine0", std::to_string(contact_refinements)},
          {"contact_zone", format_double(contact_zone) + " r"},
          {"inner_radius", format_double(inner_radius) + " r"},
          {"fe_degree", std::to_string(fe_degree)},
          {"overlaps", ov + " (delta / r)"},
          {"max_active_set_iterations", std::to_string(max_active_set_iterations)},
          {"friction", "none"},
          {"kinematics", "plane strain, small strain, gap along y (Hertz-type)"},
          {"loading",
           "diametral plane y = r (through the axis) moves rigidly by (0, -delta/2); "
           "rigid frictionless flat at the mid-plane y = 0"}};
}

ParallelCylindersParameters read_parallel_cylinders_parameters(const std::string& prm_file) {
  return read_parameters<ParallelCylindersParameters>(prm_file, entries);
}

std::string default_parallel_cylinders_prm() {
  return default_parameters_text<ParallelCylindersParameters>(entries);
}

namespace {

class ParallelCylindersProblem {
 public:
  ParallelCylindersProblem(const ParallelCylindersParameters& p, unsigned refinement)
      : params_(p),
        refinement_(refinement),
        fe_(FE_Q<dim>(p.fe_degree), dim),
        mapping_(p.fe_degree),
        dof_handler_(triangulation_) {}
  ParallelCylindersResult run();

 private:
  void make_grid();
  void setup_system();
  void assemble_system();
  void find_contact_candidates();
  void compute_compliance();
  bool solve(double delta, ParallelCylindersPoint& point) const;

  struct Candidate {
    types::global_dof_index dof;  // y-DoF of a surface node
    Point<dim> position;
  };

  ParallelCylindersParameters params_;
  unsigned refinement_;
  Triangulation<dim> triangulation_;
  FESystem<dim> fe_;
  MappingQ<dim> mapping_;
  DoFHandler<dim> dof_handler_;
  AffineConstraints<double> constraints_;
  SparsityPattern sparsity_;
  SparseMatrix<double> stiffness_;
  SparseDirectUMFPACK direct_;
  std::vector<Candidate> candidates_;  // sorted by x
  FullMatrix<double> compliance_;
  double min_cell_size_ = 0.0;
};

// quarter_hyper_ball (first quadrant, centre 0) rotated by -pi/2 and shifted:
// (a, b) -> (x, y) = (b, r - a), so the disc centre is (0, r) and the lowest
// point the origin. Global refinements, then graded levels in nested discs
// around the origin with radii geometric from zone r to inner_radius r.
void ParallelCylindersProblem::make_grid() {
  const double r = params_.radius;
  Triangulation<dim> quarter;
  GridGenerator::quarter_hyper_ball(quarter, Point<dim>(), r);
  GridGenerator::flatten_triangulation(quarter, triangulation_);
  GridTools::transform([&](const Point<dim>& p) { return Point<dim>(p[1], r - p[0]); },
                       triangulation_);
  triangulation_.set_all_manifold_ids(numbers::flat_manifold_id);
  const double tol = 1e-8 * r;
  const Point<dim> centre(0, r);
  for (const auto& cell : triangulation_.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      const Point<dim> c = face->center();
      if (std::abs(c[1] - r) < tol)
        face->set_boundary_id(axial_plane_id);
      else if (std::abs(c[0]) < tol)
        face->set_boundary_id(sym_x_id);
      else {
        face->set_boundary_id(curved_id);
        face->set_all_manifold_ids(curved_manifold_id);
      }
    }
  triangulation_.set_manifold(curved_manifold_id, SphericalManifold<dim>(centre));
  triangulation_.refine_global(params_.global_refinements);
  refine_graded(triangulation_, params_.contact_refinements + refinement_, params_.contact_zone * r,
                params_.inner_radius * r, [](const auto& cell, double radius) {
                  return cell->center().norm() - 0.5 * cell->diameter() < radius;
                });
  min_cell_size_ = GridTools::minimal_cell_diameter(triangulation_);
}

void ParallelCylindersProblem::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  constraints_.clear();
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  // Diametral plane: rigid (homogeneous here; the rigid motion -delta/2 is in the gap).
  VectorTools::interpolate_boundary_values(mapping_, dof_handler_, axial_plane_id,
                                           Functions::ZeroFunction<dim>(dim), constraints_);
  VectorTools::interpolate_boundary_values(mapping_, dof_handler_, sym_x_id,
                                           Functions::ZeroFunction<dim>(dim), constraints_,
                                           fe_.component_mask(FEValuesExtractors::Scalar(0)));
  close_and_size_system(dof_handler_, constraints_, sparsity_, stiffness_);
}

// Small-strain elasticity (linear_elasticity.hpp: plane strain in 2D).
void ParallelCylindersProblem::assemble_system() {
  assemble_linear_elastic_stiffness(mapping_, dof_handler_, params_.fe_degree,
                                    params_.youngs_modulus, params_.poisson_ratio, constraints_,
                                    stiffness_);
  direct_.initialize(stiffness_);
}

// Unconstrained y-DoFs of the curved faces with x <= zone r (hanging nodes
// are interpolated from their parents, which are candidates).
void ParallelCylindersProblem::find_contact_candidates() {
  const double zone = params_.contact_zone * params_.radius;
  std::map<types::global_dof_index, Point<dim>> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  std::map<types::global_dof_index, Point<dim>> found;
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != curved_id) continue;
      cell->get_dof_indices(dofs);
      for (unsigned i = 0; i < dofs.size(); ++i) {
        if (fe_.system_to_component_index(i).first != 1 || !fe_.has_support_on_face(i, f)) continue;
        if (constraints_.is_constrained(dofs[i])) continue;
        const Point<dim>& x = support.at(dofs[i]);
        if (x[0] <= zone) found.emplace(dofs[i], x);
      }
    }
  for (const auto& [d, x] : found) candidates_.push_back({d, x});
  std::sort(candidates_.begin(), candidates_.end(),
            [](const Candidate& a, const Candidate& b) { return a.position[0] < b.position[0]; });
  if (candidates_.empty() || candidates_.front().position.norm() > 1e-9 * params_.radius)
    throw std::runtime_error("no candidate node at the contact point");
}

// G(:, j) = candidate y-DoFs of K^-1 e_j, one back-substitution per candidate.
void ParallelCylindersProblem::compute_compliance() {
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  compliance_.reinit(nc, nc);
  Vector<double> rhs(dof_handler_.n_dofs());
  for (unsigned j = 0; j < nc; ++j) {
    rhs = 0;
    rhs(candidates_[j].dof) = 1.0;
    direct_.solve(rhs);
    for (unsigned i = 0; i < nc; ++i) compliance_(i, j) = rhs(candidates_[i].dof);
  }
  // G is symmetric up to round-off of the factorization.
  for (unsigned i = 0; i < nc; ++i)
    for (unsigned j = 0; j < i; ++j)
      compliance_(i, j) = compliance_(j, i) = 0.5 * (compliance_(i, j) + compliance_(j, i));
}

// Primal-dual active set for f >= 0, g = q + G f >= 0, f g = 0, q_i = y_i - delta/2.
bool ParallelCylindersProblem::solve(double delta, ParallelCylindersPoint& point) const {
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  const FullMatrix<double>& m = compliance_;
  Vector<double> q(nc);
  for (unsigned i = 0; i < nc; ++i) q(i) = candidates_[i].position[1] - 0.5 * delta;
  const SignoriniSolution sol = solve_signorini(m, q, params_.max_active_set_iterations);
  const Vector<double>& f = sol.f;
  const Vector<double>& g = sol.g;
  const unsigned it = sol.iterations;
  const bool converged = sol.converged;
  double force = 0, moment2 = 0, pen = 0;
  unsigned last = 0;
  for (unsigned i = 0; i < nc; ++i) {
    const double x = candidates_[i].position[0];
    force += f(i);
    moment2 += f(i) * x * x;
    pen = std::max(pen, -g(i));
    if (f(i) > 0) last = i;
  }
  point.overlap = delta;
  point.force_per_length = 2 * force;
  point.half_width = force > 0 ? 2 * std::sqrt(moment2 / force) : 0.0;
  point.last_active_x = candidates_[last].position[0];
  point.first_free_x = last + 1 < nc ? candidates_[last + 1].position[0] : -1.0;
  point.max_penetration = pen;
  point.iterations = it;
  return converged && last + 1 < nc;
}

ParallelCylindersResult ParallelCylindersProblem::run() {
  Timer timer;
  ParallelCylindersResult res;
  res.refinement = refinement_;
  make_grid();
  setup_system();
  assemble_system();
  find_contact_candidates();
  res.setup_time_s = timer.wall_time();
  compute_compliance();
  res.compliance_time_s = timer.wall_time() - res.setup_time_s;
  res.n_cells = triangulation_.n_active_cells();
  res.n_dofs = dof_handler_.n_dofs();
  res.n_candidates = static_cast<unsigned>(candidates_.size());
  res.min_cell_size = min_cell_size_;
  res.mesh = "quarter disc below the axis (plane strain), " +
             std::to_string(params_.global_refinements) + " global + " +
             std::to_string(params_.contact_refinements + refinement_) +
             " graded contact levels, " + std::to_string(candidates_.size()) +
             " candidate contact nodes, Q" + std::to_string(params_.fe_degree);
  for (const double ov : params_.overlaps) {
    ParallelCylindersPoint pt{};
    const bool ok = solve(ov * params_.radius, pt);
    res.points.push_back(pt);
    if (!ok) {
      res.finish(false,
                 "active set did not settle or contact reached the zone edge at delta/r = " +
                     format_double(ov),
                 timer.wall_time());
      return res;
    }
  }
  res.finish(true, "active set converged at all overlaps", timer.wall_time());
  res.contact_time_s = res.wall_time_s - res.setup_time_s - res.compliance_time_s;
  return res;
}

}  // namespace

ParallelCylindersResult run_parallel_cylinders(const ParallelCylindersParameters& params,
                                               unsigned refinement) {
  if (const auto msg = params.validate(); !msg.empty())
    return refused_run<ParallelCylindersResult>(msg);
  ParallelCylindersProblem problem(params, refinement);
  return problem.run();
}

CsvTable parallel_cylinders_table(const ParallelCylindersParameters& params,
                                  const ParallelCylindersResult& result) {
  CsvTable t;
  t.comments.push_back(
      "fiberdem-fem parallel-cylinders: two identical parallel elastic "
      "cylinders, frictionless, plane strain; one quarter disc on a rigid "
      "flat at the mid-plane (exact by symmetry)");
  add_run_comments(t, params.as_list(), result);
  t.comments.push_back(
      "overlap_m = delta, approach of the two axes (diametral planes held rigid); "
      "force_per_length_N_per_m = F'; contact_half_width_m = 2 sqrt(sum f x^2 / sum f) over "
      "the nodal forces (exact for Hertz's elliptical pressure); last_active_x_m / "
      "first_free_x_m = outermost node with f > 0 and the next node (bracket of the edge); "
      "hertz_half_width_m = sqrt(4 F' R / (pi E*)) with R = r/2, E* = E / (2 (1 - nu^2)); "
      "eq18_force_per_length_N_per_m = kappa pi E/(1-nu^2) delta / (2 (1.8864 + ln(L_c / (2 b)))), "
      "b = sqrt(2 r delta), kappa = eq18_kappa; eq18_kappa_fit = F' / that at kappa = 1; "
      "eq18_kappa_local = the kappa of the slope dF'/d(delta) between this and the previous "
      "point (0 for the first)");
  t.header = {"overlap_m",
              "force_per_length_N_per_m",
              "contact_half_width_m",
              "last_active_x_m",
              "first_free_x_m",
              "hertz_half_width_m",
              "eq18_force_per_length_N_per_m",
              "eq18_kappa_fit",
              "eq18_kappa_local",
              "max_penetration_m"};
  const double r = params.radius, e = params.youngs_modulus, nu = params.poisson_ratio,
               lc = params.eq18_contact_length;
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const auto& p = result.points[i];
    const double unit = eq18_force_per_length(r, e, nu, lc, 1.0, p.overlap);
    double local = 0.0;
    if (i > 0) {
      const auto& q = result.points[i - 1];
      local = (p.force_per_length - q.force_per_length) /
              (unit - eq18_force_per_length(r, e, nu, lc, 1.0, q.overlap));
    }
    t.rows.push_back({p.overlap, p.force_per_length, p.half_width, p.last_active_x, p.first_free_x,
                      hertz_2d_half_width(r, e, nu, p.force_per_length),
                      eq18_force_per_length(r, e, nu, lc, params.eq18_kappa, p.overlap),
                      p.force_per_length / unit, local, p.max_penetration});
  }
  return t;
}

std::string parallel_cylinders_summary_json(const ParallelCylindersParameters& params,
                                            const ParallelCylindersResult& result) {
  const double r = params.radius, e = params.youngs_modulus, nu = params.poisson_ratio,
               lc = params.eq18_contact_length;
  std::ostringstream s;
  open_summary_json(s, "parallel-cylinders", result);
  summary_json_mesh(s, result);
  summary_json_phases(s, result);
  open_summary_json_points(s);
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const auto& p = result.points[i];
    const double bh = hertz_2d_half_width(r, e, nu, p.force_per_length);
    s << (i ? "," : "") << "\n    {\"overlap_m\": " << format_double(p.overlap)
      << ", \"force_per_length_N_per_m\": " << format_double(p.force_per_length)
      << ", \"contact_half_width_m\": " << format_double(p.half_width)
      << ", \"half_width_over_hertz\": " << format_double(p.half_width / bh)
      << ", \"eq18_kappa_fit\": "
      << format_double(p.force_per_length / eq18_force_per_length(r, e, nu, lc, 1.0, p.overlap))
      << ", \"max_penetration_m\": " << format_double(p.max_penetration)
      << ", \"active_set_iterations\": " << p.iterations << "}";
  }
  close_summary_json(s);
  return s.str();
}

}  // namespace fiberdem::fem
