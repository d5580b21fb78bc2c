#pragma once
// Forward model of a restitution experiment: one fiber element hits another
// end to end (hemisphere-hemisphere, Eq. 16, with the normal damping of
// Eq. 27). The 1-DOF relative motion with effective mass m* is integrated with
// the simulator's velocity-Verlet step (half kick, drift, forces from the
// half-step velocity, half kick: dem/src/engine/simulation.cpp) and the same
// law functions, so a fitted beta_c reproduces the simulator's restitution
// at that time step.
#include <cstdint>
#include <string>

namespace fiberdem::calibration {

struct ImpactModel {
  double radius = 1.2e-3;               // r [m]
  double length = 60e-3;                // fiber length L, tip to tip [m] (docs/model.md)
  double density = 1157.5;              // rho [kg/m^3]
  int nodes = 11;                       // N_n: the fiber has N_n - 1 elements
  double youngs = 6.35e6;               // E_c [Pa]
  double poisson = 0.3;                 // nu [-]
  double dt = 6e-6;                     // time step [s] (Table 1)
  std::int64_t max_steps = 10'000'000;  // a contact longer than this is a failure

  std::string validate() const;  // empty when valid
  // Element mass: the sphero-cylinder fiber's mass rho (pi r^2 (L - 2r) +
  // 4/3 pi r^3) shared by its N_n - 1 elements.
  double element_mass() const;
  // m* = m m / (m + m) = m / 2 for two equal elements (Eq. 27 convention,
  // normal_laws.hpp).
  double effective_mass() const { return 0.5 * element_mass(); }
};

struct ImpactResult {
  bool ok = false;
  std::string message;        // why the simulation failed
  double restitution = 0.0;   // separation speed / impact speed
  double contact_time = 0.0;  // [s]
  double max_overlap = 0.0;   // [m]
  std::int64_t steps = 0;
};

// Head-on impact at relative speed impact_speed > 0 starting at zero overlap;
// runs until the elements separate (overlap < 0 after a step) and returns the
// free relative speed then. The force vanishes continuously at zero overlap,
// so the result is continuous in beta_c (numeric differentiation is safe).
ImpactResult simulate_impact(const ImpactModel& model, double beta_c, double impact_speed);

// Damping ratio of a linear spring-dashpot with Eq. 27's damping and m*
// (zeta = beta_c / sqrt(2)) and its restitution exp(-pi zeta / sqrt(1 - zeta^2)).
// The delta^1.5 law with c = sqrt(5/6) has a similar, speed-independent
// restitution; used for starting values and plausibility only.
double linear_restitution(double beta_c);
double beta_from_linear_restitution(double restitution);

}  // namespace fiberdem::calibration
