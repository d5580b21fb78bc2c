#pragma once
// Contact geometry of two elements, or of an element and a wall: overlap,
// normal, point, parameters, angle and contact length. No forces. The type
// classification of paper Fig. 3 and Section 3 (walls) is decided here, from
// geometry only (docs/contact.md lists every rule).
//
// Conventions:
//   delta > 0 is penetration (Eq. 15: delta = r_a + r_b - L_sh).
//   normal: unit, from b to a (from the wall into the fiber for walls), so a
//     repulsive normal force on a is +F_n * normal.
//   point: middle of the overlap zone along the normal,
//     point = pa - normal (r_a - delta / 2); for equal radii the midpoint of
//     the two axis points.
//   s, t: parameters on a and b of the axis points used (t = 0 for walls).
//   theta: acute angle between the axes in [0, pi/2] (fiber-fiber); for walls
//     the angle between the element axis and the wall surface (plane) or the
//     cylinder axis (inner cylinder).
//   contact_length: L_c of Eqs. 18, 20 and 22 (0 for point-contact types).
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "contact/segment_distance.hpp"
#include "fiberdem/contact/types.hpp"

namespace fiberdem::contact {

struct ContactGeometry {
  ContactType type;
  double delta;
  Eigen::Vector3d normal;
  Eigen::Vector3d point;
  double s, t;
  double theta;
  double contact_length;
  // Wall line contact (wall_parallel) with both element ends penetrating:
  // the line spans the whole element (the engine keeps its history slot).
  bool spans_element = false;
};

struct GeometryOptions {
  // Fiber-fiber: cylinder_parallel (Eq. 18) applies when the acute angle is
  // <= parallel_angle, the projections of the two cylinder parts overlap and
  // both ends of that overlap penetrate (the whole L_c is in contact). 0.02
  // rad: Eq. 21 is already within 6.4 % of F_n^max there, so the switch to
  // the skewed law changes the force little when both closest points are
  // inside; the line law covers side-by-side fibers whose closest points would
  // otherwise sit at an end (a point law for a line contact).
  double parallel_angle = 0.02;
  // Walls: wall_parallel (Eq. 22) when the angle between the element axis and
  // the wall (plane) or cylinder axis is <= wall_parallel_angle and both ends
  // of the element penetrate; otherwise wall_end (Eq. 23) at the deeper end.
  double wall_parallel_angle = 0.02;

  // Empty when valid, else "contact.<key> = <value>: <rule>".
  std::string validate() const;
};

// Which ends of the two elements are free, i.e. the end of a fiber: a real
// hemisphere. An end at an interior joint is covered by the neighbouring
// element (the fiber continues there), so a contact at it is typed as the
// cylinder the fiber is there, never as a hemisphere (issue 16), and the
// skewed L_c (Eq. 20) extends past it (see skewed_contact_length). The
// default, all free, is an isolated sphero-cylinder.
struct FreeEnds {
  bool a0 = true, a1 = true, b0 = true, b1 = true;
};

// Element a (radius ra) against element b (radius rb); nullopt when delta <= 0.
// axis_distance (optional): the closest distance of the two axes, also when
// there is no contact (the engine uses it to skip pairs that cannot touch yet).
std::optional<ContactGeometry> element_contact(const Segment& a, double ra, const Segment& b,
                                               double rb, const GeometryOptions& options,
                                               double* axis_distance = nullptr,
                                               FreeEnds ends = {});
inline std::optional<ContactGeometry> element_contact(const Segment& a, double ra,
                                                      const Segment& b, double rb) {
  return element_contact(a, ra, b, rb, GeometryOptions{});
}

// Skewed L_c (Eq. 20): overlap length after turning b about the contact point
// parallel to a from the acute side: b then covers [s La - t Lb, s La + (1-t) Lb]
// of a's axis, so L_c = min(s La, t Lb) + min((1-s) La, (1-t) Lb) for two
// isolated sphero-cylinders (the paper's case). Past an end that is a joint
// the fiber continues: the extent on that side is the arc length to the
// fiber's end capped at the element's length, i.e. the element length itself
// (e.g. (1-s) La becomes La when a has a next element). Then L_c is
// continuous as the contact point moves through a joint (at a joint both
// elements give the same value), it does not depend on where the element
// boundaries fall, and it is the paper's value wherever the paper's is
// unambiguous (an isolated element; the free end of a fiber).
double skewed_contact_length(double s, double length_a, double t, double length_b,
                             FreeEnds ends = {});

// Flat wall. normal must be unit length and point into the fiber side.
struct Plane {
  Eigen::Vector3d point, normal;
};
// The former classification of an element on a flat wall (Eq. 22 at the
// mean overlap of the penetrating part, angle switch to Eq. 23). The engine
// uses plane_line_contact (wall_line.hpp, Eqs. 22-23 from one energy) for
// elements with a cylinder part, this only for a point element.
std::optional<ContactGeometry> plane_contact(const Segment& a, double ra, const Plane& w,
                                             const GeometryOptions& options);
inline std::optional<ContactGeometry> plane_contact(const Segment& a, double ra, const Plane& w) {
  return plane_contact(a, ra, w, GeometryOptions{});
}

// Fibers inside a cylinder (container wall). axis_dir must be unit length.
struct InnerCylinder {
  Eigen::Vector3d axis_point, axis_dir;
  double radius;
};
// Single contact: wall_parallel, or wall_end at the deeper end.
std::optional<ContactGeometry> inner_cylinder_contact(const Segment& a, double ra,
                                                      const InnerCylinder& c,
                                                      const GeometryOptions& options);
inline std::optional<ContactGeometry> inner_cylinder_contact(const Segment& a, double ra,
                                                             const InnerCylinder& c) {
  return inner_cylinder_contact(a, ra, c, GeometryOptions{});
}

// All contacts of an element with the inside of a cylinder: one
// wall_parallel, or a wall_end at each penetrating end (deeper end first).
// Prefer this for the container: along a straight element the penetration
// into a concave wall is convex in s, so a chord can touch with both ends,
// and a fiber following the wall touches at every node; with one contact per
// element the joint rule could then drop real node contacts
// (tests/contact/joints_test.cpp, FiberAlongTheContainerWall).
struct WallContacts {
  std::array<ContactGeometry, 2> items;
  int count = 0;
};
WallContacts inner_cylinder_contacts(const Segment& a, double ra, const InnerCylinder& c,
                                     const GeometryOptions& options = {});

namespace detail {
// A unit vector perpendicular to d (d != 0), chosen deterministically.
Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& d);
}  // namespace detail

}  // namespace fiberdem::contact
