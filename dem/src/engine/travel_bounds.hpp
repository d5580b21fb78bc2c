#pragma once
// Per element, the sum over steps of the larger displacement of its two
// nodes (plus a round-off allowance): the distance of two element axes
// shrinks by at most the sum of both elements' increases, so a pair (or an
// element-wall test) whose margin exceeds that since it was measured cannot
// touch and is skipped exactly. Per element, not global: one fast fiber end
// does not force every pair of a slow bed to be evaluated. The travel is
// measured from the positions themselves (whoever moved them: a step, a
// restored checkpoint, a test).
#include <vector>

#include "engine/elements.hpp"

namespace fiberdem {

class TravelBounds {
 public:
  // Add the travel since the last call (the first call starts every sum at 0).
  void update(const StepInput& in, const ElementTable& el);
  // Per element; empty before the first update.
  const std::vector<double>& element_travel() const { return elem_travel_; }

 private:
  std::vector<double> elem_travel_;
  std::vector<double> node_d2_;          // scratch: squared node displacement of the step
  std::vector<Eigen::Vector3d> x_prev_;  // positions at the last update
};

}  // namespace fiberdem
