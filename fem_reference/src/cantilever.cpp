// Large-deflection cantilever, total Lagrangian, in the style of deal.II's
// step-44 (without the mixed fields): one class template on dim, run() ->
// make_grid, setup_system, assemble_system, solve, output_results.
//
// Equations. Reference configuration Omega_0, beam along the axial direction
// e_a = e_{dim-1}, load along e_t = e_{dim-2} (3D: axial z, load y; 2D plane
// stress: axial y, load x), clamp at x_a = 0; displacement u, F = I + Grad u,
// C = F^T F, E = (C - I)/2, J = det F.
// Weak form: find u with u = 0 on Gamma_clamp such that for all v
//   int_Omega0 P(F) : Grad v dV = int_Gamma_tip t0 . v dA,
// P = F S, t0 = (F_tip / A_tip) e_t a dead load (fixed in magnitude and
// direction), so the total end force is exactly F_tip = alpha E I / L^2
// (2D: per unit depth, I = h^3/12, A_tip = h).
// S from Saint Venant-Kirchhoff, S = lambda tr(E) I + 2 mu E (2D: lambda ->
// lambda*, see material_laws.hpp), or from the compressible neo-Hookean energy
// psi = mu/2 (tr C - 3) - mu ln J + lambda/2 (ln J)^2,
// S = mu (I - C^-1) + lambda ln J C^-1 (3D only).
// Newton: K du = -R with the consistent tangent, line search (solve_load_step).
#include "fiberdem_fem/cantilever.hpp"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>

#include "fe_helpers.hpp"
#include "fiberdem/elastica.hpp"
#include "material_laws.hpp"
#include "prm_helpers.hpp"

