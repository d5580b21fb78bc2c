// Distributed solver of the crossed-cylinder contact (issue 21): the same
// mesh, elements and gap as crossed_cylinders.cpp, but no compliance matrix.
// A p4est triangulation, Trilinos matrices and vectors, CG with algebraic
// multigrid, and the contact as a primal-dual active set on the full
// displacement system (the method of deal.II's step-41): for a given active
// set the gap rows are solved for their own DoFs and eliminated (u = P z + h,
// applied matrix-free around the one assembled K, so neither K nor its AMG
// is rebuilt), one CG solve gives the displacement, the residual K u gives
// the contact multipliers, and the set is updated from the multipliers and
// gaps until it stops changing.
//
// Which gap rows. The gap at plan point P is g(P) = q(P) - delta + u_z(P) +
// u_z(SP), and g(SP) = g(P) (S is an involution and q is S-symmetric): the
// rows at P and at SP are the same condition. Imposing both (as the dense
// solver's LCP does) makes them nearly dependent; here each condition is
// imposed once, at the candidates on one side of the bisector (across >= 0,
// set H), with the multiplier lambda acting on both bodies. The energy of
// both bodies is u.K.u (B is A's image), so stationarity reads
//   K u = beta sum_j lambda_j grad g_j,   beta = 1/2 (both deform), 1 (B rigid),
// and A receives lambda_j / 2 at P_j and lambda_j / 2 at SP_j (interpolated).
// Rows whose image stencil holds other constrained candidates (near the
// bisector) are solved together, component by component, so the constraints
// handed to deal.II never form a cycle. With a rigid partner (W = 0, H = all
// candidates) this is exactly the LCP of the dense solver (M = G); with both
// deforming it is its variationally consistent counterpart (the dense LCP
// uses sym((I + W) G), which has no primal form), equal to it up to the
// interpolation error of W (docs/verification.md gives the difference).
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <iostream>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <unordered_map>

#include "crossed_cylinders_geometry.hpp"
#include "fiberdem_fem/crossed_cylinders.hpp"
#include "linear_elasticity.hpp"

namespace fiberdem::fem {

using namespace dealii;

namespace {
using crossed::dim;
using Dof = types::global_dof_index;

// CG tolerance relative to the right-hand side: 1e-11 keeps the force
// within ~1e-9 relative of the exact discrete solution on the meshes used.
// While the active set is still moving a looser solve decides it as well;
// the set is accepted only after a tight solve has confirmed it.
constexpr double cg_relative_tolerance = 1e-11;
constexpr double cg_search_tolerance = 1e-7;

// Candidate z-DoF of A's curved surface in the zone (every rank holds all).
struct Candidate {
  Dof dof;
  Point<dim> position;
  double area;  // tributary area int N_i dA
};

// One gap row g_j = q_j - delta + sum_k b_jk u_k (k: z-DoFs, the candidate's
// own with coefficient 1 (+ its image weight), then the image stencil).
struct GapRow {
  unsigned candidate;
  double q;
  std::vector<std::pair<Dof, double>> b;
  double coefficient_sum() const {
    double s = 0;
    for (const auto& [k, w] : b) s += w;
    return s;
  }
};

// The DoFs the contact rows touch (candidates and image stencils), the same
// sorted list on every rank, and their values gathered from a vector.
struct ContactDofs {
  std::vector<Dof> dofs;
  std::unordered_map<Dof, unsigned> index;
  IndexSet owned;
  MPI_Comm comm;
  unsigned at(Dof d) const { return index.at(d); }
  std::vector<double> gather(const TrilinosWrappers::MPI::Vector& v) const {
    std::vector<double> out(dofs.size(), 0.0);
    for (unsigned k = 0; k < dofs.size(); ++k)
      if (owned.is_element(dofs[k])) out[k] = v[dofs[k]];
    Utilities::MPI::sum(out, comm, out);
    return out;
  }
};

// An active contact row solved for its own DoF: u_d = h + sum_k a_k u_k, the
// u_k free (neither contact-constrained nor hanging nor clamped).
struct ContactLine {
  Dof dof;
  double inhomogeneity;
  std::vector<std::pair<Dof, double>> entries;
};

// The identity rows of the contact lines: v_d = 0 (zero_line_rows) or
// v_d = src_d (copy_line_rows) on the owned line DoFs.
void zero_line_rows(const std::vector<ContactLine>& lines, const ContactDofs& cd,
                    TrilinosWrappers::MPI::Vector& v) {
  for (const auto& l : lines)
    if (cd.owned.is_element(l.dof)) v[l.dof] = 0.0;
  v.compress(VectorOperation::insert);
}
void copy_line_rows(const std::vector<ContactLine>& lines, const ContactDofs& cd,
                    const TrilinosWrappers::MPI::Vector& src, TrilinosWrappers::MPI::Vector& v) {
  for (const auto& l : lines)
    if (cd.owned.is_element(l.dof)) v[l.dof] = src[l.dof];
  v.compress(VectorOperation::insert);
}

// The displacement system with the contact lines eliminated, without
// re-assembly: u = P z + h, A z = P^T K P z on the free DoFs, z_d on the
// constrained ones (identity rows). P z overwrites z_d with sum_k a_k z_k;
// P^T y adds a_k y_d to row k. The contact values are few: they travel by
// one all-reduce each way per product.
class ConstrainedOperator {
 public:
  ConstrainedOperator(const TrilinosWrappers::SparseMatrix& k,
                      const std::vector<ContactLine>& lines, const ContactDofs& cd)
      : k_(k), lines_(lines), cd_(cd), x_(cd.owned, cd.comm), y_(cd.owned, cd.comm) {}

