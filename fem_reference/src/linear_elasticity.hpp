#pragma once
// Small-strain isotropic linear elasticity (internal to fem_reference): the
// stiffness K_ij = int (lambda div phi_i div phi_j + 2 mu eps_i : eps_j) dV
// with the 3D Lame constants of E and nu. In 2D this is plane strain
// (eps_zz = 0). Shared by the crossed- and parallel-cylinder programs.
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>

#include <vector>

namespace fiberdem::fem {

// The element matrix of one cell (fv reinit'ed on it), lambda and mu the Lame
// constants; eps and div are scratch of n_dofs_per_cell entries.
template <int dim>
void linear_elastic_cell_matrix(const dealii::FEValues<dim>& fv, double lambda, double mu,
                                std::vector<dealii::SymmetricTensor<2, dim>>& eps,
                                std::vector<double>& div, dealii::FullMatrix<double>& cell_matrix) {
  const dealii::FEValuesExtractors::Vector u(0);
  const unsigned n = fv.get_fe().n_dofs_per_cell();
  cell_matrix = 0;
  for (unsigned q = 0; q < fv.n_quadrature_points; ++q) {
    for (unsigned i = 0; i < n; ++i) {
      eps[i] = fv[u].symmetric_gradient(i, q);
      div[i] = trace(eps[i]);
    }
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j <= i; ++j)
        cell_matrix(i, j) += (lambda * div[i] * div[j] + 2 * mu * (eps[i] * eps[j])) * fv.JxW(q);
  }
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = i + 1; j < n; ++j) cell_matrix(i, j) = cell_matrix(j, i);
}

// Adds the element matrices into `stiffness` (already sized on the sparsity
// pattern of `constraints`) with Gauss quadrature of degree + 1 points.
template <int dim>
void assemble_linear_elastic_stiffness(const dealii::Mapping<dim>& mapping,
                                       const dealii::DoFHandler<dim>& dof_handler,
                                       unsigned fe_degree, double youngs, double poisson,
                                       const dealii::AffineConstraints<double>& constraints,
                                       dealii::SparseMatrix<double>& stiffness) {
  using namespace dealii;
  const double e = youngs, nu = poisson;
  const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu)), mu = e / (2 * (1 + nu));
  const QGauss<dim> quad(fe_degree + 1);
  const FiniteElement<dim>& fe = dof_handler.get_fe();
  FEValues<dim> fv(mapping, fe, quad, update_gradients | update_JxW_values);
  const unsigned n = fe.n_dofs_per_cell();
  FullMatrix<double> cell_matrix(n, n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<SymmetricTensor<2, dim>> eps(n);
  std::vector<double> div(n);
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    fv.reinit(cell);
    linear_elastic_cell_matrix(fv, lambda, mu, eps, div, cell_matrix);
    cell->get_dof_indices(dofs);
    constraints.distribute_local_to_global(cell_matrix, dofs, stiffness);
  }
}

}  // namespace fiberdem::fem
