#pragma once
// Critical time step estimates (docs/model.md, "Time step") and the
// pre-run stability warnings of `fiberdem check` (docs/stability.md).
#include <string>
#include <vector>

#include "fiberdem/model/fiber_state.hpp"
#include "fiberdem/model/scene.hpp"

namespace fiberdem {

// Highest angular frequency of the linearized bonded fiber (straight, at
// rest): 6 DOF per node (translation, rotation), stiffness of Eqs. 3-6
// assembled exactly, lumped masses and inertias. Fixed DOFs are removed.
// For velocity Verlet the undamped stability limit is dt < 2 / omega_max.
double fiber_max_frequency(const BondParams& p, const std::vector<double>& mass,
                           const std::vector<double>& inertia,
                           const std::vector<bool>& fixed_translation,
                           const std::vector<bool>& fixed_rotation);

// Peak overlap of a body of mass m that hits a flat wall at speed v on its
// hemisphere (Eq. 23, F = c delta^1.5 with c = 4/3 sqrt(r) E*_w): the
// kinetic energy 1/2 m v^2 is stored as 2/5 c delta^2.5 (no damping).
double hertz_impact_overlap(double c, double mass, double speed);

// A reason to expect trouble before a run, with the number that triggered
// it and the limit it was compared with (docs/stability.md lists them and
// the measurements behind the limits).
struct StabilityWarning {
  std::string key;  // dt_ratio, wall_speed, impact_overlap, bond_contact_modulus,
                    // wall_fiber_modulus, friction_tipping
  double value = 0.0;
  double limit = 0.0;
  std::string text;
};

// Limits (tests/stability measure the behaviour on both sides of them).
inline constexpr double kWarnTimeStepRatio = 0.5;        // dt / dt_c
inline constexpr double kWarnWallStepOverOverlap = 0.1;  // v dt / impact overlap
inline constexpr double kWarnImpactOverGuard = 0.5;      // impact overlap / guard
inline constexpr double kBondContactModulusMin = 1e-2;   // E_b / E_c, verified range
inline constexpr double kBondContactModulusMax = 1e3;
inline constexpr double kWallFiberModulusMax = 1e3;  // E_w / E_c (paper: 504)
// l_b / lambda above which the rigid elements lock between contacts
// (docs/resolution.md: against the continuum reference the bending error is
// ~4 (l_b / lambda)^2, ~45 % at 1/3).
inline constexpr double kWarnElementOverContactSpan = 1.0 / 3.0;

// Resolution estimate for a bed of fibers of length L, radius r, N_n nodes
// at solid fraction phi (docs/resolution.md): contacts per fiber
// z = 2 phi L / D (random contact model of long rods, Philipse 1996; 20 at
// phi 0.40 and aspect ratio 25, measured 20.4), mean spacing along a fiber
// L / z = D / (2 phi), span between contacts on opposite sides
// lambda = 2 L / z = D / phi.
struct ResolutionEstimate {
  double phi = 0.0;
  double contacts_per_fiber = 0.0;
  double lambda = 0.0;          // m
  double lb_over_lambda = 0.0;  // l_b / lambda
  int nodes_needed = 0;         // smallest N_n with l_b <= lambda / 3
};
ResolutionEstimate resolution_estimate(double length, double radius, int nodes, double phi);

// The densest solid fraction the scene's bed reaches: with a cylinder wall
// and a plane moving down to a known position (until_position), the fiber
// volume over the container below it; else the random packing of the
// fibers (phi L / D = 5.4, Philipse). NaN when the scene has no fibers.
double densest_solid_fraction(const Scene& scene);

// The warnings for `scene` whose critical time step estimate is dt_c
// (Simulation::critical_time_step). Empty when none applies.
std::vector<StabilityWarning> stability_warnings(const Scene& scene, double dt_c);

}  // namespace fiberdem
