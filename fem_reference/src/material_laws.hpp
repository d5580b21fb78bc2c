#pragma once
// Hyperelastic laws in the reference configuration (internal to fem_reference).
// S = dpsi/dE (2nd Piola-Kirchhoff) and the material tangent C = dS/dE applied
// to an increment dE, which is all a total-Lagrangian Newton step needs.
// dim = 3: the full 3D laws. dim = 2: plane stress, Saint Venant-Kirchhoff
// only (make_material<2> swaps lambda for the plane-stress lambda*).
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fiberdem::fem {

template <int dim>
struct MaterialPoint {
  dealii::SymmetricTensor<2, dim> S;     // 2nd Piola-Kirchhoff stress
  dealii::SymmetricTensor<2, dim> Cinv;  // C^-1 (neo-Hookean only)
  double ln_j = 0.0;
};

template <int dim>
class Material {
 public:
  enum class Kind { neo_hookean, saint_venant_kirchhoff };
  // lambda, mu: the Lame constants the law uses (in 2D the plane-stress ones).
  Material(Kind kind, double lambda, double mu) : kind_(kind), lambda_(lambda), mu_(mu) {}

  MaterialPoint<dim> evaluate(const dealii::Tensor<2, dim>& F) const {
    using namespace dealii;
    MaterialPoint<dim> m;
    const SymmetricTensor<2, dim> C = symmetrize(transpose(F) * F);
    const SymmetricTensor<2, dim> I = unit_symmetric_tensor<dim>();
    if (kind_ == Kind::saint_venant_kirchhoff) {
      const SymmetricTensor<2, dim> E = 0.5 * (C - I);
      m.S = lambda_ * trace(E) * I + 2 * mu_ * E;
      return m;
    }
    const double j = determinant(F);
    if (!(j > 0)) {  // inverted element: poison the residual, the line search backs off
      m.S = std::numeric_limits<double>::quiet_NaN() * I;
      return m;
    }
    m.Cinv = invert(C);
    m.ln_j = std::log(j);
    m.S = mu_ * (I - m.Cinv) + lambda_ * m.ln_j * m.Cinv;
    return m;
  }

  // dS = C : dE.  SVK: lambda tr(dE) I + 2 mu dE.
  // neo-Hookean: lambda (C^-1 : dE) C^-1 + 2 (mu - lambda ln J) C^-1 dE C^-1.
  dealii::SymmetricTensor<2, dim> tangent_times(const MaterialPoint<dim>& m,
                                                const dealii::SymmetricTensor<2, dim>& dE) const {
    using namespace dealii;
    if (kind_ == Kind::saint_venant_kirchhoff)
      return lambda_ * trace(dE) * unit_symmetric_tensor<dim>() + 2 * mu_ * dE;
    const Tensor<2, dim> ci(m.Cinv);
    const Tensor<2, dim> cdc = ci * Tensor<2, dim>(dE) * ci;
    return lambda_ * (m.Cinv * dE) * m.Cinv + 2 * (mu_ - lambda_ * m.ln_j) * symmetrize(cdc);
  }

 private:
  Kind kind_;
  double lambda_, mu_;
};

// dim = 3: lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)).
// dim = 2, plane stress (S_i3 = 0), exact for Saint Venant-Kirchhoff because S
// is linear in E: S33 = lambda (tr E_2D + E33) + 2 mu E33 = 0 gives
// E33 = -lambda tr(E_2D) / (lambda + 2 mu), so S_ab = lambda* tr(E_2D) d_ab +
// 2 mu E_ab with lambda* = 2 lambda mu / (lambda + 2 mu) (E13 = E23 = 0 and
// S13 = S23 = 0 are consistent). The 2D neo-Hookean would need S33 = 0 solved
// per point; it is refused (CantileverParameters::validate) and throws here.
template <int dim>
Material<dim> make_material(const std::string& name, double e, double nu) {
  static_assert(dim == 2 || dim == 3);
  const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu));
  const double mu = e / (2 * (1 + nu));
  const auto kind = name == "Saint Venant-Kirchhoff" ? Material<dim>::Kind::saint_venant_kirchhoff
                                                     : Material<dim>::Kind::neo_hookean;
  if constexpr (dim == 3) {
    return Material<dim>(kind, lambda, mu);
  } else {
    if (kind != Material<dim>::Kind::saint_venant_kirchhoff)
      throw std::logic_error("plane stress is implemented for Saint Venant-Kirchhoff only");
    return Material<dim>(kind, 2 * lambda * mu / (lambda + 2 * mu), mu);
  }
}

}  // namespace fiberdem::fem
