#pragma once
// Closest points of two segment axes (paper Eq. 15 needs L_sh, the shortest
// distance between the major axes of two elements). Classify first, then
// compute the formula valid for that case (IPC-toolkit style): the closed form
// of the two infinite lines is used only when it lands inside both segments;
// otherwise the minimum lies on the boundary of the (s, t) square and is one
// of four point-segment projections. Parallel and zero-length segments are
// named branches with tolerances relative to the segment lengths.
//
// Conventions (docs/contact.md):
//   a(s) = a.p0 + s (a.p1 - a.p0), s in [0, 1]; b(t) likewise, t in [0, 1].
//   "end" means the parameter is exactly 0 or 1 after clamping.
#include <array>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>

namespace fiberdem::contact {

// Element axis: segment from node a (p0) to node b (p1); the radius is kept
// separately.
struct Segment {
  Eigen::Vector3d p0, p1;
};

// Which features of the two segments are closest. end_side: a's point at an
// end of a, b's point inside b; side_end: the reverse.
enum class SegmentCase : std::uint8_t { side_side, end_side, side_end, end_end, parallel, degenerate };
inline constexpr std::array<std::string_view, 6> segment_case_names = {
    "side_side", "end_side", "side_end", "end_end", "parallel", "degenerate"};
constexpr std::string_view to_string(SegmentCase c) {
  return segment_case_names[static_cast<std::size_t>(c)];
}

struct ClosestPoints {
  SegmentCase kind;
  double s, t;             // parameters in [0, 1] on a and b
  Eigen::Vector3d pa, pb;  // a(s), b(t)
  double distance;         // |pa - pb|
  // Length of the overlap of the projections of the two segments on a's axis
  // (kind == parallel only, then > 0), else 0.
  double parallel_overlap;
};

// Segments are parallel when |d_a x d_b| <= parallel_sin_tolerance |d_a| |d_b|,
// i.e. sin(angle) <= 1e-7. Why this value: in the line-line closed form the
// parameter error is about eps |r| / (L sin(angle)) (eps = 2.2e-16), so at
// 1e-7 it is ~1e-9 relative; in the parallel branch the distance is taken at
// the middle of the overlap, which differs from the true minimum by at most
// L sin(angle) / 2 = 5e-8 L. Both sides of the switch are accurate to < 1e-7 L.
inline constexpr double parallel_sin_tolerance = 1e-7;
// A segment is degenerate (a point) when its length is <= 1e-12 times the
// longer of the two segments (or both are exactly zero).
inline constexpr double degenerate_length_ratio = 1e-12;

ClosestPoints closest_points(const Segment& a, const Segment& b);

// Parameter in [0, 1] of the point of segment a closest to x (0 for a
// zero-length segment).
double closest_parameter(const Segment& a, const Eigen::Vector3d& x);

}  // namespace fiberdem::contact
