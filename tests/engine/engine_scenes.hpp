#pragma once
// Small scenes for the engine tests, built in code (no files): a dense pour
// of short fibers into a cylindrical container (tests/support/scene_builder.hpp).
#include <cmath>
#include <cstdint>

#include "fiberdem/model/scene.hpp"
#include "fiberdem/simulation.hpp"
#include "model/packing.hpp"
#include "scene_builder.hpp"

namespace fiberdem::test {

// `count` fibers of 4 nodes (L = 20 mm, r = 1 mm) rained into a 12 mm radius
// container with a bottom plane; strong gravity so that the column collapses
// into a dense bed within a few thousand steps. dt = 0.5 x the critical
// estimate of the built scene.
inline Scene pour_scene(int count, std::uint64_t seed = 7, double gravity = -200.0) {
  Material m = paper_material();
  m.contact_damping = 0.1;
  m.bond_damping = 0.05;
  constexpr double kContainerRadius = 0.012;
  SceneBuilder b;
  b.material(m)
      .gravity(Eigen::Vector3d(0.0, 0.0, gravity))
      .fiber_contacts()
      .plane("bottom", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())
      .cylinder("container", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), kContainerRadius)
      .dt(1e-6)  // the probe's step; replaced by dt_fraction
      .dt_fraction(0.5);
  Scene& s = b.scene();
  s.contact.mu_ff = 0.8;
  s.contact.mu_fw = 0.5;
  PackingSpec p;
  p.enabled = true;
  p.count = count;
  p.batch = 5;
  p.length = 0.02;
  p.radius = 1e-3;
  p.nodes = 4;
  p.column_fraction = 0.15;
  p.gap = 0.1e-3;
  p.container_radius = kContainerRadius;
  s.packing = p;
  s.fibers = place_fibers(p, seed);
  return b.build();
}

}  // namespace fiberdem::test