  // x = P z (+ h with inhomogeneities).
  void expand(const TrilinosWrappers::MPI::Vector& z, TrilinosWrappers::MPI::Vector& x,
              bool inhomogeneities) const {
    x = z;
    const std::vector<double> zc = cd_.gather(z);
    for (const auto& l : lines_)
      if (cd_.owned.is_element(l.dof)) {
        double v = inhomogeneities ? l.inhomogeneity : 0.0;
        for (const auto& [k, a] : l.entries) v += a * zc[cd_.at(k)];
        x[l.dof] = v;
      }
    x.compress(VectorOperation::insert);
  }
  // out = P^T y, zero on the constrained rows.
  void condense(const TrilinosWrappers::MPI::Vector& y, TrilinosWrappers::MPI::Vector& out) const {
    out = y;
    const std::vector<double> yc = cd_.gather(y);
    std::map<Dof, double> add;
    for (const auto& l : lines_) {
      const double yd = yc[cd_.at(l.dof)];
      for (const auto& [k, a] : l.entries)
        if (cd_.owned.is_element(k)) add[k] += a * yd;
    }
    for (const auto& [k, v] : add) out[k] = out[k] + v;
    zero_line_rows(lines_, cd_, out);
  }
  void vmult(TrilinosWrappers::MPI::Vector& dst, const TrilinosWrappers::MPI::Vector& src) const {
    expand(src, x_, false);
    k_.vmult(y_, x_);
    condense(y_, dst);
    copy_line_rows(lines_, cd_, src, dst);
  }

 private:
  const TrilinosWrappers::SparseMatrix& k_;
  const std::vector<ContactLine>& lines_;
  const ContactDofs& cd_;
  mutable TrilinosWrappers::MPI::Vector x_, y_;
};

// AMG of K on the free rows, identity on the constrained ones.
class ConstrainedPreconditioner {
 public:
  ConstrainedPreconditioner(const TrilinosWrappers::PreconditionAMG& amg,
                            const std::vector<ContactLine>& lines, const ContactDofs& cd)
      : amg_(amg), lines_(lines), cd_(cd), t_(cd.owned, cd.comm) {}
  void vmult(TrilinosWrappers::MPI::Vector& dst, const TrilinosWrappers::MPI::Vector& src) const {
    t_ = src;
    zero_line_rows(lines_, cd_, t_);
    amg_.vmult(dst, t_);
    copy_line_rows(lines_, cd_, src, dst);
  }

 private:
  const TrilinosWrappers::PreconditionAMG& amg_;
  const std::vector<ContactLine>& lines_;
  const ContactDofs& cd_;
  mutable TrilinosWrappers::MPI::Vector t_;
};

class DistributedCrossedCylinders {
 public:
  DistributedCrossedCylinders(const CrossedCylindersParameters& p, unsigned refinement,
                              MPI_Comm comm);
  CrossedCylindersResult run();

 private:
  void make_grid();
  void setup_system();
  void assemble_system();
  void find_contact_candidates();
  void find_gap_rows();
  void centre_response();
  // Calls visit(cell, face) for each locally owned curved face whose centre
  // lies in the contact zone (candidates and load points live there).
  template <class Visit>
  void for_each_zone_face(Visit visit) const {
    const double zone = params_.contact_zone_radius * params_.radius;
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      for (const auto f : cell->face_indices()) {
        if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != crossed::curved_id)
          continue;
        if (geo_.zone_distance(cell->face(f)->center(), false) > zone) continue;
        visit(cell, f);
      }
    }
  }
  unsigned solve_contact(const std::vector<ContactLine>& lines, TrilinosWrappers::MPI::Vector& u,
                         double tolerance);
  bool solve(double delta, CrossedCylindersPoint& point, unsigned& linear_iterations);
  void finite_body_check(CrossedCylindersPoint& point) const;

