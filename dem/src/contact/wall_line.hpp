#pragma once
// Contact of an element with a flat wall (plane, bottom, piston) as the exact
// gradient of one energy: Eq. 22 (line contact) over the element's overlap
// profile, Eq. 23 (the hemisphere at the deeper end) for a tilted element,
// blended by the tilt (docs/contact.md, "Wall line contact"; issue 16,
// docs/stability.md findings 1 and 2).
//
// The overlap of the cylinder's lowest generatrix is linear along a straight
// element, p(s) = (1 - s) p0 + s p1 with p_k = r - h_k the node overlaps.
// Line part: a line load q(p) = F_22(p, L0) / L0 with the element's own
// cylinder length L0 (its bond rest length) in the log term and the Eq. 23
// floor of normal_laws.hpp, so a uniform profile gives Eq. 22 exactly. Its
// energy phi(p) = E_22(p, L0) / L0 (normal_energy.hpp) is integrated over
// material stations of the element by the trapezoidal rule,
//   U_line = sum_i w_i E_22(max(p(s_i), 0), L0),  s_i = i / 8, i = 0..8:
// a set of point springs fixed to the element, exactly conservative, C1 as
// stations enter and leave (E_22 and F_22 vanish at p = 0), no switch between
// full and partial contact. End part: U_end = E_23(max(p0, p1)).
// Blend by the tilt, with a band that widens with the overlap:
//   U = (1 - w) U_line + w U_end, w = 3 t^2 - 2 t^3 for t in [0, 1] (C1),
//   t = (|p0 - p1| - L0 sin(phi_w)) / (L0 (sin(2 phi_w) - sin(phi_w)) + c_w max(p0, p1)),
//   phi_w = wall_parallel_angle, c_w = wall_line_band_overlap_factor = 2:
//   pure Eq. 22 up to the tilt phi_w, pure Eq. 23 from the sine
//   sin(2 phi_w) + c_w p_deep / L0 (2 phi_w for shallow overlaps). With a
//   fixed band (c_w = 0) the couple (U_end - U_line) dw/dp, U ~ k p^2 over a
//   band L0 (sin 2 phi_w - sin phi_w) wide in p, was a tilt spring up to 72 x
//   the Eq. 22 stiffness at p = 0.5 r and an explicit step blew up; with a
//   width >= c_w p it adds O(k / c_w^2) (measured: the Hessian's eigenvalues
//   stay within [-0.54, 0.5] k_22 for 1e-3 r .. 0.5 r; docs/stability.md,
//   "Flat-wall contact stiffness").
// U depends on p0 and p1 only (L0 is a constant), so the node forces are
// f_k = dU/dp_k n (n the wall normal into the fiber): no moments, no axial
// part, and the wall receives -(f0 + f1). Energies are evaluated only inside
// the blend band (the force needs them there only).
#include <optional>

#include "contact/contact_geometry.hpp"
#include "contact/distribute.hpp"
#include "fiberdem/contact/normal_laws.hpp"

namespace fiberdem::contact {

struct WallLineParams {
  double r = 0.0;                // fiber radius [m]
  double e_star = 0.0;           // wall_effective_modulus [Pa]
  double kappa = 2.5;            // Eq. 22
  double rest_length = 0.0;      // L0: the element's cylinder length at rest [m]
  double parallel_angle = 0.02;  // GeometryOptions::wall_parallel_angle [rad]
};

// Number of trapezoidal stations along the element (8 intervals).
inline constexpr int wall_line_stations = 9;

// c_w: the blend band's width grows by c_w times the deeper overlap (see the
// top; chosen by measurement, docs/stability.md "Flat-wall contact stiffness").
inline constexpr double wall_line_band_overlap_factor = 2.0;

struct WallLineContact {
  // For friction (Eqs. 24-28), damping (Eq. 27), the joint rule and output:
  // type wall_parallel while w < 1 (wall_end at w = 1); s: the place of the
  // elastic resultant clamped into [0, 1] (the deeper end at w = 1); delta:
  // the mean overlap of the penetrating part (blended with the end overlap);
  // contact_length: the penetrating length; spans_element: both ends in.
  ContactGeometry g;
  // force: the elastic resultant |f0 + f1|; stiffness: dF/d(delta) for Eq. 27.
  NormalForce<double> nf;
  NodeLoads elastic;  // -grad U at the nodes (m0 = m1 = 0)
  double p0, p1;      // node overlaps, for wall_line_energy
  double blend;       // w
};

// nullopt when neither end penetrates (then no station does).
std::optional<WallLineContact> plane_line_contact(const Segment& a, const Plane& w,
                                                  const WallLineParams& p);

// U(p0, p1) of the contact above (stored elastic energy, J).
double wall_line_energy(double p0, double p1, const WallLineParams& p);

}  // namespace fiberdem::contact