namespace fiberdem::fem {

using namespace dealii;

namespace {
constexpr types::boundary_id lateral_id = 0;
constexpr types::boundary_id clamp_id = 1;
constexpr types::boundary_id tip_id = 2;
constexpr types::manifold_id lateral_manifold_id = 1;

// The .prm entries (declared with their defaults and parsed by one list).
const auto entries = [](auto& v, CantileverParameters& p) {
  v.section("Geometry");
  v.entry("Section", p.section, "circle|plane stress rectangle",
          "circle: 3D cylinder of radius r; plane stress rectangle: 2D, height "
          "h = 2 r, forces per unit depth, Saint Venant-Kirchhoff only");
  v.entry("Radius", p.radius, "Fiber radius r [m]");
  v.entry("Length", p.length, "Beam length L from clamp to loaded face [m]");
  material_section(v, p.youngs_modulus, p.poisson_ratio);
  v.entry("Model", p.material, "neo-Hookean|Saint Venant-Kirchhoff",
          "Hyperelastic law (both reduce to Hooke's law for small strain)");
  v.section("Mesh");
  v.entry("Axial cells", p.axial_cells,
          "Cells along the axis at refinement 0 (doubled per --refine level)");
  v.entry("Cross-section refinements", p.cross_section_refinements,
          "3D: global refinements of the 5-cell disk; 2D: 2^N cells through the "
          "height (both at refinement 0)");
  v.entry("Polynomial degree", p.fe_degree, "Degree of the Lagrange elements (2 recommended)");
  v.section("Load");
  v.entry("Output loads", p.output_loads,
          "Values of alpha = F L^2/(E I) at which the tip is recorded, increasing");
  v.entry("Maximum load increment", p.max_load_increment, "Largest step in alpha");
  v.entry("Maximum cutbacks", p.max_cutbacks, "Times a failed load step may be halved");
  v.section("Solver");
  v.entry("Maximum Newton iterations", p.max_newton_iterations, "Per load step");
  v.entry("Residual tolerance", p.residual_tolerance, "|R| / |F_ext| at convergence");
  v.section("Output");
  v.entry("Write VTU", p.write_vtu,
          "Write <stem>_<step>.vtu and <stem>.pvd for ParaView, stem "
          "cantilever_refine<N> (3D) or cantilever_2d_refine<N> (2D)");
};
}  // namespace

std::string CantileverParameters::validate() const {
  if (section != "circle" && !plane_stress())
    return "Geometry/Section = " + section + ": must be circle or plane stress rectangle";
  if (plane_stress() && material != "Saint Venant-Kirchhoff")
    return "Geometry/Section = plane stress rectangle: needs Material/Model = Saint "
           "Venant-Kirchhoff (plane-stress " +
           material + " is not implemented)";
  if (!(radius > 0)) return broken_rule("Geometry/Radius", radius, "must be > 0");
  if (!(length > 2 * radius)) return broken_rule("Geometry/Length", length, "must be > 2 Radius");
  if (!(youngs_modulus > 0))
    return broken_rule("Material/Young's modulus", youngs_modulus, "must be > 0");
  if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
    return broken_rule("Material/Poisson's ratio", poisson_ratio, "must be in (-1, 0.5)");
  if (axial_cells < 1) return broken_rule("Mesh/Axial cells", axial_cells, "must be >= 1");
  if (cross_section_refinements > 4)
    return broken_rule("Mesh/Cross-section refinements", cross_section_refinements, "must be <= 4");
  if (fe_degree < 1 || fe_degree > 4)
    return broken_rule("Mesh/Polynomial degree", fe_degree, "must be in [1, 4]");
  if (output_loads.empty()) return "Load/Output loads: must not be empty";
  for (std::size_t i = 0; i < output_loads.size(); ++i)
    if (!(output_loads[i] > (i ? output_loads[i - 1] : 0.0)))
      return broken_rule("Load/Output loads", output_loads[i], "must be > 0 and increasing");
  if (!(max_load_increment > 0))
    return broken_rule("Load/Maximum load increment", max_load_increment, "must be > 0");
  if (max_newton_iterations < 1)
    return broken_rule("Solver/Maximum Newton iterations", max_newton_iterations, "must be >= 1");
  if (!(residual_tolerance > 0 && residual_tolerance < 1e-2))
    return broken_rule("Solver/Residual tolerance", residual_tolerance, "must be in (0, 1e-2)");
  return {};
}

ParameterList CantileverParameters::as_list() const {
  const std::string loads = format_doubles(output_loads);
  ParameterList list{
      {"section", plane_stress() ? "plane stress rectangle (2D)" : "circle (3D cylinder)"},
      {"radius", format_double(radius) + " m"}};
  if (plane_stress())
    list.emplace_back("thickness_h",
                      format_double(2 * radius) + " m (2 radius; forces per unit depth, N/m)");
  const ParameterList rest{
      {"length", format_double(length) + " m"},
      {"youngs_modulus", format_double(youngs_modulus) + " Pa"},
      {"poisson_ratio", format_double(poisson_ratio)},
      {"material", material},
      {"axial_cells_refine0", std::to_string(axial_cells)},
      {"cross_section_refinements", std::to_string(cross_section_refinements)},
      {"fe_degree", std::to_string(fe_degree)},
      {"output_loads_alpha", loads},
      {"max_load_increment_alpha", format_double(max_load_increment)},
      {"residual_tolerance", format_double(residual_tolerance)},
      {"gravity", "off"},
      {"load", plane_stress() ? "dead transverse traction F/h on the end face, F = alpha E I / "
                                "L^2 per unit depth, I = h^3/12"
                              : "dead vertical traction F/A on the end face, F = alpha E I / L^2"}};
  list.insert(list.end(), rest.begin(), rest.end());
  return list;
}

double CantileverParameters::second_moment_of_area() const {
  if (plane_stress()) return std::pow(2 * radius, 3) / 12.0;
  return std::numbers::pi * std::pow(radius, 4) / 4.0;
}

std::string cantilever_stem(const CantileverParameters& params, unsigned refinement) {
  return (params.plane_stress() ? "cantilever_2d_refine" : "cantilever_refine") +
         std::to_string(refinement);
}

CantileverParameters read_cantilever_parameters(const std::string& prm_file) {
  return read_parameters<CantileverParameters>(prm_file, entries);
}

std::string default_cantilever_prm() {
  return default_parameters_text<CantileverParameters>(entries);
}

namespace {

template <int dim>
class CantileverProblem {
 public:
  CantileverProblem(const CantileverParameters& params, unsigned refinement, std::string out_dir);
  CantileverResult run();

 private:
  void make_grid();
  void setup_system();
  // Residual R(u) always, the tangent K(u) when with_matrix; returns |R|.
  double assemble_system(bool with_matrix);
  bool solve_load_step(double alpha, unsigned& iterations);
  void solve();  // newton_update = -K^{-1} R
  Tensor<1, dim> tip_average_displacement() const;
  void output_results(unsigned step, double alpha);

