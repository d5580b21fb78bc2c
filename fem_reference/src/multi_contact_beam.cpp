// Multi-contact bending: a fiber between three rigid crossing rods (two fixed
// supports a span lambda apart below it, an indenter at mid-span above it),
// frictionless, 2D plane stress, small strain (deal.II tutorial style: one
// class, make_grid, setup_system, assemble_system, solve, output_results).
//
// Model (multi_contact_beam.md): the beam x in [-L/2, L/2], y in [-r, r]
// (depth h = 2 r, width b = 3 pi r / 8, so E b h^3 / 12 = E pi r^4 / 4). The
// problem is symmetric about x = 0: modeled is x >= 0 with u_x = 0 there. The
// indenter's lowest point is at (0, r - w), the support's highest at
// (lambda/2, -r); at w = 0 all three touch the undeformed beam.
//
// Contact: Signorini at the Q2 surface y-DoFs of two candidate zones (top
// |x| <= zone r, bottom |x - lambda/2| <= zone r), gaps along y against the
// exact rod surfaces (the contact points move along the rods as the beam
// rotates: first order in the rotation, kept). The fiber floats: only the
// contacts hold it. Its compliance G is taken with u_y = 0 pinned on the axis
// at x = 0, and the free vertical offset c is solved for: for a given c the
// LCP f >= 0, g = S (y - y_rod + c) + S G S f >= 0, f g = 0 (S = +1 support,
// -1 indenter; signorini.hpp) gives forces f(c); the net force
// sum S f(c) is the derivative of the convex energy min_f(c), so monotone in
// c, and c is found by a bracketed secant (Illinois) root find. The pin then
// carries no force and the solution does not depend on where it is.
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "fe_helpers.hpp"
#include "fiberdem_fem/multi_contact_beam.hpp"
#include "linear_elasticity.hpp"
#include "signorini.hpp"

namespace fiberdem::fem {

using namespace dealii;

namespace {
constexpr unsigned dim = 2;
// colorize = true in subdivided_hyper_rectangle: 0 x-min, 1 x-max, 2 y-min, 3 y-max.
constexpr types::boundary_id symmetry_id = 0, bottom_id = 2, top_id = 3;

class MultiContactBeamProblem {
 public:
  MultiContactBeamProblem(const MultiContactBeamParameters& p, unsigned refinement,
                          std::string out_dir)
      : params_(p),
        refinement_(refinement),
        out_dir_(std::move(out_dir)),
        fe_(FE_Q<dim>(p.fe_degree), dim),
        dof_handler_(triangulation_) {}
  MultiContactBeamResult run();

 private:
  void make_grid();
  void setup_system();
  void assemble_system();
  void find_contact_candidates();
  bool solve(double travel, MultiContactBeamPoint& point);
  void output_results(unsigned step, double travel);

  struct Candidate {
    types::global_dof_index dof;  // y-DoF of a surface node
    Point<dim> position;
    double sign;  // +1 support (pushes up), -1 indenter (pushes down)
  };
  double rod_surface(const Candidate& c, double travel) const;
  Vector<double> lcp_forces(double travel, double offset, unsigned& solves) const;

