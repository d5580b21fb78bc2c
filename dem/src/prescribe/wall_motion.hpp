#pragma once
// Prescribed motion of a plane wall: a program of segments executed in order
// (constant velocity until a duration, a position or a force limit is
// reached; velocity 0 is a hold). The piston of the compression study is a
// wall with such a program (load-unload cycles expand into segments).
#include <cmath>
#include <limits>
#include <cstddef>

#include "fiberdem/model/scene.hpp"

namespace fiberdem {

class WallMotion {
 public:
  WallMotion() = default;
  explicit WallMotion(const Wall& w) : program_(w.motion), axis_(w.travel_axis) {}

  bool active() const { return !program_.empty() && seg_ < program_.size(); }
  bool finished() const { return !program_.empty() && seg_ >= program_.size(); }
  bool has_program() const { return !program_.empty(); }
  std::size_t segment() const { return seg_; }
  double start_position() const { return start_; }  // NaN until resolve_start
  // Time the whole program takes from its start at `start` (position along
  // the travel axis), or +inf when a segment ends on a force.
  double total_time(double start) const {
    double t = 0.0, pos = start;
    for (const auto& s : program_) {
      if (s.until_force) return std::numeric_limits<double>::infinity();
      if (s.until_position && s.velocity != 0.0) {
        t += std::abs(*s.until_position - pos) / std::abs(s.velocity);
        pos = *s.until_position;
      } else {
        t += s.duration;
        pos += s.velocity * s.duration;
      }
    }
    return t;
  }
  double segment_time() const { return seg_time_; }
  // Velocity vector during the coming step.
  Eigen::Vector3d velocity() const { return active() ? Eigen::Vector3d(program_[seg_].velocity * axis_) : Eigen::Vector3d::Zero(); }

  // Move `point` over dt; `normal_force` is the wall's current compressive
  // normal force (for until_force). Advances to the next segment when the
  // current one ends.
  void advance(Eigen::Vector3d& point, double dt, double normal_force);
  void restore(std::size_t seg, double seg_time) { seg_ = seg; seg_time_ = seg_time; }
  // Replace "return to start" targets (infinite positions) by `start`.
  void resolve_start(double start) {
    start_ = start;
    for (auto& s : program_)
      if (s.until_position && !std::isfinite(*s.until_position)) s.until_position = start;
  }

 private:
  std::vector<MotionSegment> program_;
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  std::size_t seg_ = 0;
  double start_ = std::numeric_limits<double>::quiet_NaN();
  double seg_time_ = 0.0;
};

}  // namespace fiberdem
