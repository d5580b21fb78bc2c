#pragma once
// Shared builders for the fiber-model tests: the paper's fiber (Table 1:
// r = 1.2 mm, L = 60 mm tip to tip, rho = 1157.5 kg/m^3, E_b = 6.35 MPa,
// nu = 0.3) as a Scene, with no gravity, damping or contacts.
#include <cstdio>
#include <string>

#include "fiberdem/model/scene.hpp"

namespace fiberdem::test {

inline Scene paper_fiber_scene(int nodes, double dt = 6e-6) {
  Scene s;
  s.source = "test";
  Material m;
  m.name = "fiber";
  s.materials.push_back(m);
  FiberSpec f;
  f.nodes = nodes;
  f.direction = Eigen::Vector3d::UnitX();
  s.fibers.push_back(f);
  s.dt = dt;
  s.gravity.setZero();
  s.output.vtk = false;
  return s;
}

// Measured figures for RecordProperty (gtest --gtest_output=json), %.4g.
inline std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace fiberdem::test
