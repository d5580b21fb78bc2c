#pragma once
// Scenes built in code for the tests (issue 19 item 4: one scene-builder
// helper). Free functions for the parts (the paper's material and fiber, a
// straight fiber, plane and cylinder walls, a clamped rod) and a small fluent
// SceneBuilder that puts them together. Every field the builder does not set
// keeps the default of fiberdem/model/scene.hpp, so a scene built here is the
// same, field for field, as the `Scene s; ...` it replaces: gravity is off
// (Scene's default is zero), dt is 6e-6 s unless set, VTK is on unless
// no_vtk().
//
//   Scene s = SceneBuilder()
//                 .straight_fiber({-0.03, 0.0, 0.0}, Eigen::Vector3d::UnitX(), 11)
//                 .plane("floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())
//                 .gravity({0.0, 0.0, -9.81})
//                 .no_vtk()
//                 .dt_fraction(0.5)  // 0.5 x the critical step of the scene as built
//                 .build();
//
// tests/stability builds its scenes on it too (stability_scenes.hpp:
// stability_scene() is a SceneBuilder with that folder's defaults).
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fiberdem/model/scene.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem::test {

// Paper Table 1: Material{}'s defaults are the paper's fiber (rho 1157.5
// kg/m^3, E_c = E_b = 6.35 MPa, nu 0.3, no damping).
inline Material paper_material(std::string name = {}) {
  Material m;
  m.name = std::move(name);
  return m;
}

// A straight fiber from its tip `start` along `direction` (stored as given:
// pass a unit vector), FiberSpec's defaults for everything else (the paper's
// L = 60 mm and r = 1.2 mm unless given).
inline FiberSpec straight_fiber(const Eigen::Vector3d& start, const Eigen::Vector3d& direction,
                                int nodes, double length = FiberSpec{}.length,
                                double radius = FiberSpec{}.radius) {
  FiberSpec f;
  f.start = start;
  f.direction = direction;
  f.length = length;
  f.radius = radius;
  f.nodes = nodes;
  return f;
}

// A plane wall through `point`, facing the fibers along `normal` (Wall's
// defaults otherwise: rigid-ish 3.2 GPa, no motion).
inline Wall plane_wall(std::string name, const Eigen::Vector3d& point,
                       const Eigen::Vector3d& normal) {
  Wall w;
  w.name = std::move(name);
  w.kind = Wall::Kind::plane;
  w.point = point;
  w.normal = normal;
  return w;
}

// The inner surface of a cylinder of `radius` about the axis through `point`.
inline Wall cylinder_wall(std::string name, const Eigen::Vector3d& point,
                          const Eigen::Vector3d& axis, double radius) {
  Wall w;
  w.name = std::move(name);
  w.kind = Wall::Kind::cylinder;
  w.point = point;
  w.normal = axis;
  w.radius = radius;
  return w;
}

// Every node of fiber `fiber` (of `nodes` nodes) clamped in translation and
// rotation: a rigid fixed rod, in node order.
inline std::vector<FixedNode> clamped_nodes(int fiber, int nodes) {
  std::vector<FixedNode> out;
  for (int k = 0; k < nodes; ++k) out.push_back(FixedNode{fiber, k, true, true});
  return out;
}

// Each node's weight m g as a dead load ramped from 0 over `ramp_time` (every
// node of every fiber, in order; the masses of Simulation(scene), which do not
// depend on dt): gravity tilted or applied as loads.
inline std::vector<NodeLoad> weight_loads(const Scene& scene, const Eigen::Vector3d& g,
                                          double ramp_time) {
  const Simulation probe(scene);
  std::vector<NodeLoad> out;
  for (std::size_t f = 0; f < scene.fibers.size(); ++f)
    for (int k = 0; k < scene.fibers[f].nodes; ++k) {
      NodeLoad l;
      l.fiber = static_cast<int>(f);
      l.node = k;
      l.force = probe.nodes().mass[probe.node_index(l.fiber, k)] * g;
      l.ramp_time = ramp_time;
      out.push_back(l);
    }
  return out;
}

class SceneBuilder {
 public:
  // One material, the paper's (Table 1), unnamed; no fibers, walls or loads.
  SceneBuilder() { s_.materials.push_back(paper_material()); }

  SceneBuilder& source(std::string name) {
    s_.source = std::move(name);
    return *this;
  }
  // Replaces material 0 (the builder's only material unless add_material).
  SceneBuilder& material(const Material& m) {
    s_.materials[0] = m;
    return *this;
  }
  SceneBuilder& add_material(const Material& m) {
    s_.materials.push_back(m);
    return *this;
  }
  SceneBuilder& fiber(const FiberSpec& f) {
    s_.fibers.push_back(f);
    return *this;
  }
  SceneBuilder& straight_fiber(const Eigen::Vector3d& start, const Eigen::Vector3d& direction,
                               int nodes, double length = FiberSpec{}.length,
                               double radius = FiberSpec{}.radius) {
    return fiber(test::straight_fiber(start, direction, nodes, length, radius));
  }
  // A straight fiber with every node clamped: a rigid fixed rod.
  SceneBuilder& fixed_rod(const Eigen::Vector3d& start, const Eigen::Vector3d& direction, int nodes,
                          double length = FiberSpec{}.length, double radius = FiberSpec{}.radius) {
    straight_fiber(start, direction, nodes, length, radius);
    return clamp_fiber(static_cast<int>(s_.fibers.size()) - 1);
  }
  // Clamps every node of fiber `index` (translation and rotation).
  SceneBuilder& clamp_fiber(int index) {
    const auto c = clamped_nodes(index, s_.fibers[static_cast<std::size_t>(index)].nodes);
    s_.fixed.insert(s_.fixed.end(), c.begin(), c.end());
    return *this;
  }
  SceneBuilder& fix(const FixedNode& f) {
    s_.fixed.push_back(f);
    return *this;
  }
  SceneBuilder& load(const NodeLoad& l) {
    s_.loads.push_back(l);
    return *this;
  }
  SceneBuilder& wall(const Wall& w) {
    s_.walls.push_back(w);
    return *this;
  }
  SceneBuilder& plane(std::string name, const Eigen::Vector3d& point,
                      const Eigen::Vector3d& normal) {
    return wall(plane_wall(std::move(name), point, normal));
  }
  SceneBuilder& cylinder(std::string name, const Eigen::Vector3d& point,
                         const Eigen::Vector3d& axis, double radius) {
    return wall(cylinder_wall(std::move(name), point, axis, radius));
  }
  SceneBuilder& gravity(const Eigen::Vector3d& g) {
    s_.gravity = g;
    return *this;
  }
  SceneBuilder& no_gravity() { return gravity(Eigen::Vector3d::Zero()); }
  SceneBuilder& fiber_contacts(bool on = true) {
    s_.contact.fiber_fiber = on;
    return *this;
  }
  SceneBuilder& no_vtk() {
    s_.output.vtk = false;
    return *this;
  }
  SceneBuilder& dt(double step) {
    s_.dt = step;
    dt_fraction_ = 0.0;
    return *this;
  }
  // dt = fraction x Simulation(scene).critical_time_step(), the scene probed
  // as built (with the dt it has then), applied by build().
  SceneBuilder& dt_fraction(double fraction) {
    dt_fraction_ = fraction;
    return *this;
  }
  // The scene so far, for the fields the builder has no verb for.
  Scene& scene() { return s_; }

  Scene build() const {
    Scene s = s_;
    if (dt_fraction_ > 0.0) {
      const Simulation probe(s);
      s.dt = dt_fraction_ * probe.critical_time_step();
    }
    return s;
  }

 private:
  Scene s_;
  double dt_fraction_ = 0.0;
};

// The paper's fiber (Table 1: r = 1.2 mm, L = 60 mm tip to tip, rho =
// 1157.5 kg/m^3, E_b = 6.35 MPa, nu = 0.3) of `nodes` nodes from the origin
// along x, material "fiber", source "test", no gravity, damping, contacts or
// VTK: the model tests' scene.
inline Scene paper_fiber_scene(int nodes, double dt = 6e-6) {
  FiberSpec f;
  f.nodes = nodes;
  f.direction = Eigen::Vector3d::UnitX();
  return SceneBuilder()
      .source("test")
      .material(paper_material("fiber"))
      .fiber(f)
      .dt(dt)
      .no_gravity()
      .no_vtk()
      .build();
}

}  // namespace fiberdem::test
