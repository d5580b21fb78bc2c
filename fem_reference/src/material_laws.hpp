#pragma once
// Hyperelastic laws in the reference configuration (internal to fem_reference).
// S = dpsi/dE (2nd Piola-Kirchhoff) and the material tangent C = dS/dE applied
// to an increment dE, which is all a total-Lagrangian Newton step needs.
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <cmath>
#include <limits>
#include <string>

namespace fiberdem::fem {

struct MaterialPoint {
  dealii::SymmetricTensor<2, 3> S;     // 2nd Piola-Kirchhoff stress
  dealii::SymmetricTensor<2, 3> Cinv;  // C^-1 (neo-Hookean only)
  double ln_j = 0.0;
};

class Material {
 public:
  enum class Kind { neo_hookean, saint_venant_kirchhoff };
  Material(Kind kind, double e, double nu)
      : kind_(kind), lambda_(e * nu / ((1 + nu) * (1 - 2 * nu))), mu_(e / (2 * (1 + nu))) {}

  MaterialPoint evaluate(const dealii::Tensor<2, 3>& F) const {
    using namespace dealii;
    MaterialPoint m;
    const SymmetricTensor<2, 3> C = symmetrize(transpose(F) * F);
    const SymmetricTensor<2, 3> I = unit_symmetric_tensor<3>();
    if (kind_ == Kind::saint_venant_kirchhoff) {
      const SymmetricTensor<2, 3> E = 0.5 * (C - I);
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
  dealii::SymmetricTensor<2, 3> tangent_times(const MaterialPoint& m,
                                              const dealii::SymmetricTensor<2, 3>& dE) const {
    using namespace dealii;
    if (kind_ == Kind::saint_venant_kirchhoff)
      return lambda_ * trace(dE) * unit_symmetric_tensor<3>() + 2 * mu_ * dE;
    const Tensor<2, 3> ci(m.Cinv);
    const Tensor<2, 3> cdc = ci * Tensor<2, 3>(dE) * ci;
    return lambda_ * (m.Cinv * dE) * m.Cinv + 2 * (mu_ - lambda_ * m.ln_j) * symmetrize(cdc);
  }

 private:
  Kind kind_;
  double lambda_, mu_;
};

inline Material make_material(const std::string& name, double e, double nu) {
  return Material(name == "Saint Venant-Kirchhoff" ? Material::Kind::saint_venant_kirchhoff
                                                   : Material::Kind::neo_hookean,
                  e, nu);
}

}  // namespace fiberdem::fem
