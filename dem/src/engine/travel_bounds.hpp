#pragma once
// Per element, the sum over steps of the larger displacement of its two
// nodes (plus a round-off allowance): the distance of two element axes
// shrinks by at most the sum of both elements' increases, so a pair (or an
// element-wall test) whose margin exceeds that since it was measured cannot
// touch and is skipped exactly. Per element, not global: one fast fiber end
// does not force every pair of a slow bed to be evaluated. The travel is
// measured from the positions themselves (whoever moved them: a step, a
// restored checkpoint, a test).
//
// Two passes a step: the node pass (every node's displacement since the
// last call, and their maximum, summed into a scene-wide bound) and the
// element pass. While nobody reads the element
// sums (no candidate pair, every wall out of reach: a scene "pays for
// nothing it does not contain", issue 22 item 5) the element pass is
// deferred: the step's scene-wide bound is kept pending and
// added to every element at the next element pass, which only makes the
// sums larger (the skips stay exact).
#include <cstdint>
#include <vector>

#include "engine/elements.hpp"

namespace fiberdem {

class TravelBounds {
 public:
  // The node pass, and the element pass when `elements` (the first call
  // starts every sum at 0); without it this step's scene-wide bound is kept
  // pending.
  void update(const StepInput& in, const ElementTable& el, bool elements = true);
  // Adds the pending bound to every element (when a deferred step's element
  // sums are wanted after all: a rebuild found candidate pairs).
  void flush(const ElementTable& el, int threads);
  // Per element; empty before the first update.
  const std::vector<double>& element_travel() const { return elem_travel_; }
  // A bound on how far any node moved in the last node pass (with the
  // round-off allowance), its sum over every node pass so far, and the part
  // not yet added to the element sums.
  double step_bound() const { return step_bound_; }
  double scene_travel() const { return scene_travel_; }
  double pending() const { return pending_; }
  std::int64_t deferred_steps() const { return deferred_; }

 private:
  std::vector<double> elem_travel_;
  std::vector<double> node_d2_;          // scratch: squared node displacement of the step
  std::vector<Eigen::Vector3d> x_prev_;  // positions at the last update
  double step_bound_ = 0.0, scene_travel_ = 0.0, pending_ = 0.0;
  std::int64_t deferred_ = 0;
};

}  // namespace fiberdem