  CrossedCylindersParameters params_;
  unsigned refinement_;
  MPI_Comm comm_;
  crossed::Geometry geo_;
  double beta_;  // 1/2: both bodies deform; 1: rigid partner

  parallel::distributed::Triangulation<dim> triangulation_;
  FESystem<dim> fe_;
  MappingQCache<dim> mapping_;
  DoFHandler<dim> dof_handler_;
  IndexSet owned_, relevant_;
  AffineConstraints<double> base_;         // hanging nodes + clamped axial plane
  TrilinosWrappers::SparseMatrix matrix_;  // K, condensed for base_ only
  TrilinosWrappers::PreconditionAMG amg_;  // of K, built once
  TrilinosWrappers::MPI::Vector u_;

  std::vector<Candidate> candidates_;
  std::vector<GapRow> rows_;
  unsigned centre_ = 0;  // candidate at the contact point
  ContactDofs contact_;  // candidates and stencils
  // Hertz-load quadrature of finite_body_check: plan point, projected JxW,
  // and u_z there of the response to a unit load at the centre.
  struct LoadPoint {
    Point<dim> x;
    double jxw, response;
  };
  std::vector<LoadPoint> load_points_;
  std::vector<char> active_;  // per gap row, carried from overlap to overlap
  double min_cell_size_ = 0.0;
  double cg_setup_s_ = 0.0;
};

DistributedCrossedCylinders::DistributedCrossedCylinders(const CrossedCylindersParameters& p,
                                                         unsigned refinement, MPI_Comm comm)
    : params_(p),
      refinement_(refinement),
      comm_(comm),
      geo_(p),
      beta_(p.rigid_partner ? 1.0 : 0.5),
      triangulation_(comm),
      fe_(FE_Q<dim>(p.fe_degree), dim),
      mapping_(p.fe_degree),
      dof_handler_(triangulation_) {}

void DistributedCrossedCylinders::make_grid() {
  crossed::make_grid(params_, geo_, refinement_, triangulation_);
  min_cell_size_ = GridTools::minimal_cell_diameter(triangulation_);
}

void DistributedCrossedCylinders::setup_system() {
  mapping_.initialize(MappingQ<dim>(params_.fe_degree), triangulation_);
  dof_handler_.distribute_dofs(fe_);
  owned_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, relevant_);
  base_.clear();
  base_.reinit(relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, base_);
  // The axial plane moves rigidly (all components), as in the dense solver.
  VectorTools::interpolate_boundary_values(mapping_, dof_handler_, crossed::axial_plane_id,
                                           Functions::ZeroFunction<dim>(dim), base_);
  if (geo_.quarter) {
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, crossed::sym_y_id,
                                             Functions::ZeroFunction<dim>(dim), base_,
                                             fe_.component_mask(FEValuesExtractors::Scalar(1)));
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, crossed::sym_x_id,
                                             Functions::ZeroFunction<dim>(dim), base_,
                                             fe_.component_mask(FEValuesExtractors::Scalar(0)));
  }
  base_.close();
  u_.reinit(owned_, comm_);
}

// K with the hanging nodes and the clamp (base_), assembled once, and its
// algebraic multigrid (elasticity: the constant modes of each component).
void DistributedCrossedCylinders::assemble_system() {
  TrilinosWrappers::SparsityPattern sp(owned_, owned_, relevant_, comm_);
  DoFTools::make_sparsity_pattern(dof_handler_, sp, base_, false,
                                  Utilities::MPI::this_mpi_process(comm_));
  sp.compress();
  matrix_.reinit(sp);
  const double e = params_.youngs_modulus, nu = params_.poisson_ratio;
  const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu)), mu = e / (2 * (1 + nu));
  const QGauss<dim> quad(params_.fe_degree + 1);
  FEValues<dim> fv(mapping_, fe_, quad, update_gradients | update_JxW_values);
  const unsigned n = fe_.n_dofs_per_cell();
  std::vector<SymmetricTensor<2, dim>> eps(n);
  std::vector<double> div(n);
  FullMatrix<double> m(n, n);
  std::vector<Dof> dofs(n);
  for (const auto& cell : dof_handler_.active_cell_iterators())
    if (cell->is_locally_owned()) {
      fv.reinit(cell);
      linear_elastic_cell_matrix(fv, lambda, mu, eps, div, m);
      cell->get_dof_indices(dofs);
      base_.distribute_local_to_global(m, dofs, matrix_);
    }
  matrix_.compress(VectorOperation::add);
  Timer t;
  std::vector<std::vector<bool>> constant_modes;
  DoFTools::extract_constant_modes(dof_handler_, ComponentMask(), constant_modes);
  TrilinosWrappers::PreconditionAMG::AdditionalData data;
  data.elliptic = true;
  data.higher_order_elements = true;
  data.smoother_sweeps = 2;
  data.aggregation_threshold = 0.02;
  data.constant_modes = constant_modes;
  amg_.initialize(matrix_, data);
  cg_setup_s_ = t.wall_time();
}