  static constexpr unsigned axial = dim - 1;       // beam axis component
  static constexpr unsigned transverse = dim - 2;  // load component

  struct Scratch {
    Scratch(const Mapping<dim>& mapping, const FiniteElement<dim>& fe, const Quadrature<dim>& q,
            const Quadrature<dim - 1>& qf)
        : fe_values(mapping, fe, q, update_gradients | update_JxW_values),
          fe_face_values(mapping, fe, qf, update_values | update_JxW_values),
          grad_u(q.size()) {}
    Scratch(const Scratch& o)
        : fe_values(o.fe_values.get_mapping(), o.fe_values.get_fe(), o.fe_values.get_quadrature(),
                    o.fe_values.get_update_flags()),
          fe_face_values(o.fe_face_values.get_mapping(), o.fe_face_values.get_fe(),
                         o.fe_face_values.get_quadrature(), o.fe_face_values.get_update_flags()),
          grad_u(o.grad_u.size()) {}
    FEValues<dim> fe_values;
    FEFaceValues<dim> fe_face_values;
    std::vector<Tensor<2, dim>> grad_u;
  };
  struct Copy {
    FullMatrix<double> matrix;
    Vector<double> rhs;  // -R_cell
    std::vector<types::global_dof_index> dofs;
  };

  CantileverParameters params_;
  unsigned refinement_;
  std::string out_dir_;
  Material<dim> material_;
  double tip_force_ = 0.0;
  double tip_area_ = 0.0;
  double current_traction_ = 0.0;

  Triangulation<dim> triangulation_;
  FESystem<dim> fe_;
  MappingQCache<dim> mapping_;  // Q2 support points on the manifold, computed once
  DoFHandler<dim> dof_handler_;
  AffineConstraints<double> constraints_;
  SparsityPattern sparsity_;
  SparseMatrix<double> tangent_;
  Vector<double> solution_;
  Vector<double> newton_update_;
  Vector<double> rhs_;  // -R
  std::vector<std::pair<double, std::string>> pvd_records_;
};

template <int dim>
CantileverProblem<dim>::CantileverProblem(const CantileverParameters& params, unsigned refinement,
                                          std::string out_dir)
    : params_(params),
      refinement_(refinement),
      out_dir_(std::move(out_dir)),
      material_(make_material<dim>(params.material, params.youngs_modulus, params.poisson_ratio)),
      fe_(FE_Q<dim>(params.fe_degree), dim),
      mapping_(params.fe_degree),
      dof_handler_(triangulation_) {
  const double inertia = params_.second_moment_of_area();
  tip_force_ = params_.youngs_modulus * inertia / (params_.length * params_.length);  // per alpha
}

// 3D: a 5-cell disk (refined in 2D, then flattened) extruded along z; the
// lateral surface gets a cylindrical manifold so the Q2 mapping follows the
// circle. 2D: the rectangle [-r, r] x [0, L], 2^(N_cs + refine) cells through
// the height h = 2 r and axial_cells 2^refine along y.
template <int dim>
void CantileverProblem<dim>::make_grid() {
  const unsigned n_axial = params_.axial_cells << refinement_;
  if constexpr (dim == 3) {
    Triangulation<2> disk;
    GridGenerator::hyper_ball(disk, Point<2>(), params_.radius);
    disk.refine_global(params_.cross_section_refinements);
    Triangulation<2> flat_disk;
    GridGenerator::flatten_triangulation(disk, flat_disk);
    GridGenerator::extrude_triangulation(flat_disk, n_axial + 1, params_.length, triangulation_);
  } else {
    const unsigned n_height = 1u << (params_.cross_section_refinements + refinement_);
    GridGenerator::subdivided_hyper_rectangle(triangulation_, {n_height, n_axial},
                                              Point<dim>(-params_.radius, 0.0),
                                              Point<dim>(params_.radius, params_.length));
  }
  const double tol = 1e-6 * params_.radius;
  for (const auto& cell : triangulation_.active_cell_iterators())
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      const Point<dim> c = face->center();
      if (std::abs(c[axial]) < tol)
        face->set_boundary_id(clamp_id);
      else if (std::abs(c[axial] - params_.length) < tol)
        face->set_boundary_id(tip_id);
      else {
        face->set_boundary_id(lateral_id);
        if constexpr (dim == 3) face->set_all_manifold_ids(lateral_manifold_id);
      }
    }
  if constexpr (dim == 3)
    triangulation_.set_manifold(lateral_manifold_id, CylindricalManifold<dim>(axial));
}

template <int dim>
void CantileverProblem<dim>::setup_system() {
  mapping_.initialize(MappingQ<dim>(params_.fe_degree), triangulation_);
  dof_handler_.distribute_dofs(fe_);
  constraints_.clear();
  VectorTools::interpolate_boundary_values(mapping_, dof_handler_, clamp_id,
                                           Functions::ZeroFunction<dim>(dim), constraints_);
  close_and_size_system(dof_handler_, constraints_, sparsity_, tangent_);
  solution_.reinit(dof_handler_.n_dofs());
  newton_update_.reinit(dof_handler_.n_dofs());
  rhs_.reinit(dof_handler_.n_dofs());

  // Discrete end-face area, so that sum of tractions = F exactly.
  const QGauss<dim - 1> qf(params_.fe_degree + 1);
  FEFaceValues<dim> fv(mapping_, fe_, qf, update_JxW_values);
  tip_area_ = 0.0;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == tip_id) {
        fv.reinit(cell, f);
        for (unsigned q = 0; q < qf.size(); ++q) tip_area_ += fv.JxW(q);
      }
}

