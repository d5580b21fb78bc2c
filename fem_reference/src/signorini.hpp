#pragma once
// Condensed frictionless contact (internal to fem_reference): the linear
// complementarity problem f >= 0, g = q + M f >= 0, f g = 0 for nodal contact
// forces f and gaps g, M symmetric positive definite (a compliance). Shared
// by the crossed- and parallel-cylinder programs.
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace fiberdem::fem {

struct SignoriniSolution {
  dealii::Vector<double> f, g;
  unsigned iterations = 0;  // active-set iterations, plus Gauss-Seidel sweeps if used
  bool converged = false;
};

// Primal-dual active set (the active set starts where q < 0; f and g are
// scaled against each other by n / |M|_F), at most max_active_set_iterations;
// if it has not settled (it can cycle between neighbours of the patch edge),
// projected Gauss-Seidel from its last iterate, convergent for symmetric
// positive definite M.
inline SignoriniSolution solve_signorini(const dealii::FullMatrix<double>& m,
                                         const dealii::Vector<double>& q,
                                         unsigned max_active_set_iterations) {
  const unsigned nc = q.size();
  SignoriniSolution s;
  s.f.reinit(nc);
  s.g = q;
  dealii::Vector<double>& f = s.f;
  dealii::Vector<double>& g = s.g;
  std::vector<bool> active(nc), previous(nc);
  for (unsigned i = 0; i < nc; ++i) active[i] = q(i) < 0;
  const double c = 1.0 / (m.frobenius_norm() / nc);  // scale between f and g
  unsigned it = 0;
  bool converged = false;
  for (; it < max_active_set_iterations && !converged; ++it) {
    std::vector<unsigned> ids;
    for (unsigned i = 0; i < nc; ++i)
      if (active[i]) ids.push_back(i);
    const unsigned na = static_cast<unsigned>(ids.size());
    f = 0;
    if (na > 0) {
      dealii::LAPACKFullMatrix<double> a(na, na);
      dealii::Vector<double> b(na);
      for (unsigned i = 0; i < na; ++i) {
        b(i) = -q(ids[i]);
        for (unsigned j = 0; j < na; ++j) a(i, j) = m(ids[i], ids[j]);
      }
      a.compute_lu_factorization();
      a.solve(b);
      for (unsigned i = 0; i < na; ++i) f(ids[i]) = b(i);
    }
    g = q;
    m.vmult_add(g, f);
    previous = active;
    for (unsigned i = 0; i < nc; ++i) active[i] = f(i) - c * g(i) > 0;
    converged = active == previous;
  }
  if (!converged) {
    for (unsigned sweep = 0; sweep < 100000 && !converged; ++sweep) {
      double change = 0, scale = 0;
      for (unsigned i = 0; i < nc; ++i) {
        double gi = q(i);
        for (unsigned j = 0; j < nc; ++j) gi += m(i, j) * f(j);
        const double fi = std::max(0.0, f(i) - gi / m(i, i));
        change = std::max(change, std::abs(fi - f(i)));
        scale = std::max(scale, fi);
        f(i) = fi;
      }
      converged = change <= 1e-12 * scale;
      ++it;
    }
    g = q;
    m.vmult_add(g, f);
  }
  s.iterations = it;
  s.converged = converged;
  return s;
}

}  // namespace fiberdem::fem
