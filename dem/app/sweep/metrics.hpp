#pragma once
// The metrics of one case's time series (docs/sweep.md, "The table").
#include <limits>
#include <vector>

#include "sweep.hpp"
#include "sweep/spec.hpp"

namespace fiberdem::app::sweep {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Metrics {
  double phi_start = kNaN, phi_max = kNaN, fp_max = kNaN;
  std::vector<double> fp_at, srr_at;
  double ratio_mean = kNaN, static_mean = kNaN;
};

// First loading: the rows up to the lowest piston position before the piston
// first moves up (more than 1 um above its lowest position so far).
Metrics compute_metrics(const Spec& s, const TimeSeries& ts);

}  // namespace fiberdem::app::sweep
