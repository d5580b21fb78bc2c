#pragma once
// A 5-node fiber (L = 20 mm, verify's incline fiber) on a flat wall with a
// tilted load, undamped bonds (beta_b = 0): does Mindlin friction hold it
// (issue 16, item 2)? The load is each node's weight m g (sin a, 0, -cos a)
// as a dead load ramped from 0 over `ramp` (a slope applied suddenly to an
// undamped fiber makes the tangential spring overshoot to twice its static
// force, i.e. a slip at tan(a) > mu / 2 and an oscillation at the friction
// limit ever after, which is not what is asked). After the ramp the loads
// are constant: the system is closed, and without damping its energy
// (kinetic + bond + contact elastic + load potential) must not rise.
#include <algorithm>
#include <cmath>
#include <optional>

#include "stability_scenes.hpp"

namespace fiberdem::stab {

struct StickRun {
  double creep = 0.0;         // max |x_com(t) - x_com(t_ramp)| over the hold (m)
  double energy_rise = 0.0;   // max of E(t) - min_{s <= t} E(s) over the hold (J)
  double max_kinetic = 0.0;   // max kinetic energy over the hold (J)
  double late_kinetic = 0.0;  // max kinetic energy over the last 0.1 s of the hold (J)
  int min_contacts = 0;       // fewest fiber-wall contacts at any step of the hold
  RunStatus status = RunStatus::success;
};

inline Eigen::Vector3d center_of_mass(const Simulation& sim) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double m = 0.0;
  const auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i) {
    c += nd.mass[i] * nd.x[i];
    m += nd.mass[i];
  }
  return c / m;
}

// verify's incline fiber (5 nodes, L = 20 mm) touching the incline z = 0:
// Mindlin friction mu, contact damping beta_c, undamped bonds, no blow-up
// checks; no load, gravity or dt yet.
inline test::SceneBuilder incline_scene(double mu, double beta_c, int nodes = 5) {
  Material m = fiber_material();
  m.contact_damping = beta_c;
  m.bond_damping = 0.0;
  test::SceneBuilder b = stability_scene(m);
  b.fiber(fiber(Eigen::Vector3d(-0.01, 0.0, kR), Eigen::Vector3d::UnitX(), 0.02, kR, nodes))
      .wall(plane("incline", 0.0, 1.0));
  b.scene().contact.tangential = contact::TangentialModel::mindlin;
  b.scene().contact.mu_fw = mu;
  b.scene().stop.check_interval = 0;
  return b;
}

// Gravity (9.81 m/s^2) tilted by `tilt` (rad) about y: downhill along +x.
inline Eigen::Vector3d tilted_gravity(double tilt) {
  return {9.81 * std::sin(tilt), 0.0, -9.81 * std::cos(tilt)};
}

// The scene: the incline scene, dt = dt_ratio x dt_c, and each node's weight
// tilted by tilt_fraction x atan(mu) as a dead load ramped from 0 over `ramp`.
inline Scene slope_scene(double mu, double tilt_fraction, double beta_c, double dt_ratio,
                         double ramp) {
  Scene s = incline_scene(mu, beta_c).dt_fraction(dt_ratio).build();
  s.loads = test::weight_loads(s, tilted_gravity(tilt_fraction * std::atan(mu)), ramp);
  return s;
}

// Carry a run's state into a simulation of another scene with the same
// fibers, walls and time step (what a resume restores: io/checkpoint.cpp).
inline void carry_state(const Simulation& from, Simulation& to) {
  to.nodes() = from.nodes();
  to.bond_states() = from.bond_states();
  to.set_time(from.time(), from.step_count());
  to.set_last_max_force(from.max_unbalanced_force());
  to.contacts()->restore_state(from.contacts()->export_state(), true);
}

