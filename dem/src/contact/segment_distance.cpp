// Segment-segment closest points: classification, then the case formula.
#include "contact/segment_distance.hpp"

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
// segment b, or an end of b against segment a. Only the edges in `edges`
// (bit 0: s = 0, 1: s = 1, 2: t = 0, 3: t = 1) are tried. Ties keep the
// first candidate in the fixed order s=0, s=1, t=0, t=1 (deterministic).
ClosestPoints boundary_minimum(const Segment& a, const Segment& b, const Vector3d& da, double aa,
                               const Vector3d& db, double bb, unsigned edges = 0xFu) {
  int best = -1;
  double d2 = 0.0;
  Projection pr{};
  const auto consider = [&](int edge, const Vector3d& q0, const Vector3d& d, double dd,
                            const Vector3d& x) {
    if (!(edges & (1u << edge))) return;
    const Projection c = project(q0, d, dd, x);
    if (best < 0 || c.dist2 < d2) {
      best = edge;
      d2 = c.dist2;
      pr = c;
    }
  };
  consider(0, b.p0, db, bb, a.p0);  // s = 0
  consider(1, b.p0, db, bb, a.p1);  // s = 1
  consider(2, a.p0, da, aa, b.p0);  // t = 0
  consider(3, a.p0, da, aa, b.p1);  // t = 1
  switch (best) {
    case 0:
      return make(at_end(pr.t) ? SegmentCase::end_end : SegmentCase::end_side, 0.0, pr.t, a.p0,
                  pr.p, 0.0);
    case 1:
      return make(at_end(pr.t) ? SegmentCase::end_end : SegmentCase::end_side, 1.0, pr.t, a.p1,
                  pr.p, 0.0);
    case 2:
      return make(at_end(pr.t) ? SegmentCase::end_end : SegmentCase::side_end, pr.t, 0.0, pr.p,
                  b.p0, 0.0);
    default:
      return make(at_end(pr.t) ? SegmentCase::end_end : SegmentCase::side_end, pr.t, 1.0, pr.p,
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
  // boundary, and on an edge whose constraint the line-line solution
  // violates (KKT: at a boundary minimum x* on edge E with outward normal
  // n, grad f(x*) = -lambda n, lambda > 0, and convexity gives
  // n.(x_line - x*) > 0). At most two edges instead of four.
  const unsigned edges = (s < 0.0 ? 1u : 0u) | (s > 1.0 ? 2u : 0u) | (t < 0.0 ? 4u : 0u) | (t > 1.0 ? 8u : 0u);
  // (No bit only for NaN input: then try all four, so the NaN shows.)
  return boundary_minimum(a, b, da, aa, db, bb, edges != 0u ? edges : 0xFu);
}

}  // namespace fiberdem::contact