// Candidates as in the dense solver: unconstrained z-DoFs of curved faces in
// the zone, with their tributary areas. Each rank contributes its cells'
// faces; everything is then replicated (a few thousand entries).
void DistributedCrossedCylinders::find_contact_candidates() {
  const double zone = params_.contact_zone_radius * params_.radius;
  const QGauss<dim - 1> qf(params_.fe_degree + 1);
  FEFaceValues<dim> fv(mapping_, fe_, qf, update_values | update_JxW_values);
  std::map<Dof, Point<dim>> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  std::vector<Dof> dofs(fe_.n_dofs_per_cell());
  std::vector<double> mine;  // dof, x, y, z, area
  for_each_zone_face([&](const auto& cell, unsigned f) {
    cell->get_dof_indices(dofs);
    fv.reinit(cell, f);
    for (unsigned i = 0; i < dofs.size(); ++i) {
      if (fe_.system_to_component_index(i).first != 2) continue;
      if (!fe_.has_support_on_face(i, f) || base_.is_constrained(dofs[i])) continue;
      const Point<dim>& x = support.at(dofs[i]);
      if (geo_.zone_distance(x, false) > zone) continue;
      double a = 0.0;
      for (unsigned q = 0; q < qf.size(); ++q) a += fv.shape_value(i, q) * fv.JxW(q);
      mine.insert(mine.end(), {static_cast<double>(dofs[i]), x[0], x[1], x[2], a});
    }
  });
  std::map<Dof, Candidate> merged;  // ordered by DoF: the same list on every rank
  for (const auto& part : Utilities::MPI::all_gather(comm_, mine))
    for (std::size_t k = 0; k + 4 < part.size(); k += 5) {
      const Dof d = static_cast<Dof>(part[k]);
      auto [it, inserted] =
          merged.emplace(d, Candidate{d, Point<dim>(part[k + 1], part[k + 2], part[k + 3]), 0.0});
      it->second.area += part[k + 4];
    }
  candidates_.clear();
  for (auto& [d, c] : merged) candidates_.push_back(c);
  double best = 1e9;
  for (unsigned k = 0; k < candidates_.size(); ++k)
    if (const double d = candidates_[k].position.norm(); d < best) best = d, centre_ = k;
  if (candidates_.empty() || best > 1e-9 * params_.radius)
    throw std::runtime_error("no candidate node at the contact point");
}