  MultiContactBeamParameters params_;
  unsigned refinement_;
  std::string out_dir_;
  Triangulation<dim> triangulation_;
  FESystem<dim> fe_;
  MappingQ1<dim> mapping_;
  DoFHandler<dim> dof_handler_;
  AffineConstraints<double> constraints_;
  SparsityPattern sparsity_;
  SparseMatrix<double> stiffness_;
  SparseDirectUMFPACK direct_;
  std::vector<Candidate> candidates_;
  FullMatrix<double> compliance_;  // S G S
  Vector<double> solution_, forces_;
  double min_cell_size_ = 0.0;
  double offset_ = 0.0;  // rigid offset c of the last solve (VTU only)
  std::vector<std::pair<double, std::string>> pvd_records_;
};

// Square cells, cells_through_depth 2^refine across h; then graded levels in
// nested discs around the two contact points of the half model, radii
// geometric from zone r to inner_radius r.
void MultiContactBeamProblem::make_grid() {
  const double r = params_.radius, half = 0.5 * params_.length_over_span * params_.span;
  const unsigned ny = params_.cells_through_depth;
  const auto nx = static_cast<unsigned>(std::ceil(half / (2 * r / ny) - 1e-9));
  GridGenerator::subdivided_hyper_rectangle(triangulation_, {nx, ny}, Point<dim>(0, -r),
                                            Point<dim>(half, r), true);
  triangulation_.refine_global(refinement_);
  const Point<dim> indenter(0, r), support(0.5 * params_.span, -r);
  refine_graded(triangulation_, params_.contact_refinements, params_.contact_zone * r,
                params_.inner_radius * r, [&](const auto& cell, double radius) {
                  const double d =
                      std::min(cell->center().distance(indenter), cell->center().distance(support));
                  return d - 0.5 * cell->diameter() < radius;
                });
  min_cell_size_ = GridTools::minimal_cell_diameter(triangulation_);
}

// Hanging nodes, u_x = 0 on the symmetry plane, u_y = 0 at the axis point
// (0, 0) (the pin that removes the floating mode; it carries no force).
void MultiContactBeamProblem::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  constraints_.clear();
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  VectorTools::interpolate_boundary_values(mapping_, dof_handler_, symmetry_id,
                                           Functions::ZeroFunction<dim>(dim), constraints_,
                                           fe_.component_mask(FEValuesExtractors::Scalar(0)));
  std::map<types::global_dof_index, Point<dim>> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  bool pinned = false;
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    cell->get_dof_indices(dofs);
    for (unsigned i = 0; i < dofs.size() && !pinned; ++i)
      if (fe_.system_to_component_index(i).first == 1 &&
          support.at(dofs[i]).norm() < 1e-9 * params_.radius) {
        constraints_.add_line(dofs[i]);
        pinned = true;
      }
    if (pinned) break;
  }
  if (!pinned) throw std::runtime_error("no node at the axis point (0, 0) to pin");
  close_and_size_system(dof_handler_, constraints_, sparsity_, stiffness_);
  solution_.reinit(dof_handler_.n_dofs());
  forces_.reinit(dof_handler_.n_dofs());
}

// Plane stress (E, nu) is plane strain with E' = E (1 + 2 nu) / (1 + nu)^2,
// nu' = nu / (1 + nu): the same mu, and lambda' = E nu / (1 - nu^2) = lambda*.
// linear_elasticity.hpp assembles plane strain, so it gets (E', nu'). The
// stiffness is per unit width.
void MultiContactBeamProblem::assemble_system() {
  const double e = params_.youngs_modulus, nu = params_.poisson_ratio;
  assemble_linear_elastic_stiffness(mapping_, dof_handler_, params_.fe_degree,
                                    e * (1 + 2 * nu) / ((1 + nu) * (1 + nu)), nu / (1 + nu),
                                    constraints_, stiffness_);
  direct_.initialize(stiffness_);
}

// Unconstrained y-DoFs of the top face with x <= zone r (indenter) and of the
// bottom face with |x - lambda/2| <= zone r (support); then S G S.
void MultiContactBeamProblem::find_contact_candidates() {
  const double zone = params_.contact_zone * params_.radius, xs = 0.5 * params_.span;
  std::map<types::global_dof_index, Point<dim>> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  std::map<types::global_dof_index, Candidate> found;
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary()) continue;
      const auto id = cell->face(f)->boundary_id();
      if (id != top_id && id != bottom_id) continue;
      cell->get_dof_indices(dofs);
      for (unsigned i = 0; i < dofs.size(); ++i) {
        if (fe_.system_to_component_index(i).first != 1 || !fe_.has_support_on_face(i, f) ||
            constraints_.is_constrained(dofs[i]))
          continue;
        const Point<dim>& x = support.at(dofs[i]);
        if (id == top_id && x[0] <= zone) found.emplace(dofs[i], Candidate{dofs[i], x, -1.0});
        if (id == bottom_id && std::abs(x[0] - xs) <= zone)
          found.emplace(dofs[i], Candidate{dofs[i], x, 1.0});
      }
    }
  for (const auto& [d, c] : found) candidates_.push_back(c);
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    return a.sign != b.sign ? a.sign < b.sign : a.position[0] < b.position[0];
  });
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  compliance_.reinit(nc, nc);
  Vector<double> rhs(dof_handler_.n_dofs());
  for (unsigned j = 0; j < nc; ++j) {
    rhs = 0;
    rhs(candidates_[j].dof) = 1.0;
    direct_.solve(rhs);
    for (unsigned i = 0; i < nc; ++i)
      compliance_(i, j) = candidates_[i].sign * candidates_[j].sign * rhs(candidates_[i].dof);
  }
  for (unsigned i = 0; i < nc; ++i)  // symmetric up to the factorization's round-off
    for (unsigned j = 0; j < i; ++j)
      compliance_(i, j) = compliance_(j, i) = 0.5 * (compliance_(i, j) + compliance_(j, i));
}

