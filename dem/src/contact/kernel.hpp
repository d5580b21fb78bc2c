#pragma once
// The contact kernel: one call evaluates normal law (Eqs. 16-23), normal
// damping (Eq. 27), friction (Coulomb Eq. 24 or Mindlin Eqs. 25-26 with
// tangential damping Eq. 28) and updates the contact's tangential history.
// No heap allocation, no virtual or std::function dispatch: the engine calls
// it ~1e10 times in a study.
//
// Conventions (docs/contact.md):
//   v_rel = velocity of a's material point at the contact point minus b's
//     (a wall's, for walls). v_n = v_rel . normal > 0 means separating.
//   force_on_a = F_n normal + F_t; b receives -force_on_a.
//   Friction opposes the relative tangential motion of a with respect to b.
//   (Eq. 25 as printed adds +8 G* a v_t dt and then uses -mu F_n F_t1/|F_t1|,
//   i.e. it stores the tangential displacement spring with the opposite sign;
//   we store the force on a: F_t1 = R(F_t0) - K_t v_t dt.)
#include <string>

#include <Eigen/Core>

#include "contact/contact_geometry.hpp"
#include "fiberdem/contact/normal_laws.hpp"
#include "fiberdem/contact/types.hpp"

namespace fiberdem::contact {

struct PairParams {
  NormalLawParams normal;
  TangentialModel tangential = TangentialModel::mindlin;
  double e_star = 0.0;  // fiber_effective_modulus or wall_effective_modulus [Pa]
  double g_star = 0.0;  // Eq. 26, see shear_effective_modulus [Pa]
  double mu = 0.0;      // friction coefficient of this pair kind (ff or fw)
  double beta_c = 0.0;  // contact damping, Eqs. 27-28
  // Mindlin: true: the spring keeps its stiffness while K_t(delta) stays
  // within stiffness_band of it, and beyond the band takes the new K_t
  // without raising its energy F_t^2 / (2 K_t) (stored force scaled by
  // K_t(new) / K_t(old) when K_t drops, kept when it grows); docs/contact.md.
  // false: Eq. 25 as printed (K_t(delta) every step, F_t kept).
  bool scale_stored_force = true;

  // Empty when valid, else "contact.<key> = <value>: <rule>".
  std::string validate() const;
};

// Eq. 26: 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 with G = E / (2 (1 + nu)).
inline double shear_effective_modulus(double e1, double nu1, double e2, double nu2) {
  const double g1 = e1 / (2.0 * (1.0 + nu1));
  const double g2 = e2 / (2.0 * (1.0 + nu2));
  return 1.0 / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2);
}

// Relative change of K_t(delta) within which a Mindlin spring keeps its
// stiffness (scale_stored_force = true). 0.2 (overlap within -31 % .. +44 %)
// holds an undamped 5-node fiber on a slope at 0.9 of the friction angle;
// 0.1 let the undamped case creep away after 0.6 s (docs/stability.md).
inline constexpr double stiffness_band = 0.2;

// Mindlin tangential stiffness K_t = 8 G* a with a = sqrt(2 r delta) / 2
// (Eqs. 25, 28).
inline double mindlin_stiffness(double g_star, double r, double delta) {
  return 8.0 * g_star * 0.5 * std::sqrt(2.0 * r * delta);
}

// Per-pair state carried from step to step (the engine keeps it per pair and
// erases it when the contact opens). tangential_force is the elastic Mindlin
// force on a (without damping).
struct ContactHistory {
  Eigen::Vector3d tangential_force = Eigen::Vector3d::Zero();
  double stiffness = 0.0;  // K_t of the spring, the stored force refers to (0: none yet)
  // Wall contacts: axis parameter s of the element's material point the
  // friction acts at while the contact sticks (wall_friction_point; < 0: none).
  double anchor_s = -1.0;
};