// Gap rows (see the file comment): rigid partner: every candidate, b = e_i;
// otherwise the candidates with across >= 0, b = e_i + the image weights W_i
// found as in the dense solver (point search nudged towards the axis, then
// snapped onto the curved face; hanging nodes resolved). The smallest nudge
// that finds the point in a locally owned or ghost cell wins, then the
// lowest rank.
void DistributedCrossedCylinders::find_gap_rows() {
  const double r = params_.radius;
  rows_.clear();
  const unsigned rank = Utilities::MPI::this_mpi_process(comm_);
  const unsigned n_ranks = Utilities::MPI::n_mpi_processes(comm_);
  std::vector<unsigned> members;
  for (unsigned k = 0; k < candidates_.size(); ++k)
    if (params_.rigid_partner || geo_.across(candidates_[k].position) > -1e-9 * r)
      members.push_back(k);
  const std::vector<double> nudges{1e-6, 1e-5, 1e-4, 1e-3};
  std::vector<std::vector<std::pair<Dof, double>>> stencil(members.size());
  std::vector<unsigned> claim(members.size(), std::numeric_limits<unsigned>::max());
  if (!params_.rigid_partner) {
    std::vector<Dof> cdofs(fe_.n_dofs_per_cell());
    // The point search on an R-tree of this rank's locally owned and ghost
    // cells (GridTools::Cache): the vertex-walk search it replaces scanned
    // every vertex per call and threw for points in other ranks' parts, 8 s
    // on 1 rank and 64 s on 2 for 30 deg refine 2 (docs/performance.md).
    const GridTools::Cache<dim, dim> cache(triangulation_, mapping_);
    Triangulation<dim>::active_cell_iterator hint;
    for (unsigned m = 0; m < members.size(); ++m) {
      const Point<dim>& p = candidates_[members[m]].position;
      const Point<dim> img = geo_.image(p);
      const Tensor<1, dim> to_axis = Point<dim>(img[0], 0, r) - img;
      for (unsigned level = 0; level < nudges.size(); ++level) {
        const auto at = GridTools::find_active_cell_around_point(
            cache, img + nudges[level] * to_axis, hint, {}, 1e-6);
        if (at.first == triangulation_.end()) continue;
        hint = at.first;
        // A ghost cell serves as well as an owned one (its DoFs and their
        // constraints are locally relevant; the field is continuous): every
        // rank that finds the point claims it, the lowest wins below, so no
        // point is lost when two ranks each see it in the other's cell.
        const DoFHandler<dim>::active_cell_iterator cell(&triangulation_, at.first->level(),
                                                         at.first->index(), &dof_handler_);
        Point<dim> unit = at.second;
        double best = 1e9;
        unsigned best_face = 0;
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == crossed::curved_id) {
            const double d = std::abs(unit[f / 2] - (f % 2));
            if (d < best) best = d, best_face = f;
          }
        if (best > 0.5) break;
        unit[best_face / 2] = best_face % 2;
        cell->get_dof_indices(cdofs);
        std::map<Dof, double> w;
        for (unsigned i = 0; i < cdofs.size(); ++i) {
          if (fe_.system_to_component_index(i).first != 2) continue;
          const double wi = fe_.shape_value(i, unit);
          if (std::abs(wi) < 1e-14) continue;
          if (base_.is_constrained(cdofs[i])) {
            if (const auto* line = base_.get_constraint_entries(cdofs[i]))
              for (const auto& [d, v] : *line) w[d] += wi * v;
          } else {
            w[cdofs[i]] += wi;
          }
        }
        stencil[m].assign(w.begin(), w.end());
        claim[m] = level * n_ranks + rank;
        break;
      }
    }
    // The winner of every row, then its stencil to everybody.
    std::vector<unsigned> winner(claim.size());
    Utilities::MPI::min(ArrayView<const unsigned>(claim), comm_, ArrayView<unsigned>(winner));
    std::vector<double> mine;
    for (unsigned m = 0; m < members.size(); ++m) {
      if (winner[m] == std::numeric_limits<unsigned>::max())
        throw std::runtime_error(
            "image point of candidate (" + format_double(candidates_[members[m]].position[0]) +
            ", " + format_double(candidates_[members[m]].position[1]) + ") not found in the mesh");
      if (winner[m] != claim[m]) continue;
      mine.push_back(m);
      mine.push_back(static_cast<double>(stencil[m].size()));
      for (const auto& [d, v] : stencil[m]) mine.insert(mine.end(), {static_cast<double>(d), v});
    }
    for (auto& s : stencil) s.clear();
    for (const auto& part : Utilities::MPI::all_gather(comm_, mine))
      for (std::size_t k = 0; k < part.size();) {
        const auto m = static_cast<unsigned>(part[k]);
        const auto n = static_cast<std::size_t>(part[k + 1]);
        for (std::size_t j = 0; j < n; ++j)
          stencil[m].emplace_back(static_cast<Dof>(part[k + 2 + 2 * j]), part[k + 3 + 2 * j]);
        k += 2 + 2 * n;
      }
  }
  for (unsigned m = 0; m < members.size(); ++m) {
    const Candidate& c = candidates_[members[m]];
    std::map<Dof, double> b{{c.dof, 1.0}};
    for (const auto& [d, v] : stencil[m]) b[d] += v;
    GapRow row{members[m], geo_.gap_offset(c.position), {}};
    row.b.emplace_back(c.dof, b.at(c.dof));  // own DoF first
    for (const auto& [d, v] : b)
      if (d != c.dof) row.b.emplace_back(d, v);
    rows_.push_back(std::move(row));
  }
  // The contact DoFs: candidates and stencils.
  std::vector<Dof> all;
  for (const auto& c : candidates_) all.push_back(c.dof);
  for (const auto& row : rows_)
    for (const auto& [d, v] : row.b) all.push_back(d);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  contact_.dofs = all;
  contact_.index.clear();
  for (unsigned k = 0; k < all.size(); ++k) contact_.index[all[k]] = k;
  contact_.owned = owned_;
  contact_.comm = comm_;
  active_.assign(rows_.size(), 0);
}

