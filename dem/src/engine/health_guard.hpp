#pragma once
// Blow-up guards scaled by the scene's own energy and speed scales
// (docs/stability.md, "Blow-up guards"). A healthy run cannot end with more
// mechanical energy than it started with plus the work its sources did; a
// node cannot move much faster than the fastest thing the scene drives or
// the elastic wave speed. Both bounds are generous factors of these scales,
// so only a run whose energy grows by orders of magnitude (an unstable time
// step, a contact instability) trips them, whatever its absolute energy:
// a resting fiber struck by a wall has ~1e-29 J before the impact and is
// not a blow-up when the impact gives it 1e-5 J.
//
// The state-based checks (non-finite values, a bond stretched beyond
// [0.2, 2] x its rest length, an overlap above contact.max_overlap_ratio r)
// stay in Simulation and the contact system; this class holds the part that
// needs a baseline and the work done since.
#include <cstdint>
#include <string>
#include <vector>

#include "fiberdem/model/scene.hpp"

namespace fiberdem {

class Simulation;
class ContactEngine;

class HealthGuard {
 public:
  // A run whose mechanical energy exceeds this factor times its budget is
  // stopped. Velocity Verlet below the critical step gains at most a few
  // times an impact's energy (docs/stability.md: +272 % for one flat bounce
  // at 0.95 dt_c); an unstable step multiplies the energy by >= 2 per step.
  static constexpr double energy_factor = 100.0;
  // A node faster than this factor times the speed scale is a blow-up
  // (sqrt(energy_factor): the same margin as the energy guard, for speeds).
  static constexpr double speed_factor = 10.0;
  // Energy floor: the kinetic energy of the whole mass at the particle speed
  // of an elastic wave of strain 1e-6 (eps c). Below it the state is
  // quiescent (round-off motion of a resting fiber) and never a blow-up.
  static constexpr double floor_strain = 1e-6;

  // Baseline at the current state (start of a run, or a resume): initial
  // mechanical energy, mass moment for the work of gravity, speed scale.
  void start(const Simulation& sim);
  // Work of walls and dead loads over the step just taken (called by
  // Simulation::step; a few walls and loads: negligible cost).
  void after_step(const Simulation& sim);
  // Empty when within both bounds; otherwise a diagnostic naming the step.
  std::string check(const Simulation& sim) const;

  // The energy budget (J) and speed limit (m/s) now (for tests and messages).
  double energy_budget(const Simulation& sim) const;
  double speed_limit() const { return speed_factor * speed_scale_; }
  double speed_scale() const { return speed_scale_; }

 private:
  double gravity_work(const Simulation& sim) const;

  double e0_ = 0.0;                                // mechanical energy at start (J)
  double mass_ = 0.0;                              // total free mass (kg)
  Eigen::Vector3d mx0_ = Eigen::Vector3d::Zero();  // sum m_i x_i at start
  double wall_work_ = 0.0;                         // sum |F_wall . v_wall| dt since start (J)
  double load_work_ = 0.0;  // sum |F . v + M . w| dt of dead loads and moved fixed nodes (J)
  std::vector<std::uint32_t> constrained_;  // nodes with a fixed translation or rotation
  double wall_energy_ = 0.0;    // 2 M V_wall^2: an elastic bounce off the fastest wall
  double floor_ = 0.0;          // floor energy (J)
  double speed_scale_ = 0.0;    // m/s
  double wave_speed_ = 0.0;     // sqrt(E_max / rho_min), m/s
  double wall_speed_ = 0.0;     // fastest prescribed wall speed, m/s
  double initial_speed_ = 0.0;  // fastest node at start (incl. w r), m/s
  double gravity_speed_ = 0.0;  // sqrt(2 |g| H), H the scene's extent, m/s
  bool started_ = false;
};

}  // namespace fiberdem
