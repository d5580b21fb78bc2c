#pragma once
// Builders and probes shared by the stability tests (issue 8, part 2): small
// scenes built in code on the tests' scene builder (tests/support/
// scene_builder.hpp: paper material, no output), the total mechanical energy,
// the fiber-fiber normal force of the contact engine, and a counter of
// step-to-step force jumps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/contact_engine.hpp"
#include "fiberdem/model/scene.hpp"
#include "fiberdem/simulation.hpp"
#include "scene_builder.hpp"

namespace fiberdem::stab {

// The paper's fiber (Table 1): r = 1.2 mm, L = 60 mm tip to tip, 11 nodes,
// E_b = E_c = 6.35 MPa, nu = 0.3, rho = 1157.5 kg/m^3.
constexpr double kR = 1.2e-3;
constexpr double kL = 0.06;
constexpr double kEw = 3.2e9;  // paper's wall modulus (504 x the fiber's)

// The paper's material (Table 1) named "fiber".
inline Material fiber_material() { return test::paper_material("fiber"); }

// The stability tests' scene so far: source "stability_test", the paper's
// material "fiber", no VTK, blow-up checks every 100 steps; no fibers or walls.
inline test::SceneBuilder stability_scene(const Material& m = fiber_material()) {
  test::SceneBuilder b;
  b.source("stability_test").material(m).no_vtk();
  b.scene().stop.check_interval = 100;  // blow-up checks every 100 steps
  return b;
}

// A straight fiber (the paper's by default) from its tip `start` along `dir`
// (normalised here).
inline FiberSpec fiber(const Eigen::Vector3d& start, const Eigen::Vector3d& dir, double length = kL,
                       double radius = kR, int nodes = 11) {
  return test::straight_fiber(start, dir.normalized(), nodes, length, radius);
}

// A horizontal plane at height z facing up (nz = 1) or down (nz = -1).
inline Wall plane(const std::string& name, double z, double nz, double youngs = kEw) {
  Wall w = test::plane_wall(name, Eigen::Vector3d(0.0, 0.0, z), Eigen::Vector3d(0.0, 0.0, nz));
  w.youngs = youngs;
  return w;
}

inline ContactEngine& engine(Simulation& s) { return *s.contacts(); }
inline const ContactEngine& engine(const Simulation& s) { return *s.contacts(); }

// Potential energy of gravity and of the dead loads (ramp_time = 0 only):
// -sum m g . x - sum F . x (zero without them).
inline double potential_energy(const Simulation& sim) {
  double e = 0.0;
  const auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i) e -= nd.mass[i] * sim.scene().gravity.dot(nd.x[i]);
  for (const auto& l : sim.scene().loads) e -= l.force.dot(nd.x[sim.node_index(l.fiber, l.node)]);
  return e;
}

// Kinetic + bond elastic + contact elastic (normal and Mindlin spring) +
// potential of gravity and dead loads: constant without damping, friction or wall work.
inline double mechanical_energy(const Simulation& sim) {
  const Energies e = sim.energies();
  return e.kinetic() + e.bond_elastic + e.contact_elastic + potential_energy(sim);
}

// Sum of |F_n| over the active fiber-fiber contacts.
inline double fiber_fiber_normal_force(const Simulation& sim) {
  double f = 0.0;
  for (const auto& p : engine(sim).pairs())
    if (p.active) f += p.fn;
  return f;
}

inline bool state_finite(const Simulation& sim) {
  const auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i)
    if (!nd.x[i].allFinite() || !nd.v[i].allFinite() || !nd.w[i].allFinite()) return false;
  return true;
}

// Number of consecutive samples whose difference exceeds `tol`.
inline int count_jumps(const std::vector<double>& x, double tol) {
  int n = 0;
  for (std::size_t k = 1; k < x.size(); ++k)
    if (std::abs(x[k] - x[k - 1]) > tol) ++n;
  return n;
}

inline double max_step_change(const std::vector<double>& x) {
  double m = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) m = std::max(m, std::abs(x[k] - x[k - 1]));
  return m;
}

// Measured figures for RecordProperty and the log, %.4g.
inline std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace fiberdem::stab