// CG with the AMG of K on the system with the contact lines eliminated
// (ConstrainedOperator), warm-started from u; u = P z + h, hanging nodes
// distributed. Returns the CG iterations.
unsigned DistributedCrossedCylinders::solve_contact(const std::vector<ContactLine>& lines,
                                                    TrilinosWrappers::MPI::Vector& u,
                                                    double tolerance) {
  const ConstrainedOperator a(matrix_, lines, contact_);
  const ConstrainedPreconditioner prec(amg_, lines, contact_);
  TrilinosWrappers::MPI::Vector h(owned_, comm_), y(owned_, comm_), b(owned_, comm_),
      z(owned_, comm_);
  a.expand(h, h, true);  // h: the inhomogeneities alone
  matrix_.vmult(y, h);
  a.condense(y, b);
  b *= -1.0;
  z = u;
  base_.set_zero(z);
  for (const auto& l : lines)
    if (owned_.is_element(l.dof)) z[l.dof] = 0.0;
  z.compress(VectorOperation::insert);
  SolverControl control(5000, tolerance * std::max(b.l2_norm(), 1e-300));
  SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
  cg.solve(a, z, b, prec);
  a.expand(z, u, true);
  base_.distribute(u);
  return control.last_step();
}

// The response to a unit load at the centre candidate, without contact (the
// row G(centre, :) of the dense solver, by symmetry of K): its u_z at the
// Hertz-load quadrature points serves finite_body_check.
void DistributedCrossedCylinders::centre_response() {
  TrilinosWrappers::MPI::Vector x(owned_, comm_), e(owned_, comm_);
  const Dof dc = candidates_[centre_].dof;
  if (owned_.is_element(dc)) e[dc] = 1.0;
  e.compress(VectorOperation::insert);
  SolverControl control(5000, cg_relative_tolerance);
  SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
  cg.solve(matrix_, x, e, amg_);
  base_.distribute(x);
  TrilinosWrappers::MPI::Vector xg(owned_, relevant_, comm_);
  xg = x;
  const QGauss<dim - 1> qload(2 * params_.fe_degree + 4);
  FEFaceValues<dim> fl(
      mapping_, fe_, qload,
      update_values | update_JxW_values | update_normal_vectors | update_quadrature_points);
  std::vector<Dof> dofs(fe_.n_dofs_per_cell());
  load_points_.clear();
  for_each_zone_face([&](const auto& cell, unsigned f) {
    cell->get_dof_indices(dofs);
    fl.reinit(cell, f);
    for (unsigned q = 0; q < qload.size(); ++q) {
      double w = 0;
      for (unsigned i = 0; i < dofs.size(); ++i)
        if (fe_.system_to_component_index(i).first == 2 && fe_.has_support_on_face(i, f))
          w += fl.shape_value(i, q) * xg[dofs[i]];
      load_points_.push_back(
          {fl.quadrature_point(q), fl.JxW(q) * std::abs(fl.normal_vector(q)[2]), w});
    }
  });
}