// tilt_fraction: the slope angle as a fraction of the friction angle atan(mu).
// settle_beta_c >= 0: a settled start. The load is ramped and held until
// ramp + settle with contact damping settle_beta_c, then the state (with the
// bonds and the Mindlin springs) is carried into the scene with beta_c, and
// the hold starts there (docs/stability.md, issue 16, "The start").
inline StickRun stick_run(double mu, double tilt_fraction, double beta_c, double hold,
                          double dt_ratio = 0.5, double ramp = 0.1, double settle_beta_c = -1.0,
                          double settle = 0.0) {
  Scene s =
      slope_scene(mu, tilt_fraction, settle_beta_c >= 0.0 ? settle_beta_c : beta_c, dt_ratio, ramp);
  const auto steps_to = [&](double t) { return static_cast<std::int64_t>(std::llround(t / s.dt)); };
  std::optional<Simulation> loading;
  if (settle_beta_c >= 0.0) {
    loading.emplace(s);
    while (loading->step_count() < steps_to(ramp + settle)) loading->step();
    s.materials[0].contact_damping = beta_c;
    ramp += settle;  // the hold starts here
  }
  Simulation sim(s);
  if (loading) {
    carry_state(*loading, sim);
    sim.step();  // the hold is measured from a step of this scene (its contacts and energies)
  }
  while (sim.step_count() < steps_to(ramp)) sim.step();
  StickRun out;
  out.min_contacts = engine(sim).stats().fiber_wall;
  const double x0 = center_of_mass(sim).x();
  double e_min = mechanical_energy(sim);
  while (sim.step_count() < steps_to(ramp + hold)) {
    sim.step();
    if (!state_finite(sim)) {
      out.status = RunStatus::failure;
      break;
    }
    out.creep = std::max(out.creep, std::abs(center_of_mass(sim).x() - x0));
    const Energies e = sim.energies();
    const double total = e.kinetic() + e.bond_elastic + e.contact_elastic + potential_energy(sim);
    e_min = std::min(e_min, total);
    out.energy_rise = std::max(out.energy_rise, total - e_min);
    out.max_kinetic = std::max(out.max_kinetic, e.kinetic());
    if (sim.step_count() > steps_to(ramp + hold - 0.1))
      out.late_kinetic = std::max(out.late_kinetic, e.kinetic());
    out.min_contacts = std::min(out.min_contacts, engine(sim).stats().fiber_wall);
  }
  return out;
}

// The first time (s) any wall contact of the stick scene slides (|F_t| at
// mu F_n) while the load is ramped from 0 over `ramp`; -1 if none by t_max.
inline double first_slip_time(double mu, double tilt_fraction, double beta_c, double ramp,
                              double dt_ratio, double t_max) {
  Scene s = slope_scene(mu, tilt_fraction, beta_c, dt_ratio, ramp);
  Simulation sim(s);
  while (sim.time() < t_max) {
    sim.step();
    for (const WallHit& h : engine(sim).wall_hits())
      if (!h.sticking) return sim.time();
  }
  return -1.0;
}

// Mean downhill acceleration of the same fiber sliding under gravity tilted
// by tilt (rad), from rest and touching, between t0 and t1 (velocity of the
// centre of mass: the difference over the interval, divided by its length).
inline double slide_acceleration(double mu, double tilt, double beta_c, double dt_ratio,
                                 double t0 = 0.2, double t1 = 0.4) {
  const Scene s =
      incline_scene(mu, beta_c).gravity(tilted_gravity(tilt)).dt_fraction(dt_ratio).build();
  Simulation sim(s);
  const auto velocity = [&] {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    double m = 0.0;
    for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
      p += sim.nodes().mass[i] * sim.nodes().v[i];
      m += sim.nodes().mass[i];
    }
    return p.x() / m;
  };
  const auto steps_to = [&](double t) { return static_cast<std::int64_t>(std::llround(t / s.dt)); };
  while (sim.step_count() < steps_to(t0)) sim.step();
  const double v0 = velocity(), time0 = sim.time();
  while (sim.step_count() < steps_to(t1)) sim.step();
  return (velocity() - v0) / (sim.time() - time0);
}

}  // namespace fiberdem::stab