template <int dim>
double CantileverProblem<dim>::assemble_system(bool with_matrix) {
  if (with_matrix) tangent_ = 0;
  rhs_ = 0;
  const QGauss<dim> quad(params_.fe_degree + 1);
  const QGauss<dim - 1> quad_face(params_.fe_degree + 1);
  const unsigned n = fe_.n_dofs_per_cell();

  auto worker = [&](const typename DoFHandler<dim>::active_cell_iterator& cell, Scratch& s,
                    Copy& c) {
    c.matrix.reinit(with_matrix ? n : 0, with_matrix ? n : 0);
    c.rhs.reinit(n);
    c.dofs.resize(n);
    cell->get_dof_indices(c.dofs);
    s.fe_values.reinit(cell);
    const FEValuesExtractors::Vector u_ex(0);
    s.fe_values[u_ex].get_function_gradients(solution_, s.grad_u);
    std::vector<SymmetricTensor<2, dim>> dE(n), dS(n);
    std::vector<Tensor<1, dim>> grad_phi(n);
    std::vector<unsigned> comp(n);
    for (unsigned i = 0; i < n; ++i) comp[i] = fe_.system_to_component_index(i).first;
    for (unsigned q = 0; q < quad.size(); ++q) {
      const Tensor<2, dim> F = unit_symmetric_tensor<dim>() + s.grad_u[q];
      const MaterialPoint<dim> mp = material_.evaluate(F);
      const double jxw = s.fe_values.JxW(q);
      for (unsigned i = 0; i < n; ++i) {
        // Grad phi_i = e_c (x) g: dE_i = sym(F^T Grad phi_i) = sym(F_c (x) g).
        grad_phi[i] = s.fe_values.shape_grad_component(i, q, comp[i]);
        Tensor<1, dim> f_row;
        for (unsigned k = 0; k < dim; ++k) f_row[k] = F[comp[i]][k];
        dE[i] = symmetrize(outer_product(f_row, grad_phi[i]));
        // P : Grad phi_i = (F S)_{c,:} . g
        c.rhs(i) -= (F * mp.S)[comp[i]] * grad_phi[i] * jxw;
        if (with_matrix) dS[i] = material_.tangent_times(mp, dE[i]);
      }
      if (!with_matrix) continue;
      for (unsigned i = 0; i < n; ++i) {
        const Tensor<1, dim> S_g = mp.S * grad_phi[i];
        for (unsigned j = 0; j <= i; ++j) {
          double k = dE[i] * dS[j];
          if (comp[i] == comp[j]) k += grad_phi[j] * S_g;  // geometric stiffness
          c.matrix(i, j) += k * jxw;
        }
      }
    }
    if (with_matrix)
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = i + 1; j < n; ++j) c.matrix(i, j) = c.matrix(j, i);
    // Dead traction on the end face: R -= int t0 . v dA.
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == tip_id) {
        s.fe_face_values.reinit(cell, f);
        for (unsigned q = 0; q < quad_face.size(); ++q)
          for (unsigned i = 0; i < n; ++i)
            if (comp[i] == transverse)
              c.rhs(i) +=
                  current_traction_ * s.fe_face_values.shape_value(i, q) * s.fe_face_values.JxW(q);
      }
  };
  auto copier = [&](const Copy& c) {
    if (with_matrix)
      constraints_.distribute_local_to_global(c.matrix, c.rhs, c.dofs, tangent_, rhs_);
    else
      constraints_.distribute_local_to_global(c.rhs, c.dofs, rhs_);
  };
  WorkStream::run(dof_handler_.begin_active(), dof_handler_.end(), worker, copier,
                  Scratch(mapping_, fe_, quad, quad_face), Copy());
  return rhs_.l2_norm();
}

