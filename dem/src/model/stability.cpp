#include "fiberdem/model/stability.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>

namespace fiberdem {

double fiber_max_frequency(const BondParams& p, const std::vector<double>& mass,
                           const std::vector<double>& inertia,
                           const std::vector<bool>& fixed_translation,
                           const std::vector<bool>& fixed_rotation) {
  const auto n = static_cast<Eigen::Index>(mass.size());
  const Eigen::Index ndof = 6 * n;
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(ndof, ndof);
  // Straight fiber along x. Bond DOFs q = [u_i, th_i, u_j, th_j] (12).
  // Energy terms 1/2 K (B q)^2 with B rows:
  //   axial: (u_j - u_i).x ; shear (y, z): midpoint relative displacement
  //   u_j + th_j x (-l/2 e) - u_i - th_i x (l/2 e) ; twist: (th_j - th_i).x ;
  //   bend (y, z): (th_j - th_i).{y,z}.
  const double h = 0.5 * p.rest_length;
  for (Eigen::Index b = 0; b + 1 < n; ++b) {
    Eigen::Matrix<double, 6, 12> bm = Eigen::Matrix<double, 6, 12>::Zero();
    Eigen::Matrix<double, 6, 1> kk;
    // axial
    bm(0, 0) = -1; bm(0, 6) = 1; kk(0) = p.kn;
    // th x e with e = x: (0, th_z, -th_y); th x (-h e) = -h (0, th_z, -th_y)
    // shear y: u_jy - u_iy - h th_jz - h th_iz
    bm(1, 1) = -1; bm(1, 7) = 1; bm(1, 5) = -h; bm(1, 11) = -h; kk(1) = p.kt;
    // shear z: u_jz - u_iz + h th_jy + h th_iy
    bm(2, 2) = -1; bm(2, 8) = 1; bm(2, 4) = h; bm(2, 10) = h; kk(2) = p.kt;
    bm(3, 3) = -1; bm(3, 9) = 1; kk(3) = p.ktwist;
    bm(4, 4) = -1; bm(4, 10) = 1; kk(4) = p.kbend;
    bm(5, 5) = -1; bm(5, 11) = 1; kk(5) = p.kbend;
    const Eigen::Matrix<double, 12, 12> kb = bm.transpose() * kk.asDiagonal() * bm;
    k.block(6 * b, 6 * b, 12, 12) += kb;
  }
  // Mass-normalize and drop fixed DOFs.
  std::vector<Eigen::Index> keep;
  std::vector<double> scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    for (int d = 0; d < 6; ++d) {
      const bool rot = d >= 3;
      if (rot ? fixed_rotation[iu] : fixed_translation[iu]) continue;
      keep.push_back(6 * i + d);
      scale.push_back(1.0 / std::sqrt(rot ? inertia[iu] : mass[iu]));
    }
  }
  const auto m = static_cast<Eigen::Index>(keep.size());
  if (m == 0) return 0.0;
  Eigen::MatrixXd a(m, m);
  for (Eigen::Index r = 0; r < m; ++r)
    for (Eigen::Index c = 0; c < m; ++c)
      a(r, c) = k(keep[static_cast<std::size_t>(r)], keep[static_cast<std::size_t>(c)]) *
                scale[static_cast<std::size_t>(r)] * scale[static_cast<std::size_t>(c)];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

}  // namespace fiberdem
