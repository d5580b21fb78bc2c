#pragma once
// The cantilever of paper Fig. 2: a fiber clamped at node 0 (translation and
// rotation), a vertical dead load at the last node, gravity off, solved to
// static equilibrium with numerical (global) damping.
#include "fiberdem/model/scene.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem::verify {

struct CantileverSetup {
  double radius = 1.2e-3, length = 0.06;  // L tip to tip (paper fiber, AR 25)
  double youngs = 6.35e6, poisson = 0.3, density = 1157.5;
  int nodes = 11;
  double alpha = 1.0;  // F Lb^2 / (E I), Lb = clamp-to-load-node span = L - 2 r
};

struct CantileverResult {
  double y0_over_L = 0.0, shortening_over_L = 0.0;
  double span = 0.0;  // Lb
  RunSummary summary;
};

Scene cantilever_scene(const CantileverSetup& c);
CantileverResult solve_cantilever(const CantileverSetup& c);

}  // namespace fiberdem::verify
