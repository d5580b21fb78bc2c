#pragma once
// The container observables of a bed in a cylinder (paper Sec. 4): wetted
// height, solid fraction phi, and the wall stresses sigma_rr (radial normal
// force over the wetted area) and sigma_ry (axial drag over it). Reads the
// walls and the nodes; owns nothing.
#include <vector>

#include "engine/wall_set.hpp"

namespace fiberdem {

struct ContainerState {
  double wetted_height = 0.0;   // m
  double solid_fraction = 0.0;  // fiber volume / container volume below the wetted height
  double sigma_rr = 0.0;        // Pa
  double sigma_ry = 0.0;        // Pa
  double stress_ratio = 0.0;    // sigma_ry / sigma_rr (0 when sigma_rr = 0)
};

// Wetted height below the piston (downward-facing plane) above the bottom
// (upward-facing plane); with no piston, the top of the fibers.
double wetted_height(const WallSet& walls, const NodeArrays& nd,
                     const std::vector<FiberRange>& fibers);
// Fiber volume over the container volume below the wetted height (NaN
// without a cylinder wall).
double solid_fraction(const WallSet& walls, const NodeArrays& nd,
                      const std::vector<FiberRange>& fibers, double fiber_volume);
// All of them, for the (last) cylinder wall; false without one.
bool observe_container(const WallSet& walls, const NodeArrays& nd,
                       const std::vector<FiberRange>& fibers, double fiber_volume,
                       ContainerState& out);

}  // namespace fiberdem
