// Fiber-fiber contact geometry and type classification (paper Fig. 3).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "contact/angle.hpp"
#include "contact/contact_geometry.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

// Below this fraction of r_a + r_b the axis points are treated as coincident
// and the normal falls back to the axis cross product (its limit).
constexpr double coincident_fraction = 1e-12;

double distance_to_segment(const Segment& b, const Vector3d& x) {
  const double t = closest_parameter(b, x);
  return (x - (b.p0 + t * (b.p1 - b.p0))).norm();
}

std::string check_angle(const char* key, double v) {
  if (!(v >= 0.0 && v < 0.5 * 3.14159265358979323846)) {
    std::ostringstream os;
    os << "contact." << key << " = " << v << ": must be in [0, pi/2)";
    return os.str();
  }
  return {};
}

}  // namespace

namespace detail {
Vector3d any_perpendicular(const Vector3d& d) {
  // Cross with the coordinate axis least aligned with d: well conditioned.
  Eigen::Index i = 0;
  d.cwiseAbs().minCoeff(&i);
  return d.cross(Vector3d::Unit(i)).normalized();
}
}  // namespace detail

std::string GeometryOptions::validate() const {
  std::string m = check_angle("parallel_angle", parallel_angle);
  if (!m.empty()) return m;
  return check_angle("wall_parallel_angle", wall_parallel_angle);
}

double skewed_contact_length(double s, double length_a, double t, double length_b, FreeEnds ends) {
  // Extent of each body on either side of the contact point along its axis.
  const double a_lo = ends.a0 ? s * length_a : length_a;
  const double a_hi = ends.a1 ? (1.0 - s) * length_a : length_a;
  const double b_lo = ends.b0 ? t * length_b : length_b;
  const double b_hi = ends.b1 ? (1.0 - t) * length_b : length_b;
  return std::min(a_lo, b_lo) + std::min(a_hi, b_hi);
}

std::optional<ContactGeometry> element_contact(const Segment& a, double ra, const Segment& b,
                                               double rb, const GeometryOptions& options,
                                               double* axis_distance, FreeEnds ends) {
  const ClosestPoints cp = closest_points(a, b);
  if (axis_distance) *axis_distance = cp.distance;
  const double reach = ra + rb;
  if (cp.distance >= reach) return std::nullopt;  // most candidates end here

  const Vector3d da = a.p1 - a.p0;
  const Vector3d db = b.p1 - b.p0;
  const double la = da.norm();
  const double lb = db.norm();
  const Vector3d cross = da.cross(db);
  const bool degenerate = cp.kind == SegmentCase::degenerate;
  // From sin and cos (full accuracy near 0 and pi/2, unlike acos), as
  // atan2 of the two (angle.hpp).
  const double sin_part = cross.norm();
  const double cos_part = std::abs(da.dot(db));
  const double theta = degenerate ? 0.0 : acute_angle(sin_part, cos_part);

  ContactGeometry g{};
  g.theta = theta;
  Vector3d pa = cp.pa;
  Vector3d pb = cp.pb;
  double dist = cp.distance;
  bool classified = false;

  // Line contact (Eq. 18): nearly parallel, overlapping cylinder parts, and
  // the whole overlap (contact point: its middle) or a part of it (below)
  // penetrating.
  if (!degenerate && theta <= options.parallel_angle) {
    const double aa = la * la;
    const double u0 = (b.p0 - a.p0).dot(da) / aa;
    const double u1 = (b.p1 - a.p0).dot(da) / aa;
    const double lo = std::max(0.0, std::min(u0, u1));
    const double hi = std::min(1.0, std::max(u0, u1));
    if (hi > lo) {
      const double p_lo = reach - distance_to_segment(b, a.p0 + lo * da);
      const double p_hi = reach - distance_to_segment(b, a.p0 + hi * da);
      if (p_lo > 0.0 && p_hi > 0.0) {
        g.s = 0.5 * (lo + hi);
        g.contact_length = (hi - lo) * la;
        classified = true;
      } else if (p_lo > 0.0 || p_hi > 0.0) {
        // Partial line contact: one end of the overlap is out. Eq. 18 over
        // the penetrating part only (its length from the zero of the
        // penetration, interpolated linearly between the overlap ends), at
        // the middle of that part, with the overlap there. When the other end
        // touches this is the whole-overlap case, so neither the law nor the
        // point jumps (a fiber lying on another no longer flickers between
        // Eq. 18 and Eq. 17: docs/stability.md, finding 2).
        const bool lo_in = p_lo > 0.0;
        const double p_in = lo_in ? p_lo : p_hi, p_out = lo_in ? p_hi : p_lo;
        const double part = (hi - lo) * p_in / (p_in - p_out);
        g.s = lo_in ? lo + 0.5 * part : hi - 0.5 * part;
        g.contact_length = part * la;
        classified = true;
      }
      if (classified) {
        pa = a.p0 + g.s * da;
        g.t = closest_parameter(b, pa);
        pb = b.p0 + g.t * db;
        dist = (pa - pb).norm();
        g.type = ContactType::cylinder_parallel;
      }
    }
  }
  if (!classified) {
    g.s = cp.s;
    g.t = cp.t;
    g.contact_length = 0.0;
    if (cp.kind == SegmentCase::degenerate) {
      // A point element is a sphere: the other's point decides.
      const bool a_point = la <= lb;
      const double other = a_point ? cp.t : cp.s;
      g.type = (other == 0.0 || other == 1.0) ? ContactType::hemisphere_hemisphere
                                              : ContactType::hemisphere_cylinder;
    } else {
      // A closest point at an end is on a hemisphere only if that end is
      // free (a fiber end); at an interior joint the fiber is a cylinder.
      const bool a_end = cp.kind == SegmentCase::end_side || cp.kind == SegmentCase::end_end;
      const bool b_end = cp.kind == SegmentCase::side_end || cp.kind == SegmentCase::end_end;
      const bool cap_a = a_end && ((cp.s == 0.0 && ends.a0) || (cp.s == 1.0 && ends.a1));
      const bool cap_b = b_end && ((cp.t == 0.0 && ends.b0) || (cp.t == 1.0 && ends.b1));
      if (cap_a && cap_b) {
        g.type = ContactType::hemisphere_hemisphere;
      } else if (cap_a || cap_b) {
        g.type = ContactType::hemisphere_cylinder;
      } else {  // side_side, parallel (not all of the overlap inside), or ends at joints
        g.type = ContactType::cylinder_skewed;
        g.contact_length = skewed_contact_length(cp.s, la, cp.t, lb, ends);
      }
    }
  }

  g.delta = reach - dist;
  if (!(g.delta > 0.0)) return std::nullopt;
  if (dist > coincident_fraction * reach) {
    g.normal = (pa - pb) / dist;
  } else if (cross.squaredNorm() > 0.0 && !degenerate && theta > 0.0) {
    g.normal = cross.normalized();  // axes cross: the limit of (pa - pb)/|pa - pb| up to sign
  } else {
    const Vector3d axis = la >= lb ? da : db;
    g.normal = axis.squaredNorm() > 0.0 ? detail::any_perpendicular(axis) : Vector3d::UnitZ();
  }
  g.point = pa - (ra - 0.5 * g.delta) * g.normal;
  return g;
}

}  // namespace fiberdem::contact
