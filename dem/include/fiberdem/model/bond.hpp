#pragma once
// One bond between consecutive nodes i and j = i + 1 of a fiber (paper
// Section 2, Eqs. 3-10). Pure: parameters, the two nodes' kinematics and the
// bond's own incremental state in; loads on the nodes and elastic energy out.
#include "fiberdem/model/fiber_state.hpp"

namespace fiberdem {

struct BondKinematics {
  Vec3 xi, xj;  // positions (end of the drift)
  Vec3 vi, vj;  // velocities (half step)
  Vec3 wi, wj;  // angular velocities (half step)
};

struct BondState {
  Vec3 shear_force;     // on node j, perpendicular to the axis
  double twist_moment;  // on node j, along the axis
  Vec3 bend_moment;     // on node j, perpendicular to the axis
  Vec3 axis;            // unit axis at the last update
};

struct BondLoad {
  Vec3 force_j;     // total force on node j; node i gets -force_j
  Vec3 moment_i;    // total moment on node i
  Vec3 moment_j;    // total moment on node j
};

// Stiffnesses (Eqs. 3-6) and damping coefficients (Eqs. 7-10) for a bond of
// rest length l_b between nodes of effective mass m_eff and inertia j_eff
// (docs/model.md: m* = m_i m_j / (m_i + m_j), likewise J*).
// shear_coefficient: kappa_s of Eq. 4 (Material::shear_coefficient; 1 is the paper's).
BondParams make_bond_params(double youngs, double poisson, double radius, double rest_length,
                            double beta_b, double m_eff, double j_eff,
                            double shear_coefficient = 1.0);

// Mesh-independent bond damping (Material::damping_length, issue 17): each
// spring of p gets the retardation time tau = c / k its spring has in
// `reference` (the bond of the same fiber at element length damping_length,
// Eqs. 7-10 there), c = tau k. A Kelvin-Voigt rod: the linear chain's
// damping matrix is then tau_x K_x per spring type, so every mode decays at
// zeta_j omega_j = tau omega_j^2 / 2 whatever the element length, and at
// l_b = damping_length the bond is the paper's.
BondParams with_retardation_of(BondParams p, const BondParams& reference);

// The longest retardation time c / k of the four springs (0 if undamped).
double max_retardation_time(const BondParams& p);

// Rotate the stored incremental vectors into the current bond frame (minimal
// rotation from the old axis to the new one, then the spin about the axis by
// the mean axial angular velocity times dt), add the increments of Eqs. 4-6
// and the damping of Eqs. 7-10, and return the loads. Updates `s`.
BondLoad update_bond(const BondParams& p, const BondKinematics& k, BondState& s, double dt);

// Elastic energy stored in the bond (normal from the total stretch,
// incremental parts as F^2 / (2 K)).
double bond_energy(const BondParams& p, const Vec3& xi, const Vec3& xj, const BondState& s);

// Rotate u (perpendicular to a) into the plane perpendicular to b with the
// minimal rotation a -> b; exposed for tests.
Vec3 rotate_minimal(const Vec3& a, const Vec3& b, const Vec3& u);

}  // namespace fiberdem