template <int dim>
void CantileverProblem<dim>::solve() {
  SparseDirectUMFPACK direct;
  direct.initialize(tangent_);
  direct.vmult(newton_update_, rhs_);
  constraints_.distribute(newton_update_);
}

// Newton with a line search on the directional derivative of the potential
// energy, g(s) = du . (-R(u + s du)), not on |R|: for a slender beam the
// axial stiffness is ~4 (L/r)^2 = 1e4 times the bending one, so |R| of a full,
// perfectly good Newton step is dominated by the axial force of the rotation
// (quadratic in s) and a |R| merit function would stall. Accept s when
// |g(s)| <= 0.8 |g(0)| (Crisfield), else take the secant root in [0.1, 1].
//
// Convergence: |R| <= tol max(|alpha|, 1) F(alpha = 1), or, once the
// iterations are used up, stagnation at the round-off floor. That floor is not
// eps x the internal forces: S comes from E = (F^T F - I)/2 with F = I +
// Grad u, so E (strains ~1e-3) carries an absolute round-off of ~eps |F|^2
// (and more from the cancellation in Grad u at large |u|). Measured on 2D
// refine 3 (10,626 DoFs): |R| stalls at 2.3-2.8e-9 N/m at alpha = 0.5, 4.5e-9
// at 1, 6.6e-9 at 2, 7.2e-9 at 3 -- 4e4 x eps x sum|P : Grad phi| (no modest
// factor on that scale would do), 6-18 x eps (lambda + 2 mu) |C| |F| |Grad phi|
// dV (drifting with alpha), 0.01 x the same with the |u| cancellation term.
// The Newton update is the better witness: at the floor a full step only
// redraws noise, |du| = 1-26 eps |u| (refine 0, 1, 3, alpha 0.25-10), while
// the last quadratic step before it measured >= 300 eps |u|, mostly 5e5-2e8.
// So after the last iteration a load step whose last step was a full (s = 1)
// one with |du| <= 100 eps |u| and |R| <= 10 x the tolerance is accepted too:
// the |R| guard keeps a tiny du along the axis (stiffness 1e4 x bending, so a
// sizeable |R| gives a small |du| there) from passing and bounds the loosening
// to one decade, for states Newton cannot improve. Testing it only after the
// loop, not at every iteration, costs the remaining iterations on a stalled
// step (refine 3: +4 s) but leaves every step that the residual test accepts
// untouched (accepting at the first floor iterate moved 2D refine 2 by 3e-15:
// at alpha = 1, |R| = 2.13e-9 > 2.03e-9, the next iterate passes). 3D refine 0
// and 2D refine 0-1 are bitwise unchanged; 2D refine 2 formerly failed the
// alpha = 1 step (30 iterations at 2.2-2.5e-9) and cut back, now it accepts it,
// and its rows moved by <= 1.3e-15 (5.8e-15 relative).
template <int dim>
bool CantileverProblem<dim>::solve_load_step(double alpha, unsigned& iterations) {
  current_traction_ = alpha * tip_force_ / tip_area_;
  // |R| is judged against max(|F|, F(alpha = 1)): at very small loads the
  // round-off of the internal forces (axial stiffness 1e4 x bending) would
  // otherwise sit above a purely relative tolerance.
  const double f_norm = std::max(std::abs(alpha), 1.0) * tip_force_;
  const double r_tol = params_.residual_tolerance * f_norm;
  constexpr double floor_du = 100 * std::numeric_limits<double>::epsilon();
  constexpr double floor_r = 10.0;  // x r_tol
  const Vector<double> start = solution_;
  bool at_floor = false;  // the last Newton step was a full one of round-off size
  double r = assemble_system(true);
  for (unsigned it = 0; it < params_.max_newton_iterations; ++it) {
    if (r <= r_tol) return true;
    if (params_.verbose) std::cerr << "  alpha " << alpha << " it " << it << " |R| " << r << "\n";
    solve();
    ++iterations;
    const Vector<double> base = solution_;
    const double g0 = newton_update_ * rhs_;
    double s = 1.0;
    bool have_matrix = false;
    for (unsigned ls = 0; ls < 5; ++ls) {
      solution_ = base;
      solution_.add(s, newton_update_);
      have_matrix = ls == 0;  // the full step is accepted almost always
      r = assemble_system(have_matrix);
      const double g = newton_update_ * rhs_;
      if (!std::isfinite(r)) {
        s *= 0.25;  // an element inverted: back off hard
        continue;
      }
      if (std::abs(g) <= 0.8 * std::abs(g0) || g0 == g) break;
      s = std::clamp(s * g0 / (g0 - g), 0.1 * s, s);
    }
    if (!std::isfinite(r)) break;
    at_floor = s == 1.0 && newton_update_.l2_norm() <= floor_du * solution_.l2_norm();
    if (!have_matrix || s != 1.0) r = assemble_system(true);
  }
  if (r <= r_tol) return true;
  if (at_floor && r <= floor_r * r_tol) {
    if (params_.verbose)
      std::cerr << "  alpha " << alpha << " |R| " << r
                << " accepted at the round-off floor (|du| <= 100 eps |u|)\n";
    return true;
  }
  solution_ = start;
  return false;
}

