// Segment-segment closest points: classification, then the case formula.
#include "fiberdem/contact/segment_distance.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

struct Projection {
  double t;
  Vector3d p;
  double dist2;
};

// Closest point of segment q0 + t d (dd = |d|^2) to x, t clamped to [0, 1].
[[gnu::always_inline]] inline Projection project(const Vector3d& q0, const Vector3d& d, double dd, const Vector3d& x) {
  double t = dd > 0.0 ? (x - q0).dot(d) / dd : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vector3d p = q0 + t * d;
  return {t, p, (x - p).squaredNorm()};
}

bool at_end(double u) { return u == 0.0 || u == 1.0; }

ClosestPoints make(SegmentCase kind, double s, double t, const Vector3d& pa, const Vector3d& pb,
                   double overlap) {
  return {kind, s, t, pa, pb, (pa - pb).norm(), overlap};
}

// The minimum over the boundary of the (s, t) square: an end of a against
// segment b, or an end of b against segment a. Ties keep the first candidate
// in the fixed order s=0, s=1, t=0, t=1 (deterministic).
ClosestPoints boundary_minimum(const Segment& a, const Segment& b, const Vector3d& da, double aa,
                               const Vector3d& db, double bb) {
  const Projection c0 = project(b.p0, db, bb, a.p0);  // s = 0
  const Projection c1 = project(b.p0, db, bb, a.p1);  // s = 1
  const Projection c2 = project(a.p0, da, aa, b.p0);  // t = 0
  const Projection c3 = project(a.p0, da, aa, b.p1);  // t = 1
  int best = 0;
  double d2 = c0.dist2;
  if (c1.dist2 < d2) { best = 1; d2 = c1.dist2; }
  if (c2.dist2 < d2) { best = 2; d2 = c2.dist2; }
  if (c3.dist2 < d2) { best = 3; }
  switch (best) {
    case 0:
      return make(at_end(c0.t) ? SegmentCase::end_end : SegmentCase::end_side, 0.0, c0.t, a.p0,
                  c0.p, 0.0);
    case 1:
      return make(at_end(c1.t) ? SegmentCase::end_end : SegmentCase::end_side, 1.0, c1.t, a.p1,
                  c1.p, 0.0);
    case 2:
      return make(at_end(c2.t) ? SegmentCase::end_end : SegmentCase::side_end, c2.t, 0.0, c2.p,
                  b.p0, 0.0);
    default:
      return make(at_end(c3.t) ? SegmentCase::end_end : SegmentCase::side_end, c3.t, 1.0, c3.p,
                  b.p1, 0.0);
  }
}

}  // namespace

double closest_parameter(const Segment& a, const Eigen::Vector3d& x) {
  const Vector3d d = a.p1 - a.p0;
  return project(a.p0, d, d.squaredNorm(), x).t;
}

ClosestPoints closest_points(const Segment& a, const Segment& b) {
  const Vector3d da = a.p1 - a.p0;
  const Vector3d db = b.p1 - b.p0;
  const double aa = da.squaredNorm();
  const double bb = db.squaredNorm();

  // Case 1: zero-length segments (points). 0 <= 0 makes two exact points
  // degenerate as well.
  const double tiny = degenerate_length_ratio * degenerate_length_ratio * std::max(aa, bb);
  const bool deg_a = aa <= tiny;
  const bool deg_b = bb <= tiny;
  if (deg_a && deg_b) return make(SegmentCase::degenerate, 0.0, 0.0, a.p0, b.p0, 0.0);
  if (deg_a) {
    const Projection p = project(b.p0, db, bb, a.p0);
    return make(SegmentCase::degenerate, 0.0, p.t, a.p0, p.p, 0.0);
  }
  if (deg_b) {
    const Projection p = project(a.p0, da, aa, b.p0);
    return make(SegmentCase::degenerate, p.t, 0.0, p.p, b.p0, 0.0);
  }

  // Case 2: parallel within a tolerance relative to both lengths. The cross
  // product is formed directly (not as aa bb - (da.db)^2, which cancels
  // catastrophically for nearly parallel segments).
  const Vector3d n = da.cross(db);
  const double nn = n.squaredNorm();
  if (nn <= parallel_sin_tolerance * parallel_sin_tolerance * aa * bb) {
    const double u0 = (b.p0 - a.p0).dot(da) / aa;
    const double u1 = (b.p1 - a.p0).dot(da) / aa;
    const double lo = std::max(0.0, std::min(u0, u1));
    const double hi = std::min(1.0, std::max(u0, u1));
    if (hi > lo) {
      // Overlapping projections: the contact point is the middle of the
      // overlap, so it does not jump while the elements slide (model-notes).
      const double s = 0.5 * (lo + hi);
      const Vector3d pa = a.p0 + s * da;
      const Projection p = project(b.p0, db, bb, pa);
      return make(SegmentCase::parallel, s, p.t, pa, p.p, (hi - lo) * std::sqrt(aa));
    }
    // Disjoint (or touching in one point): the closest features are ends.
    return boundary_minimum(a, b, da, aa, db, bb);
  }

  // Case 3: the line-line closed form, valid if it lands inside the square.
  const Vector3d r = b.p0 - a.p0;
  const double s = r.cross(db).dot(n) / nn;
  const double t = r.cross(da).dot(n) / nn;
  if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) {
    const SegmentCase kind =
        at_end(s) ? (at_end(t) ? SegmentCase::end_end : SegmentCase::end_side)
                  : (at_end(t) ? SegmentCase::side_end : SegmentCase::side_side);
    return make(kind, s, t, a.p0 + s * da, b.p0 + t * db, 0.0);
  }
  // Case 4: the minimum of a convex function outside the square is on its
  // boundary.
  return boundary_minimum(a, b, da, aa, db, bb);
}

}  // namespace fiberdem::contact
