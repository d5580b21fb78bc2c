#pragma once
// Fiber mass and volume: what the scene-level checks (packing, stability)
// and the engine's node state both need, so it lives in the model.
#include <vector>

#include "fiberdem/model/scene.hpp"

namespace fiberdem {

// Mass and inertia lumping of one fiber (docs/model.md): node masses
// proportional to the length each node represents (interior l_b, ends
// l_b/2 + r) of the sphero-cylinder's mass rho (pi r^2 (L - 2r) + 4/3 pi r^3).
struct LumpedFiber {
  std::vector<double> mass, inertia;
  double rest_length = 0.0;
  double total_mass = 0.0;
};
LumpedFiber lump_fiber(const FiberSpec& f, const Material& m, NodeInertia inertia);
double fiber_volume(double length, double radius);

}  // namespace fiberdem