// y of the rod surface above (indenter) or below (support) the candidate.
double MultiContactBeamProblem::rod_surface(const Candidate& c, double travel) const {
  const double r = params_.radius, rr = params_.rod_radius;
  const double dx = c.sign < 0 ? c.position[0] : c.position[0] - 0.5 * params_.span;
  const double cap = rr - std::sqrt(std::max(0.0, rr * rr - dx * dx));  // >= 0
  return c.sign < 0 ? r - travel + cap : -r - cap;
}

// Forces at a given rigid offset c of the fiber (upwards).
Vector<double> MultiContactBeamProblem::lcp_forces(double travel, double offset,
                                                   unsigned& solves) const {
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  Vector<double> q(nc);
  for (unsigned i = 0; i < nc; ++i) {
    const Candidate& c = candidates_[i];
    q(i) = c.sign * (c.position[1] + offset - rod_surface(c, travel));
  }
  const SignoriniSolution s = solve_signorini(compliance_, q, params_.max_active_set_iterations);
  ++solves;
  if (!s.converged) throw std::runtime_error("contact LCP did not converge");
  return s.f;
}

// Root of the net force N(c) = sum S f(c) (decreasing in c) in [-w, 0]:
// N(-w) >= 0 (indenter just touching), N(0) <= 0 (supports just touching).
bool MultiContactBeamProblem::solve(double travel, MultiContactBeamPoint& pt) {
  const unsigned nc = static_cast<unsigned>(candidates_.size());
  unsigned solves = 0;
  auto net = [&](const Vector<double>& f, double& total) {
    double n = 0;
    total = 0;
    for (unsigned i = 0; i < nc; ++i) {
      n += candidates_[i].sign * f(i);
      total += f(i);
    }
    return n;
  };
  double a = -travel, b = 0, total = 0;
  Vector<double> f = lcp_forces(travel, a, solves);
  double na = net(f, total);
  f = lcp_forces(travel, b, solves);
  double nb = net(f, total), c = b;
  int side = 0;
  for (unsigned it = 0; it < 200 && std::abs(nb) > 1e-11 * total; ++it) {
    c = (na - nb) != 0 ? b - nb * (b - a) / (nb - na) : 0.5 * (a + b);
    f = lcp_forces(travel, c, solves);
    const double nm = net(f, total);
    if ((nm > 0) == (na > 0)) {  // Illinois: halve the retained end's value
      a = c, na = nm;
      if (side == -1) nb *= 0.5;
      side = -1;
    } else {
      b = c, nb = nm;
      if (side == 1) na *= 0.5;
      side = 1;
    }
    if (std::abs(nm) <= 1e-11 * total) break;
  }
  double n_final = net(f, total), ind = 0, sup = 0, sup_x = 0, ind_edge = 0;
  double sup_lo = 1e300, sup_hi = -1e300, pen = 0;
  bool at_edge = false;
  const double zone = params_.contact_zone * params_.radius, xs = 0.5 * params_.span;
  forces_ = 0;
  for (unsigned i = 0; i < nc; ++i) {
    const Candidate& cd = candidates_[i];
    forces_(cd.dof) = cd.sign * f(i);
    const double x = cd.position[0];
    const double gap = cd.sign * (cd.position[1] + c - rod_surface(cd, travel));
    double g = gap;
    for (unsigned j = 0; j < nc; ++j) g += compliance_(i, j) * f(j);
    pen = std::max(pen, -g);
    if (f(i) <= 0) continue;
    if (cd.sign < 0) {
      ind += f(i), ind_edge = std::max(ind_edge, x);
    } else {
      sup += f(i), sup_x += f(i) * x, sup_lo = std::min(sup_lo, x), sup_hi = std::max(sup_hi, x);
    }
    if ((cd.sign < 0 ? x : std::abs(x - xs)) > 0.95 * zone) at_edge = true;
  }
  // Displacement (with the offset c) and the axis deflection.
  solution_ = forces_;
  direct_.solve(solution_);
  constraints_.distribute(solution_);
  Vector<double> u0(dim), us(dim);
  VectorTools::point_value(mapping_, dof_handler_, solution_, Point<dim>(0, 0), u0);
  VectorTools::point_value(mapping_, dof_handler_, solution_, Point<dim>(xs, 0), us);
  const double b_width = params_.width();
  pt.travel = travel;
  pt.force = 2 * b_width * ind;  // two halves, times the width
  pt.axis_deflection = us(1) - u0(1);
  pt.indenter_half_width = ind_edge;
  pt.support_half_width = sup > 0 ? 0.5 * (sup_hi - sup_lo) : 0.0;
  pt.support_centre = sup > 0 ? sup_x / sup - xs : 0.0;
  pt.max_penetration = pen;
  pt.iterations = solves;
  offset_ = c;
  return std::abs(n_final) <= 1e-9 * total && ind > 0 && sup > 0 && !at_edge;
}

