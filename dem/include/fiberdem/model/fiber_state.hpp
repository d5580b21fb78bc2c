#pragma once
// Node and bond state as structure of arrays: one contiguous array per
// quantity. Fibers are index ranges [first_node, first_node + nodes).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace fiberdem {

using Vec3 = Eigen::Vector3d;

struct FiberRange {
  std::uint32_t first_node = 0;
  std::uint32_t nodes = 0;
  std::uint32_t first_bond = 0;  // bonds = nodes - 1, consecutive
  int material = 0;
  double radius = 0.0;
  double rest_length = 0.0;  // l_b, bond rest length
};

// Per-node quantities.
struct NodeArrays {
  std::vector<Vec3> x, v, w;      // position, velocity, angular velocity
  std::vector<Vec3> f, m;         // force, moment accumulated in a step
  std::vector<double> mass, inertia, inv_mass, inv_inertia;  // inv = 0 when fixed
  std::vector<std::uint32_t> fiber;                          // owning fiber
  std::size_t size() const { return x.size(); }
};

// Per-bond stiffnesses (Eqs. 3-6) and damping coefficients (Eqs. 7-10).
struct BondParams {
  double kn, kt, ktwist, kbend;          // N/m, N/m, N m/rad, N m/rad
  double cn, ct, ctwist, cbend;          // damping coefficients (N s/m, N m s/rad)
  double rest_length;
};

}  // namespace fiberdem