struct ContactResult {
  Eigen::Vector3d force_on_a;   // normal + damping + tangential; b gets minus it
  Eigen::Vector3d tangential;   // its tangential part (friction incl. Eq. 28 damping)
  double normal_force;          // F_n incl. damping, clamped >= 0 (no attraction)
  double tangential_force;      // |F_t|
  bool sticking;                // |F_t| < mu F_n (static contact, paper Fig. 14)
  double elastic_normal_force;  // F_n of the law alone (before damping)
};

// Eq. 24. Zero tangential velocity gives zero force (direction undefined).
Eigen::Vector3d coulomb_force(double mu, double normal_force, const Eigen::Vector3d& v_t);

// The stored force carried into the plane perpendicular to normal with its
// magnitude kept (zero if it is parallel to the normal).
Eigen::Vector3d rotate_into_tangent_plane(const Eigen::Vector3d& f, const Eigen::Vector3d& normal);

// Where the friction of a wall contact acts along the element (axis
// parameter; docs/contact.md, "Friction point of a wall contact"). The
// normal force acts at g.s (the centroid of the overlap profile for a line
// contact), which moves along the element whenever the element pitches.
// Friction applied there, with the spring integrating the velocity of the
// material point under it, is a follower force: its preload F_t does work
// F_t . (loop integral of s d(e)) on every closed loop of pitch and of the
// relative motion e of the element's two surface points (stretch, bending),
// so a sticking fiber on undamped bonds flutters and the springs feed it
// (issue 16). Instead the friction of a sticking contact stays at the
// material point h.anchor_s (a spring anchored to the element: holonomic,
// its force is the gradient of F_t^2 / (2 K_t)), clamped into the part of
// the element that is in contact [lo, hi]. A new spring starts at g.s; while
// the contact slides, the anchor follows g.s (Coulomb's q_t = mu q_n has its
// resultant at the normal force's centroid). Coulomb friction (no stored
// force) always acts at g.s.
double wall_friction_point(const ContactGeometry& g, double element_length,
                           const ContactHistory& h);

// (Container wall; a flat wall's contact books wall_line_energy instead.)
// Elastic energy of a wall line contact's overlap profile beyond the law's
// integral over its mean overlap (normal_energy): Eq. 22 acts at the
// centroid of the linear overlap profile, which is where a line load
// q = c p(x) has its resultant; that force is the gradient of
// U = integral c p(x)^2 / 2 dx = c L_c (delta^2 / 2 + (p1 - p0)^2 / 24), and
// the second term, written with the centroid's place s_part within the part
// in contact ((p1 - p0) = 12 delta (s_part - 1/2)), is 6 F delta
// (s_part - 1/2)^2 with F = c L_c delta. s_part = g.s for both ends in, 1/3
// for a partial line contact (a triangular profile): continuous where the
// other end touches. Exact for a linear law; for the log term of Eq. 22 the
// secant F / delta stands for c (the law has no exact potential there).
// Zero for point contacts. Issue 16: without it a pitching element's energy
// was not booked and a vibrating fiber's total energy seemed to rise.
double wall_profile_energy(const ContactGeometry& g, double elastic_normal_force);

// r: fiber radius used by the laws (equal radii, as in the paper); m_eff: the
// effective mass m* = m_a m_b / (m_a + m_b) of the two elements (m_a for a
// wall), used in Eqs. 27 and 28; dt: time step.
ContactResult evaluate_contact(const ContactGeometry& g, const PairParams& p, double r,
                               double m_eff, const Eigen::Vector3d& v_rel, double dt,
                               ContactHistory& h);
// The same with the elastic normal force given (force, stiffness for Eq. 27,
// damping factor): for contacts whose normal force is not one law at g.delta
// (the flat-wall contact of wall_line.hpp). p.normal is then unused.
ContactResult evaluate_contact(const ContactGeometry& g, const NormalForce<double>& nf,
                               const PairParams& p, double r, double m_eff,
                               const Eigen::Vector3d& v_rel, double dt, ContactHistory& h);

}  // namespace fiberdem::contact
