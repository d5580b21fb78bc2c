#pragma once
// Fiber-fiber contact of nearly parallel elements as the gradient of one
// energy (issue 16, docs/stability.md finding 2; the fiber-pair counterpart of
// wall_line.hpp, docs/contact.md "Nearly parallel fibers from one energy").
//
// Line part (Eq. 18 as a line load): 9 material stations x_i = a(s_i),
// s_i = i / 8, on element a (the pair's first, canonical element), trapezoidal
// weights w_i (sum 1). Each station is a point spring against b's axis:
//   p_i = (r_a + r_b) - |x_i - b(t_i)|,  t_i = x_i's projection on b,
//   U_line = sum_i w_i E_18(max(p_i, 0), L0),
// E_18(delta, L) the stored energy of Eq. 18 (normal_energy.hpp) with
// L0 = a's rest length in its log term, so two aligned elements of equal
// length at a uniform overlap give Eq. 18 exactly. t_i is clamped into
// [0, 1] (beyond a free end of b the station meets b's end hemisphere:
// continuous), and a station beyond the bisector plane of an interior joint
// of b is left out (b's neighbour counts it; on the plane the two distances
// are equal, so the sum over the pairs is continuous, also at a kink).
// Full and partial contact are one formula (a station enters and leaves with
// E = F = 0); no switch where an end of the overlap lifts.
//
// Point part: the point law at the closest points (Eqs. 16, 17, 19-21, what
// element_contact gives with no parallel rule), U_point = its stored energy
// E(delta, theta, L_c).
//
// Blend: U = lambda U_line + (1 - lambda) U_point, lambda = (1 - w_theta) w_o,
//   w_theta = smoothstep((L0 sin theta - L0 sin phi) / (L0 (sin 2 phi - sin phi) + c p)),
//   w_o     = smoothstep(o / (r_a + r_b)),
// smoothstep(t) = 3 t^2 - 2 t^3 on [0, 1] (0 below, 1 above; C1), phi =
// GeometryOptions::parallel_angle (0.02 rad), p the closest-point overlap,
// c = fiber_line_band_overlap_factor = 2 (the band widens with the overlap, as
// for walls: with a fixed band the couple (U_point - U_line) d lambda is a
// tilt spring growing as (p / band)^2), o the length of the overlap of b's
// projection on a's axis (negative when they are disjoint: two fibers end to
// end keep Eq. 16). lambda = 0 is the former point contact exactly.
//
// Node forces: -grad U at the 4 nodes (no moments). The gradient of U_line is
// analytic; that of lambda and U_point (which depend on the closest points,
// theta and L_c) is taken by central differences of those functions of the 12
// node coordinates, only where 0 < lambda < 1 (the blend band).
#include <array>
#include <optional>

#include "contact/contact_geometry.hpp"
#include "fiberdem/contact/normal_laws.hpp"

namespace fiberdem::contact {

struct FiberLineParams {
  double ra = 0.0, rb = 0.0;     // radii [m]
  double e_star = 0.0;           // pair modulus (Eq. 16 convention) [Pa]
  NormalLawParams law;           // kappa, alpha (model must be geometry_dependent)
  double rest_length = 0.0;      // L0: a's cylinder length at rest [m]
  double parallel_angle = 0.02;  // GeometryOptions::parallel_angle [rad]
  FreeEnds ends;                 // which element ends are free fiber ends
  // At an interior joint of b: the normal of the plane that splits space
  // between b and its neighbour there, unit(d_prev) + unit(d_b) at b's end 0,
  // unit(d_b) + unit(d_next) at end 1 (the joint's bisector plane: on it the
  // distances to the two elements are equal, also at a kink, so a station
  // passes from one pair to the other without a jump). Zero: the plane normal
  // to b's axis (a straight joint).
  Eigen::Vector3d b_cut0 = Eigen::Vector3d::Zero(), b_cut1 = Eigen::Vector3d::Zero();
};

inline constexpr int fiber_line_stations = 9;
inline constexpr double fiber_line_band_overlap_factor = 2.0;

// The point contact at the closest points (element_contact without the
// parallel rule), for the point part and for lambda = 0.
std::optional<ContactGeometry> fiber_point_contact(const Segment& a, const Segment& b,
                                                   const FiberLineParams& p);

// lambda (the line part's share) of the pair; 0 outside the band.
double fiber_line_share(const Segment& a, const Segment& b, const FiberLineParams& p);

struct FiberLineContact {
  // For friction, damping and output: type cylinder_parallel; s the place of
  // the elastic resultant on a (clamped into [0, 1]), t its projection on b,
  // normal the resultant's direction, delta the blend of the penetrating
  // stations' mean overlap and the closest-point overlap, contact_length the
  // blend of the penetrating length and the point law's L_c.
  ContactGeometry g;
  NormalForce<double> nf;     // |elastic resultant|, stiffness for Eq. 27
  std::array<Eigen::Vector3d, 4> f;  // -grad U at a0, a1, b0, b1
  double energy;              // U
  double share;               // lambda
};

// nullopt when lambda = 0 (use the point contact) or when U has no gradient
// (no station penetrates and no point part). keep_point: whether the joint
// rule keeps the point contact for this pair (false: U_point = 0 here, the
// neighbouring pair owns it).
std::optional<FiberLineContact> fiber_line_contact(const Segment& a, const Segment& b,
                                                   const FiberLineParams& p, bool keep_point);

// U of the contact above (J).
double fiber_line_energy(const Segment& a, const Segment& b, const FiberLineParams& p,
                         bool keep_point);

}  // namespace fiberdem::contact
