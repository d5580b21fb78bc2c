#include "engine/health_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/contact_engine.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem {
namespace {

// Fastest prescribed speed of any wall motion segment (m/s).
double fastest_wall(const Scene& scene) {
  double v = 0.0;
  for (const auto& w : scene.walls)
    for (const auto& seg : w.motion) v = std::max(v, std::abs(seg.velocity));
  return v;
}

// Extent of the scene along gravity: nodes and wall points at the start (m).
double extent_along(const Simulation& sim, const Eigen::Vector3d& dir) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const auto take = [&](const Eigen::Vector3d& p) {
    const double z = p.dot(dir);
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  };
  for (const auto& x : sim.nodes().x) take(x);
  for (const auto& w : sim.scene().walls) take(w.point);
  double len = 0.0;  // at least a fiber length (a fiber can tip over)
  for (const auto& f : sim.scene().fibers) len = std::max(len, f.length);
  return std::max(hi > lo ? hi - lo : 0.0, len);
}

// "; likely cause: time step ... too large (critical estimate ...)".
void append_time_step_cause(std::ostringstream& os, const Simulation& sim) {
  os << "; likely cause: time step " << sim.dt() << " s too large";
  os << " (critical estimate " << sim.critical_time_step() << " s)";
}

}  // namespace

void HealthGuard::start(const Simulation& sim) {
  const auto& nd = sim.nodes();
  const Scene& sc = sim.scene();
  const Energies e = sim.energies();
  e0_ = e.kinetic() + e.bond_elastic + e.contact_elastic;
  mass_ = 0.0;
  mx0_.setZero();
  initial_speed_ = 0.0;
  constrained_.clear();
  for (std::size_t i = 0; i < nd.size(); ++i) {
    if (nd.inv_mass[i] > 0.0) mass_ += nd.mass[i];
    if (!(nd.inv_mass[i] > 0.0) || !(nd.inv_inertia[i] > 0.0))
      constrained_.push_back(static_cast<std::uint32_t>(i));
    mx0_ += nd.mass[i] * nd.x[i];
    const double r = sim.fibers()[nd.fiber[i]].radius;
    initial_speed_ = std::max(initial_speed_, nd.v[i].norm() + nd.w[i].norm() * r);
  }
  wall_work_ = 0.0;
  load_work_ = 0.0;
  wall_speed_ = fastest_wall(sc);
  wall_energy_ = 2.0 * mass_ * wall_speed_ * wall_speed_;
  // Bar wave speed of the stiffest, lightest material (contact or bond modulus).
  wave_speed_ = 0.0;
  for (const auto& m : sc.materials)
    wave_speed_ = std::max(wave_speed_, std::sqrt(std::max(m.youngs, m.bond_youngs) / m.density));
  floor_ = 0.5 * mass_ * std::pow(floor_strain * wave_speed_, 2);
  const double g = sc.gravity.norm();
  gravity_speed_ = g > 0.0 ? std::sqrt(2.0 * g * extent_along(sim, sc.gravity / g)) : 0.0;
  speed_scale_ = std::max({wall_speed_, initial_speed_, gravity_speed_, wave_speed_});
  started_ = true;
}

void HealthGuard::after_step(const Simulation& sim) {
  if (!started_) return;
  const double dt = sim.dt();
  if (const ContactEngine* ce = sim.contacts()) {
    for (const auto& w : ce->walls()) wall_work_ += std::abs(w.force.dot(w.motion.velocity())) * dt;
  }
  const auto& nd = sim.nodes();
  for (const auto& ld : sim.scene().loads) {
    const double ramp = ld.ramp_time > 0.0 ? std::min(1.0, sim.time() / ld.ramp_time) : 1.0;
    const auto i = sim.node_index(ld.fiber, ld.node);
    load_work_ += ramp * std::abs(ld.force.dot(nd.v[i]) + ld.moment.dot(nd.w[i])) * dt;
  }
  // A fixed node that a driver moves (a rod pushed by a verification case,
  // a clamp turned) does work through its constraint reaction, the opposite
  // of the load the fibers put on it: bounded by |f . v| + |m . w|.
  for (const std::uint32_t i : constrained_) {
    const double p = (nd.inv_mass[i] > 0.0 ? 0.0 : std::abs(nd.f[i].dot(nd.v[i]))) +
                     (nd.inv_inertia[i] > 0.0 ? 0.0 : std::abs(nd.m[i].dot(nd.w[i])));
    load_work_ += p * dt;
  }
}

double HealthGuard::gravity_work(const Simulation& sim) const {
  // Work of gravity since the start: sum m_i g . (x_i - x_i0), exact.
  Eigen::Vector3d mx = Eigen::Vector3d::Zero();
  const auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i) mx += nd.mass[i] * nd.x[i];
  return sim.scene().gravity.dot(mx - mx0_);
}

double HealthGuard::energy_budget(const Simulation& sim) const {
  return e0_ + std::max(0.0, gravity_work(sim)) + wall_work_ + load_work_ + wall_energy_ + floor_;
}

std::string HealthGuard::check(const Simulation& sim) const {
  if (!started_ || !(mass_ > 0.0)) return {};
  const Energies e = sim.energies();
  const double energy = e.kinetic() + e.bond_elastic + e.contact_elastic;
  const double budget = energy_budget(sim);
  std::ostringstream os;
  if (!(energy <= energy_factor * budget)) {
    // (The message is written in short statements: one chain of ~30
    // insertions took g++ 12 over 40 min to compile under UBSan's
    // null/alignment/vptr checks, the asan-ubsan preset.)
    os << "mechanical energy " << energy << " J is " << energy / budget;
    os << " x the scene's energy budget " << budget << " J (initial energy " << e0_;
    os << " J + work of gravity, dead loads and walls + 2 M V_wall^2 + floor; limit ";
    os << energy_factor << " x) at step " << sim.step_count();
    os << " (t = " << sim.time() << " s)";
    append_time_step_cause(os, sim);
    return os.str();
  }
  // Speed scale: the scene's drives, the elastic wave speed, and the speed of
  // the whole mass carrying the whole budget (covers loads and wall work).
  const double g = sim.scene().gravity.norm();
  const double scale = std::max({speed_scale_, g * sim.time(), std::sqrt(2.0 * budget / mass_)});
  const double limit = speed_factor * scale;
  const auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i) {
    const double v = nd.v[i].norm();
    if (!(v <= limit)) {
      os << "node speed " << v << " m/s exceeds " << speed_factor;
      os << " x the scene's speed scale " << scale << " m/s (walls " << wall_speed_;
      os << ", initial " << initial_speed_ << ", gravity " << gravity_speed_;
      os << ", elastic wave " << wave_speed_ << ") at step " << sim.step_count();
      os << " (t = " << sim.time() << " s), fiber " << nd.fiber[i];
      os << " node " << (i - sim.fibers()[nd.fiber[i]].first_node);
      append_time_step_cause(os, sim);
      return os.str();
    }
  }
  return {};
}

}  // namespace fiberdem
