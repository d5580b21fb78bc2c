// Element-wall contact geometry: flat wall (plane, piston, bottom) and the
// inside of a cylindrical container. Types wall_parallel (Eq. 22) and
// wall_end (Eq. 23).
#include <cassert>
#include <cmath>

#include <Eigen/Geometry>

#include "contact/angle.hpp"
#include "contact/contact_geometry.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

// Centroid (axis parameter from end 0) of a linear overlap profile p0 -> p1
// over the element, both > 0: (p0 + 2 p1) / (3 (p0 + p1)); 1/2 when equal,
// 1/3 when p1 -> 0.
double trapezoid_centroid(double p0, double p1) { return (p0 + 2.0 * p1) / (3.0 * (p0 + p1)); }

ContactGeometry finish(ContactType type, double delta, const Vector3d& normal,
                       const Vector3d& axis_point, double ra, double s, double theta,
                       double contact_length) {
  ContactGeometry g{};
  g.type = type;
  g.delta = delta;
  g.normal = normal;
  g.point = axis_point - (ra - 0.5 * delta) * normal;  // middle of the overlap zone
  g.s = s;
  g.t = 0.0;
  g.theta = theta;
  g.contact_length = contact_length;
  return g;
}

}  // namespace

std::optional<ContactGeometry> plane_contact(const Segment& a, double ra, const Plane& w,
                                             const GeometryOptions& options) {
  assert(std::abs(w.normal.squaredNorm() - 1.0) < 1e-12 && "Plane::normal must be unit length");
  const Vector3d d = a.p1 - a.p0;
  const double h0 = (a.p0 - w.point).dot(w.normal);  // signed heights of the nodes
  const double h1 = (a.p1 - w.point).dot(w.normal);
  const double hn = d.dot(w.normal);
  const double length = d.norm();
  // Angle between the axis and the wall surface (atan2, exact near 0).
  const double phi = acute_angle(std::abs(hn), (d - hn * w.normal).norm());
  const bool both_in = ra - h0 > 0.0 && ra - h1 > 0.0;
  if (length > 0.0 && phi <= options.wall_parallel_angle && both_in) {
    // Eq. 22: L_c is the cylinder length of the element, the overlap its
    // mean (h is linear in s), the resultant at the centroid of the
    // trapezoidal overlap profile (where a line load proportional to the
    // overlap has it: with it the node forces derive from a potential).
    const double p0 = ra - h0, p1 = ra - h1;
    const double sc = trapezoid_centroid(p0, p1);
    auto g = finish(ContactType::wall_parallel, 0.5 * (p0 + p1), w.normal, a.p0 + sc * d, ra, sc,
                    phi, length);
    g.spans_element = true;
    return g;
  }
  // Eq. 23 at the deeper end (h is linear in s, so its minimum is at an end).
  const bool first = h0 <= h1;
  const double delta = ra - (first ? h0 : h1);
  if (!(delta > 0.0)) return std::nullopt;
  if (length > 0.0 && phi <= options.wall_parallel_angle) {
    // Nearly parallel with one end out: Eq. 22 over the penetrating part
    // only, L_c = L p_in / (p_in - p_out), at its mean overlap p_in / 2, the
    // resultant at the centroid of the triangular profile (L_c / 3 from the
    // deep end). At the moment the other end touches this equals the
    // both-ends case, so the force and its point do not jump there
    // (docs/contact.md, "Partial line contact").
    const double p_out = ra - (first ? h1 : h0);
    const double lp = length * delta / (delta - p_out);
    const double sc = first ? lp / (3.0 * length) : 1.0 - lp / (3.0 * length);
    return finish(ContactType::wall_parallel, 0.5 * delta, w.normal, a.p0 + sc * d, ra, sc, phi,
                  lp);
  }
  return finish(ContactType::wall_end, delta, w.normal, first ? a.p0 : a.p1, ra,
                first ? 0.0 : 1.0, phi, 0.0);
}

