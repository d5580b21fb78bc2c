#pragma once
// Squared distance between two line segments (the axes of two fiber
// elements). This is the neighbor-search criterion only: it returns a
// distance, not a contact classification (that lives in dem/src/contact).
#include <Eigen/Core>

namespace fiberdem::neighbor {

// Squared distance from point p to segment [a, b]. A zero-length segment is
// the point a.
double point_segment_distance_squared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b);

// Squared distance between segments [p0, p1] and [q0, q1].
//
// f(s, t) = |p0 + s d1 - q0 - t d2|^2 is convex on the unit square. The
// stationary point in s is clamped to [0, 1], t is the best parameter for it,
// and when that t leaves [0, 1] it is clamped and s re-optimised. For convex
// f this satisfies the KKT conditions of the constrained minimum; parallel
// and zero-length segments are named branches.
double segment_distance_squared(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

}  // namespace fiberdem::neighbor
