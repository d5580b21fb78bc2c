#include "engine/travel_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace fiberdem {

void TravelBounds::update(const StepInput& in, const ElementTable& el, bool elements) {
  const auto& nd = in.nodes;
  const int threads = in.threads;
  if (x_prev_.size() != nd.x.size() || elem_travel_.size() != el.size()) {
    x_prev_ = nd.x;  // first call: every slot is new (margin < 0), none is skipped
    node_d2_.assign(nd.x.size(), 0.0);
    elem_travel_.assign(el.size(), 0.0);
    step_bound_ = 0.0;
    pending_ = 0.0;
    return;
  }
  const auto nn = static_cast<std::int64_t>(nd.x.size());
  const auto ne = static_cast<std::int64_t>(el.size());
  const bool par = nn > 4096 && threads > 1;
  const double pending = elements ? pending_ : 0.0;
  double d2max = 0.0;
#pragma omp parallel num_threads(threads) if (par)
  {
    // (node_d2_ is for the element pass only: a deferred step does not
    // write it.)
    if (elements) {
#pragma omp for schedule(static) reduction(max : d2max)
      for (std::int64_t ii = 0; ii < nn; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        const double d2 = (nd.x[i] - x_prev_[i]).squaredNorm();
        node_d2_[i] = d2;
        d2max = std::max(d2max, d2);
        x_prev_[i] = nd.x[i];
      }
    } else {
#pragma omp for schedule(static) reduction(max : d2max)
      for (std::int64_t ii = 0; ii < nn; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        d2max = std::max(d2max, (nd.x[i] - x_prev_[i]).squaredNorm());
        x_prev_[i] = nd.x[i];
      }
    }
    if (elements) {
#pragma omp for schedule(static)
      for (std::int64_t ei = 0; ei < ne; ++ei) {
        const auto e = static_cast<std::size_t>(ei);
        double& tr = elem_travel_[e];
        // Deferred steps: each node moved by at most their scene-wide bound
        // (its own allowance included; one more for this addition).
        if (pending > 0.0) tr += pending + 1e-15 * (1.0 + tr);
        // Every point of an element moves by at most the larger of its
        // nodes' displacements (a convex combination of them). Round-off
        // allowance: relative to the step and to the sum itself (several
        // ulps of it), so the sum never falls below the true travel.
        const double d = std::sqrt(std::max(node_d2_[el.elems[e].n0], node_d2_[el.elems[e].n1]));
        tr += d * (1.0 + 1e-12) + 1e-15 * (1.0 + tr);
      }
    }
  }
  // The same allowance as an element's, with the scene-wide sum.
  step_bound_ = std::sqrt(d2max) * (1.0 + 1e-12) + 1e-15 * (1.0 + scene_travel_);
  scene_travel_ += step_bound_;
  if (elements) {
    pending_ = 0.0;
  } else {
    pending_ += step_bound_;
    ++deferred_;
  }
}

void TravelBounds::flush(const ElementTable& el, int threads) {
  if (!(pending_ > 0.0) || elem_travel_.size() != el.size()) return;
  const double pending = pending_;
  pending_ = 0.0;
  const auto ne = static_cast<std::int64_t>(el.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (ne > 4096 && threads > 1)
  for (std::int64_t ei = 0; ei < ne; ++ei) {
    double& tr = elem_travel_[static_cast<std::size_t>(ei)];
    tr += pending + 1e-15 * (1.0 + tr);
  }
}

}  // namespace fiberdem
