#include "neighbor/segment_distance.hpp"

#include <algorithm>

namespace fiberdem::neighbor {

namespace {
// Above this sin^2(angle) the 2x2 system for the stationary point is well
// conditioned (relative error of s ~ eps/sin^2 <= 1e-10) and the fast
// clamp-and-project path is used.
constexpr double kWellConditionedSin2 = 1e-6;
// Below this sin^2(angle) the stationary point is not computed at all.
constexpr double kParallelSin2 = 1e-14;

// Nearly parallel or parallel segments: the minimum is the stationary point
// when it is inside the square, else on one of the edges s = 0, s = 1, t = 0,
// t = 1 (four point-segment distances, exact for parallel segments). Every
// candidate is the distance of two actual points, so the smallest one never
// underestimates.
double nearly_parallel_distance_squared(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                        const Eigen::Vector3d& q0, const Eigen::Vector3d& q1,
                                        double a, double b, double c, double e, double f,
                                        double denom) {
  const double edges = std::min(std::min(point_segment_distance_squared(p0, q0, q1),
                                         point_segment_distance_squared(p1, q0, q1)),
                                std::min(point_segment_distance_squared(q0, p0, p1),
                                         point_segment_distance_squared(q1, p0, p1)));
  if (denom > kParallelSin2 * a * e) {
    const double s = (b * f - c * e) / denom;
    const double t = (a * f - b * c) / denom;
    if (s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0) {
      return std::min(edges, ((p0 - q0) + s * (p1 - p0) - t * (q1 - q0)).squaredNorm());
    }
  }
  return edges;
}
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
  const double f = d2.dot(r);
  if (a <= 0.0 && e <= 0.0) {
    return r.squaredNorm();  // two points
  }
  if (a <= 0.0) {
    return point_segment_distance_squared(p0, q0, q1);
  }
  if (e <= 0.0) {
    return point_segment_distance_squared(q0, p0, p1);
  }
  const double b = d1.dot(d2);
  const double c = d1.dot(r);
  const double denom = a * e - b * b;  // = |d1 x d2|^2 >= 0 up to round-off
  if (!(denom > kWellConditionedSin2 * a * e)) {
    return nearly_parallel_distance_squared(p0, p1, q0, q1, a, b, c, e, f, denom);
  }
  // Stationary point of |r + s d1 - t d2|^2 (a s - b t = -c, b s - e t = -f),
  // t eliminated, s clamped to [0, 1]; then the best t for that s; if it
  // leaves [0, 1], clamp it and take the best s for that t. By convexity the
  // result satisfies the KKT conditions of the box-constrained minimum: along
  // the valley t(s) the function decreases towards the unconstrained minimum,
  // so a clamped s has the right gradient sign.
  double s = std::clamp((b * f - c * e) / denom, 0.0, 1.0);
  double t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return (r + s * d1 - t * d2).squaredNorm();
}

}  // namespace fiberdem::neighbor