WallContacts inner_cylinder_contacts(const Segment& a, double ra, const InnerCylinder& c,
                                     const GeometryOptions& options) {
  assert(std::abs(c.axis_dir.squaredNorm() - 1.0) < 1e-12 &&
         "InnerCylinder::axis_dir must be unit length");
  const Vector3d& u = c.axis_dir;
  const auto radial = [&](const Vector3d& x) {  // from the axis to x, perpendicular to it
    const Vector3d q = x - c.axis_point;
    return Vector3d(q - q.dot(u) * u);
  };
  const Vector3d w0 = radial(a.p0);
  const Vector3d w1 = radial(a.p1);
  const double rho0 = w0.norm();
  const double rho1 = w1.norm();
  const double delta0 = rho0 + ra - c.radius;
  const double delta1 = rho1 + ra - c.radius;
  WallContacts out{};
  if (!(delta0 > 0.0) && !(delta1 > 0.0)) return out;  // rho is convex: ends are deepest
  const Vector3d d = a.p1 - a.p0;
  const double length = d.norm();
  // Angle between the element axis and the cylinder axis.
  const double phi = acute_angle(d.cross(u).norm(), std::abs(d.dot(u)));
  const auto inward = [&](const Vector3d& wr, double rho) {
    return rho > 0.0 ? Vector3d(-wr / rho) : detail::any_perpendicular(u);
  };
  if (length > 0.0 && phi <= options.wall_parallel_angle && delta0 > 0.0 && delta1 > 0.0) {
    // Overlap: the mean of the two end overlaps. rho is convex along the
    // element, so the overlap at the middle can be negative while both ends
    // penetrate (a chord of the concave wall); the mean is always > 0 here.
    // Resultant at the centroid of the (linear) overlap profile, as for planes.
    const double sc = trapezoid_centroid(delta0, delta1);
    const Vector3d pc = a.p0 + sc * d;
    const Vector3d wm = radial(pc);
    out.items[0] = finish(ContactType::wall_parallel, 0.5 * (delta0 + delta1), inward(wm, wm.norm()),
                          pc, ra, sc, phi, length);
    out.items[0].spans_element = true;
    out.count = 1;
    return out;
  }
  if (length > 0.0 && phi <= options.wall_parallel_angle) {
    // One end out (see plane_contact): Eq. 22 over the penetrating part,
    // with the overlap treated as linear along the nearly axial element.
    const bool in0 = delta0 > 0.0;
    const double p_in = in0 ? delta0 : delta1, p_out = in0 ? delta1 : delta0;
    const double lp = length * p_in / (p_in - p_out);
    const double sc = in0 ? lp / (3.0 * length) : 1.0 - lp / (3.0 * length);
    const Vector3d pc = a.p0 + sc * d;
    const Vector3d wm = radial(pc);
    out.items[0] = finish(ContactType::wall_parallel, 0.5 * p_in, inward(wm, wm.norm()), pc, ra, sc,
                          phi, lp);
    out.count = 1;
    return out;
  }
  // Deeper end first (ties: node 0), then the other end if it penetrates too
  // (a chord pressed against the concave wall touches with both ends).
  const bool first = rho0 >= rho1;
  const auto end_contact = [&](bool node0) {
    return finish(ContactType::wall_end, node0 ? delta0 : delta1,
                  inward(node0 ? w0 : w1, node0 ? rho0 : rho1), node0 ? a.p0 : a.p1, ra,
                  node0 ? 0.0 : 1.0, phi, 0.0);
  };
  out.items[0] = end_contact(first);
  out.count = 1;
  if (length > 0.0 && (first ? delta1 : delta0) > 0.0) {
    out.items[1] = end_contact(!first);
    out.count = 2;
  }
  return out;
}

std::optional<ContactGeometry> inner_cylinder_contact(const Segment& a, double ra,
                                                      const InnerCylinder& c,
                                                      const GeometryOptions& options) {
  const WallContacts all = inner_cylinder_contacts(a, ra, c, options);
  if (all.count == 0) return std::nullopt;
  return all.items[0];
}

}  // namespace fiberdem::contact
