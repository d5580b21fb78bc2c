#pragma once
// Small scenes for the engine tests, built in code (no files): a dense pour
// of short fibers into a cylindrical container, and a plane + fiber helper.
#include <cmath>
#include <cstdint>

#include "model/packing.hpp"
#include "fiberdem/model/scene.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem::test {

// `count` fibers of 4 nodes (L = 20 mm, r = 1 mm) rained into a 12 mm radius
// container with a bottom plane; strong gravity so that the column collapses
// into a dense bed within a few thousand steps. dt = 0.5 x the critical
// estimate of the built scene.
inline Scene pour_scene(int count, std::uint64_t seed = 7, double gravity = -200.0) {
  Scene s;
  Material m;
  m.contact_damping = 0.1;
  m.bond_damping = 0.05;
  s.materials.push_back(m);
  s.gravity = Eigen::Vector3d(0.0, 0.0, gravity);
  s.contact.fiber_fiber = true;
  s.contact.mu_ff = 0.8;
  s.contact.mu_fw = 0.5;
  Wall bottom;
  bottom.name = "bottom";
  bottom.kind = Wall::Kind::plane;
  bottom.point = Eigen::Vector3d::Zero();
  bottom.normal = Eigen::Vector3d::UnitZ();
  Wall cyl;
  cyl.name = "container";
  cyl.kind = Wall::Kind::cylinder;
  cyl.point = Eigen::Vector3d::Zero();
  cyl.normal = Eigen::Vector3d::UnitZ();
  cyl.radius = 0.012;
  s.walls = {bottom, cyl};
  PackingSpec p;
  p.enabled = true;
  p.count = count;
  p.batch = 5;
  p.length = 0.02;
  p.radius = 1e-3;
  p.nodes = 4;
  p.column_fraction = 0.15;
  p.gap = 0.1e-3;
  p.container_radius = cyl.radius;
  s.packing = p;
  s.fibers = place_fibers(p, seed);
  s.dt = 1e-6;  // replaced below
  const Simulation probe(s);
  s.dt = 0.5 * probe.critical_time_step();
  return s;
}

}  // namespace fiberdem::test
