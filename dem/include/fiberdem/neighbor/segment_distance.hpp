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
// The squared distance f(s, t) = |p0 + s d1 - q0 - t d2|^2 is convex on the
// unit square, so its minimum is either the unconstrained stationary point
// (when it lies inside the square and the segments are not parallel) or lies
// on one of the four edges s = 0, s = 1, t = 0, t = 1, each of which is a
// point-segment distance. Every candidate is a distance between two actual
// points of the segments, so taking the smallest candidate never
// underestimates, and parallel or degenerate segments need no special branch
// beyond skipping the stationary point.
double segment_distance_squared(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

}  // namespace fiberdem::neighbor