// Primal-dual active set on the displacement system (see the file comment).
bool DistributedCrossedCylinders::solve(double delta, CrossedCylindersPoint& point,
                                        unsigned& linear_iterations) {
  const unsigned nr = static_cast<unsigned>(rows_.size());
  std::unordered_map<Dof, unsigned> row_of;  // constrained DoF -> row
  for (unsigned j = 0; j < nr; ++j) row_of[rows_[j].b.front().first] = j;
  // Start from the geometric overlap, as the dense solver does.
  for (unsigned j = 0; j < nr; ++j) active_[j] = rows_[j].q - delta < 0;
  std::vector<double> lambda(nr, 0.0), gap(nr, 0.0);
  std::vector<double> uc, rc;  // u and residual at the contact DoFs
  unsigned it = 0;
  bool converged = false, tight = false;
  linear_iterations = 0;
  for (; it < params_.max_active_set_iterations && !converged; ++it) {
    // Components of active rows coupled through their stencils.
    std::vector<unsigned> parent(nr);
    std::iota(parent.begin(), parent.end(), 0u);
    const auto find = [&](unsigned a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    for (unsigned j = 0; j < nr; ++j) {
      if (!active_[j]) continue;
      for (std::size_t k = 1; k < rows_[j].b.size(); ++k)
        if (const auto o = row_of.find(rows_[j].b[k].first);
            o != row_of.end() && active_[o->second])
          parent[find(j)] = find(o->second);
    }
    std::map<unsigned, std::vector<unsigned>> components;
    for (unsigned j = 0; j < nr; ++j)
      if (active_[j]) components[find(j)].push_back(j);
    // u_C = B_CC^-1 (delta - q_C - B_CF u_F) per component; kept for lambda.
    std::vector<ContactLine> lines;
    std::vector<std::pair<std::vector<unsigned>, FullMatrix<double>>> inverses;
    for (const auto& [root, rows] : components) {
      const unsigned m = static_cast<unsigned>(rows.size());
      std::map<Dof, unsigned> in_c;
      for (unsigned a = 0; a < m; ++a) in_c[rows_[rows[a]].b.front().first] = a;
      FullMatrix<double> bcc(m, m);
      std::map<Dof, std::vector<double>> bcf;
      for (unsigned a = 0; a < m; ++a)
        for (const auto& [d, w] : rows_[rows[a]].b) {
          if (const auto ic = in_c.find(d); ic != in_c.end())
            bcc(a, ic->second) += w;
          else {
            auto& col = bcf[d];
            col.resize(m, 0.0);
            col[a] += w;
          }
        }
      FullMatrix<double> inv(m, m);
      inv.invert(bcc);
      for (unsigned a = 0; a < m; ++a) {
        ContactLine line{rows_[rows[a]].b.front().first, 0.0, {}};
        for (unsigned b = 0; b < m; ++b)
          line.inhomogeneity += inv(a, b) * (delta - rows_[rows[b]].q);
        for (const auto& [d, col] : bcf) {
          double v = 0;
          for (unsigned b = 0; b < m; ++b) v -= inv(a, b) * col[b];
          if (v != 0.0) line.entries.emplace_back(d, v);
        }
        lines.push_back(std::move(line));
      }
      inverses.emplace_back(rows, std::move(inv));
    }
    Timer cg_timer;
    const unsigned steps =
        solve_contact(lines, u_, tight ? cg_relative_tolerance : cg_search_tolerance);
    linear_iterations += steps;
    if (params_.verbose && Utilities::MPI::this_mpi_process(comm_) == 0)
      std::cerr << "  delta " << delta << " m, active-set iteration " << it << ": " << lines.size()
                << " active rows in " << components.size() << " components, CG " << steps
                << " its, " << cg_timer.wall_time() << " s\n";
    uc = contact_.gather(u_);
    // Residual K u at the contact DoFs (the rows of the condensed K are the
    // forces conjugate to the free DoFs, hanging nodes included).
    TrilinosWrappers::MPI::Vector ku(owned_, comm_);
    matrix_.vmult(ku, u_);
    rc = contact_.gather(ku);
    // Gaps of all rows; multipliers of the active ones: r_C = beta B_CC^T lambda_C.
    for (unsigned j = 0; j < nr; ++j) {
      double g = rows_[j].q - delta;
      for (const auto& [d, w] : rows_[j].b) g += w * uc[contact_.at(d)];
      gap[j] = g;
      lambda[j] = 0;
    }
    for (const auto& [rows, inv] : inverses)
      for (unsigned a = 0; a < rows.size(); ++a) {
        double l = 0;
        for (unsigned b = 0; b < rows.size(); ++b)
          l += inv(b, a) * rc[contact_.at(rows_[rows[b]].b.front().first)];
        lambda[rows[a]] = l / beta_;
      }
    converged = true;
    const double gap_tol = 1e-12 * delta;
    for (unsigned j = 0; j < nr; ++j) {
      const char next = active_[j] ? lambda[j] > 0 : gap[j] < -gap_tol;
      converged = converged && next == active_[j];
      active_[j] = next;
    }
    if (converged && !tight) {  // confirm the set with a tight solve
      converged = false;
      tight = true;
    }
  }
  // Force on A = beta sum_j lambda_j sum_k b_jk (its total contact force).
  double force = 0, pen = 0;
  for (unsigned j = 0; j < nr; ++j) {
    force += beta_ * lambda[j] * rows_[j].coefficient_sum();
    pen = std::max(pen, -gap[j]);
  }
  // Patch: the active rows' candidates and (both deforming, off the
  // bisector) their images, each with the candidate's tributary area.
  double area = 0, ext_m = 0, ext_p = 0;
  const double line_tol = 1e-9 * params_.radius;
  for (unsigned j = 0; j < nr; ++j) {
    if (!active_[j]) continue;
    const Candidate& cand = candidates_[rows_[j].candidate];
    const bool mirrored = !params_.rigid_partner && geo_.across(cand.position) > line_tol;
    area += (mirrored ? 2 : 1) * cand.area;
    const Point<dim> img = params_.rigid_partner ? cand.position : geo_.image(cand.position);
    for (const Point<dim>& p : {cand.position, img}) {
      const Point<dim> pa = geo_.quarter ? Point<dim>(std::abs(p[0]), std::abs(p[1]), p[2]) : p;
      const Point<dim> pb = geo_.quarter ? Point<dim>(-std::abs(p[0]), std::abs(p[1]), p[2]) : p;
      ext_m = std::max({ext_m, std::abs(geo_.along(pa)), std::abs(geo_.along(pb))});
      ext_p = std::max({ext_p, std::abs(geo_.across(pa)), std::abs(geo_.across(pb))});
    }
  }
  point = {delta, geo_.multiplicity * force, geo_.multiplicity * area, ext_m, ext_p, pen, it, 0.0,
           0.0};
  return converged;
}

// As CrossedCylindersProblem::finite_body_check, with w(0) = sum over the
// load points of p * jxw * (response to a unit centre load) (K symmetric).
void DistributedCrossedCylinders::finite_body_check(CrossedCylindersPoint& point) const {
  const auto w_centre = [&](const HertzEllipse& h, double p0) {
    double w0 = 0;
    for (const auto& lp : load_points_) {
      const double u = geo_.along(lp.x) / h.semi_axis_a, v = geo_.across(lp.x) / h.semi_axis_b;
      const double rho2 = u * u + v * v;
      if (rho2 < 1) w0 += p0 * std::sqrt(1 - rho2) * lp.jxw * lp.response;
    }
    return Utilities::MPI::sum(w0, comm_);
  };
  const auto fb =
      crossed::finite_body_hertz(params_.radius, params_.youngs_modulus, params_.poisson_ratio,
                                 geo_.theta, point.overlap, w_centre);
  point.bulk_compliance = fb.bulk_compliance;
  point.hertz_finite_body = fb.force;
}

CrossedCylindersResult DistributedCrossedCylinders::run() {
  Timer timer(comm_);
  CrossedCylindersResult res;
  res.refinement = refinement_;
  make_grid();
  setup_system();
  const bool talk = params_.verbose && Utilities::MPI::this_mpi_process(comm_) == 0;
  const auto phase = [&](const char* what) {
    if (talk) std::cerr << what << " done at " << timer.wall_time() << " s\n";
  };
  phase("mesh and DoFs");
  find_contact_candidates();
  find_gap_rows();
  phase("candidates and image stencils");
  assemble_system();
  phase("assembly and AMG");
  centre_response();
  res.setup_time_s = timer.wall_time();
  if (talk)
    std::cerr << triangulation_.n_global_active_cells() << " cells, " << dof_handler_.n_dofs()
              << " DoFs, " << candidates_.size() << " candidates, " << rows_.size()
              << " gap rows; set-up " << res.setup_time_s << " s\n";
  res.n_cells = triangulation_.n_global_active_cells();
  res.n_dofs = dof_handler_.n_dofs();
  res.n_candidates = static_cast<unsigned>(candidates_.size());
  res.min_cell_size = min_cell_size_;
  res.n_ranks = Utilities::MPI::n_mpi_processes(comm_);
  res.mesh = crossed::mesh_description(params_, geo_.quarter, refinement_, candidates_.size());
  for (const double ov : params_.overlaps) {
    CrossedCylindersPoint pt{};
    unsigned cg_steps = 0;
    const bool ok = solve(ov * params_.radius, pt, cg_steps);
    finite_body_check(pt);
    res.points.push_back(pt);
    res.linear_iterations += cg_steps;
    if (!ok) {
      res.finish(false, "active set did not settle at delta/r = " + format_double(ov),
                 timer.wall_time());
      return res;
    }
  }
  res.finish(true,
             "active set converged at all overlaps (distributed, " + std::to_string(res.n_ranks) +
                 " ranks)",
             timer.wall_time());
  res.contact_time_s = res.wall_time_s - res.setup_time_s;
  res.amg_setup_time_s = Utilities::MPI::max(cg_setup_s_, comm_);
  return res;
}

}  // namespace

CrossedCylindersResult run_crossed_cylinders_distributed(const CrossedCylindersParameters& params,
                                                         unsigned refinement) {
  if (const auto msg = params.validate(); !msg.empty())
    return refused_run<CrossedCylindersResult>(msg);
  DistributedCrossedCylinders problem(params, refinement, MPI_COMM_WORLD);
  return problem.run();
}

}  // namespace fiberdem::fem
