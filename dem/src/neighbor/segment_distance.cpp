#include "fiberdem/neighbor/segment_distance.hpp"

#include <algorithm>

namespace fiberdem::neighbor {

namespace {
// The stationary point is trusted without looking at the edges only when the
// segments are clearly skewed: sin^2(angle) above this. Below it the 2x2
// system is ill-conditioned, and the edge candidates decide (they are exact
// for parallel segments).
constexpr double kWellConditionedSin2 = 1e-6;
// Below this sin^2(angle) the stationary point is not computed at all.
constexpr double kParallelSin2 = 1e-14;
}  // namespace

double point_segment_distance_squared(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double len2 = d.squaredNorm();
  double t = 0.0;
  if (len2 > 0.0) {
    t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
  }
  return (a + t * d - p).squaredNorm();
}

double segment_distance_squared(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0;
  const Eigen::Vector3d d2 = q1 - q0;
  const Eigen::Vector3d r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double b = d1.dot(d2);
  const double ae = a * e;
  const double denom = ae - b * b;  // = |d1 x d2|^2 >= 0 up to round-off

  double best = -1.0;
  if (ae > 0.0 && denom > kParallelSin2 * ae) {
    // Stationary point of |r + s d1 - t d2|^2:
    //   a s - b t = -c,  b s - e t = -f.
    const double c = d1.dot(r);
    const double f = d2.dot(r);
    const double s = (b * f - c * e) / denom;
    const double t = (a * f - b * c) / denom;
    if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) {
      best = (r + s * d1 - t * d2).squaredNorm();
      if (denom > kWellConditionedSin2 * ae) {
        return best;
      }
    }
  }
  // Minimum on the boundary of the parameter square: four point-segment
  // distances (edges s = 0, s = 1, t = 0, t = 1).
  const double edges = std::min(std::min(point_segment_distance_squared(p0, q0, q1),
                                         point_segment_distance_squared(p1, q0, q1)),
                                std::min(point_segment_distance_squared(q0, p0, p1),
                                         point_segment_distance_squared(q1, p0, p1)));
  return best < 0.0 ? edges : std::min(best, edges);
}

}  // namespace fiberdem::neighbor