void MultiContactBeamProblem::output_results(unsigned step, double travel) {
  if (out_dir_.empty() || !params_.write_vtu) return;
  Vector<double> u = solution_;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {  // add the rigid offset
    std::vector<types::global_dof_index> d(fe_.n_dofs_per_cell());
    cell->get_dof_indices(d);
    for (unsigned i = 0; i < d.size(); ++i)
      if (fe_.system_to_component_index(i).first == 1) u(d[i]) = solution_(d[i]) + offset_;
  }
  DataOut<dim> data_out;
  data_out.attach_dof_handler(dof_handler_);
  add_vector_field(data_out, u, "displacement");
  add_vector_field(data_out, forces_, "contact_force");
  data_out.build_patches(params_.fe_degree);
  write_vtu_step(data_out, out_dir_, multi_contact_beam_stem(params_, refinement_), step, travel,
                 pvd_records_);
}

MultiContactBeamResult MultiContactBeamProblem::run() {
  Timer timer;
  MultiContactBeamResult res;
  res.refinement = refinement_;
  make_grid();
  setup_system();
  assemble_system();
  find_contact_candidates();
  res.n_cells = triangulation_.n_active_cells();
  res.n_dofs = dof_handler_.n_dofs();
  res.n_candidates = static_cast<unsigned>(candidates_.size());
  res.min_cell_size = min_cell_size_;
  res.mesh = "half beam x >= 0 (plane stress), " +
             std::to_string(params_.cells_through_depth << refinement_) +
             " cells through the depth, " + std::to_string(params_.contact_refinements) +
             " graded levels at each contact, " + std::to_string(candidates_.size()) +
             " candidate contact nodes, Q" + std::to_string(params_.fe_degree);
  for (unsigned k = 0; k < params_.travels.size(); ++k) {
    const double w = params_.travels[k] * params_.span;
    MultiContactBeamPoint pt{};
    const bool ok = solve(w, pt);
    res.points.push_back(pt);
    output_results(k, w);
    if (!ok) {
      res.finish(false,
                 "no equilibrium, a contact missing or a patch at the zone edge at w/lambda = " +
                     format_double(params_.travels[k]),
                 timer.wall_time());
      return res;
    }
  }
  res.finish(true, "equilibrium found at all travels", timer.wall_time());
  return res;
}

}  // namespace

MultiContactBeamResult run_multi_contact_beam(const MultiContactBeamParameters& params,
                                              unsigned refinement, const std::string& out_dir) {
  if (const auto msg = params.validate(); !msg.empty())
    return refused_run<MultiContactBeamResult>(msg);
  try {
    MultiContactBeamProblem problem(params, refinement, out_dir);
    return problem.run();
  } catch (const std::runtime_error& e) {
    MultiContactBeamResult r;
    r.refinement = refinement;
    r.message = e.what();
    return r;
  }
}

}  // namespace fiberdem::fem
