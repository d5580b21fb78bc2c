#pragma once
// deal.II glue the programs share: graded refinement around the contact,
// the sparse system's set-up, and the VTU + PVD output of one load step.
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_component_interpretation.h>
#include <deal.II/numerics/data_out.h>

#include <cmath>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace fiberdem::fem {

// `levels` passes of refinement; pass k refines the active cells for which
// inside(cell, radius_k) holds, radius_k geometric from r_out (k = 0) to
// r_in (k = levels - 1), so the cells shrink towards the contact.
template <class Triangulation, class Inside>
void refine_graded(Triangulation& tria, unsigned levels, double r_out, double r_in,
                   Inside inside) {
  for (unsigned k = 0; k < levels; ++k) {
    const double radius =
        levels == 1 ? r_out : r_out * std::pow(r_in / r_out, static_cast<double>(k) / (levels - 1));
    for (const auto& cell : tria.active_cell_iterators())
      if (inside(cell, radius)) cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
  }
}

// Closes the constraints and sizes matrix on the DoFs' sparsity pattern
// (constrained entries left out).
template <int dim>
void close_and_size_system(const dealii::DoFHandler<dim>& dof_handler,
                           dealii::AffineConstraints<double>& constraints,
                           dealii::SparsityPattern& sparsity,
                           dealii::SparseMatrix<double>& matrix) {
  constraints.close();
  dealii::DynamicSparsityPattern dsp(dof_handler.n_dofs());
  dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
  sparsity.copy_from(dsp);
  matrix.reinit(sparsity);
}

// Adds v, a dim-component nodal field (displacement, contact force), as one vector named name.
template <int dim>
void add_vector_field(dealii::DataOut<dim>& data_out, const dealii::Vector<double>& v,
                      const std::string& name) {
  const std::vector<std::string> names(dim, name);
  const std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation> interp(
      dim, dealii::DataComponentInterpretation::component_is_part_of_vector);
  data_out.add_data_vector(v, names, dealii::DataOut<dim>::type_dof_data, interp);
}

// Writes dir/<stem>_<step, 3 digits>.vtu from the built patches and rewrites
// dir/<stem>.pvd with it appended at `time` (the load parameter).
template <int dim>
void write_vtu_step(const dealii::DataOut<dim>& data_out, const std::string& dir,
                    const std::string& stem, unsigned step, double time,
                    std::vector<std::pair<double, std::string>>& pvd_records) {
  const std::string name = stem + "_" + dealii::Utilities::int_to_string(step, 3) + ".vtu";
  std::ofstream out(dir + "/" + name);
  data_out.write_vtu(out);
  pvd_records.emplace_back(time, name);
  std::ofstream pvd(dir + "/" + stem + ".pvd");
  dealii::DataOutBase::write_pvd_record(pvd, pvd_records);
}

}  // namespace fiberdem::fem