template <int dim>
Tensor<1, dim> CantileverProblem<dim>::tip_average_displacement() const {
  const QGauss<dim - 1> qf(params_.fe_degree + 1);
  FEFaceValues<dim> fv(mapping_, fe_, qf, update_values | update_JxW_values);
  std::vector<Tensor<1, dim>> u(qf.size());
  Tensor<1, dim> sum;
  double area = 0.0;
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const auto f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == tip_id) {
        fv.reinit(cell, f);
        fv[FEValuesExtractors::Vector(0)].get_function_values(solution_, u);
        for (unsigned q = 0; q < qf.size(); ++q) {
          sum += u[q] * fv.JxW(q);
          area += fv.JxW(q);
        }
      }
  return sum / area;
}

template <int dim>
void CantileverProblem<dim>::output_results(unsigned step, double alpha) {
  if (out_dir_.empty() || !params_.write_vtu) return;
  DataOut<dim> data_out;
  data_out.attach_dof_handler(dof_handler_);
  add_vector_field(data_out, solution_, "displacement");
  data_out.build_patches(mapping_, params_.fe_degree, DataOut<dim>::curved_inner_cells);
  write_vtu_step(data_out, out_dir_, cantilever_stem(params_, refinement_), step, alpha,
                 pvd_records_);
}

template <int dim>
CantileverResult CantileverProblem<dim>::run() {
  Timer timer;
  CantileverResult res;
  res.refinement = refinement_;
  make_grid();
  setup_system();
  res.n_cells = triangulation_.n_active_cells();
  res.n_dofs = dof_handler_.n_dofs();
  const unsigned n_axial = params_.axial_cells << refinement_;
  const std::string per_section = std::to_string(triangulation_.n_active_cells() / n_axial);
  res.mesh =
      (dim == 3 ? "extruded disk, " + per_section + " cells per cross-section x "
                : "plane-stress rectangle, " + per_section + " cells through the height x ") +
      std::to_string(n_axial) + " axial, Q" + std::to_string(params_.fe_degree) +
      " elements and mapping";
  double alpha = 0.0;
  unsigned step = 0;
  unsigned its_since_output = 0;
  output_results(step++, 0.0);
  for (const double target : params_.output_loads) {
    while (alpha < target) {
      double inc = std::min(params_.max_load_increment, target - alpha);
      unsigned cutbacks = 0;
      while (!solve_load_step(alpha + inc, its_since_output)) {
        if (++cutbacks > params_.max_cutbacks) {
          res.finish(false,
                     "Newton failed at alpha = " + format_double(alpha + inc) + " after " +
                         std::to_string(params_.max_cutbacks) + " cutbacks",
                     timer.wall_time());
          return res;
        }
        inc *= 0.5;
      }
      alpha += inc;
      ++res.load_steps;
    }
    const Tensor<1, dim> u = tip_average_displacement();
    res.points.push_back(
        {target, u[transverse] / params_.length, -u[axial] / params_.length, its_since_output});
    res.newton_iterations += its_since_output;
    its_since_output = 0;
    output_results(step++, target);
  }
  res.finish(true, "converged at all output loads", timer.wall_time());
  return res;
}

}  // namespace

