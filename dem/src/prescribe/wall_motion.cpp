#include "prescribe/wall_motion.hpp"

namespace fiberdem {

void WallMotion::advance(Eigen::Vector3d& point, double dt, double normal_force) {
  if (!active()) return;
  const MotionSegment& s = program_[seg_];
  // Force limit first: it ends the segment before the wall moves further.
  if (s.until_force && normal_force >= *s.until_force) {
    ++seg_;
    seg_time_ = 0.0;
    return;
  }
  point += s.velocity * dt * axis_;
  seg_time_ += dt;
  bool done = s.duration > 0.0 && seg_time_ >= s.duration - 1e-12 * s.duration;
  if (s.until_position) {
    const double pos = point.dot(axis_);
    if ((s.velocity < 0.0 && pos <= *s.until_position) ||
        (s.velocity > 0.0 && pos >= *s.until_position))
      done = true;
  }
  if (done) {
    ++seg_;
    seg_time_ = 0.0;
  }
}

}  // namespace fiberdem
