#include "engine/travel_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace fiberdem {

void TravelBounds::update(const StepInput& in, const ElementTable& el) {
  const auto& nd = in.nodes;
  const int threads = in.threads;
  if (x_prev_.size() != nd.x.size()) {
    x_prev_ = nd.x;  // first call: every slot is new (margin < 0), none is skipped
    node_d2_.assign(nd.x.size(), 0.0);
    elem_travel_.assign(el.size(), 0.0);
    return;
  }
  const auto nn = static_cast<std::int64_t>(nd.x.size());
  const bool par = nn > 4096 && threads > 1;
#pragma omp parallel num_threads(threads) if (par)
  {
#pragma omp for schedule(static)
    for (std::int64_t ii = 0; ii < nn; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      node_d2_[i] = (nd.x[i] - x_prev_[i]).squaredNorm();
      x_prev_[i] = nd.x[i];
    }
    // Every point of an element moves by at most the larger of its
    // nodes' displacements (a convex combination of them). Round-off
    // allowance: relative to the step and to the sum itself (several
    // ulps of it), so the sum never falls below the true travel.
    const auto ne = static_cast<std::int64_t>(el.size());
#pragma omp for schedule(static)
    for (std::int64_t ei = 0; ei < ne; ++ei) {
      const auto e = static_cast<std::size_t>(ei);
      const double d = std::sqrt(std::max(node_d2_[el.elems[e].n0], node_d2_[el.elems[e].n1]));
      double& tr = elem_travel_[e];
      tr += d * (1.0 + 1e-12) + 1e-15 * (1.0 + tr);
    }
  }
}

}  // namespace fiberdem