CantileverResult run_cantilever(const CantileverParameters& params, unsigned refinement,
                                const std::string& out_dir) {
  if (const auto msg = params.validate(); !msg.empty()) return refused_run<CantileverResult>(msg);
  if (params.plane_stress()) {
    CantileverProblem<2> problem(params, refinement, out_dir);
    return problem.run();
  }
  CantileverProblem<3> problem(params, refinement, out_dir);
  return problem.run();
}

CsvTable cantilever_table(const CantileverParameters& params, const CantileverResult& result) {
  CsvTable t;
  if (params.plane_stress()) {
    t.comments.push_back(
        "fiberdem-fem cantilever: 2D plane-stress total-Lagrangian "
        "large-deflection cantilever (per unit depth)");
    t.comments.push_back(
        "clamp: u = 0 on y = 0; tip: dead transverse (x) traction; y0 "
        "(x-displacement) and shortening are end-face averages");
  } else {
    t.comments.push_back(
        "fiberdem-fem cantilever: 3D total-Lagrangian large-deflection cantilever");
    t.comments.push_back(
        "clamp: u = 0 on z = 0; tip: dead vertical traction; y0 and shortening "
        "are end-face averages");
  }
  for (const auto& [k, v] : params.as_list()) t.comments.push_back(k + " = " + v);
  t.comments.push_back("refinement = " + std::to_string(result.refinement));
  t.comments.push_back("mesh = " + result.mesh + ", " + std::to_string(result.n_cells) +
                       " cells, " + std::to_string(result.n_dofs) + " DoFs");
  t.comments.push_back("date = " + utc_timestamp());
  t.comments.push_back("deal.II = " + dealii_version());
  t.comments.push_back(
      "elastica_y0_over_L = inextensible Euler-Bernoulli reference "
      "(fiberdem/elastica.hpp)");
  t.header = {"alpha", "y0_over_L", "shortening_over_L", "elastica_y0_over_L",
              "elastica_shortening_over_L"};
  for (const auto& p : result.points) {
    const auto e = fiberdem::elastica_tip_load(p.alpha);
    t.rows.push_back({p.alpha, p.y0_over_L, p.shortening_over_L, e.y0_over_L, e.shortening_over_L});
  }
  return t;
}

std::string cantilever_summary_json(const CantileverParameters& params,
                                    const CantileverResult& result) {
  std::ostringstream s;
  open_summary_json(s, "cantilever", result);
  summary_json_mesh(s, result);
  s << ",\n  \"load_steps\": " << result.load_steps
    << ",\n  \"newton_iterations\": " << result.newton_iterations
    << ",\n  \"wall_time_s\": " << format_double(result.wall_time_s) << ",\n  \"section\": \""
    << params.section << "\",\n  \"material\": \"" << params.material << "\"";
  open_summary_json_points(s);
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const auto& p = result.points[i];
    const auto e = fiberdem::elastica_tip_load(p.alpha);
    s << (i ? "," : "") << "\n    {\"alpha\": " << format_double(p.alpha)
      << ", \"y0_over_L\": " << format_double(p.y0_over_L)
      << ", \"shortening_over_L\": " << format_double(p.shortening_over_L)
      << ", \"elastica_y0_over_L\": " << format_double(e.y0_over_L)
      << ", \"relative_error_y0\": " << format_double(p.y0_over_L / e.y0_over_L - 1.0)
      << ", \"newton_iterations\": " << p.newton_iterations << "}";
  }
  close_summary_json(s);
  return s.str();
}

}  // namespace fiberdem::fem
