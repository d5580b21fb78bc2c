// The metrics of a case's time series, and the time-series reader.
#include "sweep/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace fiberdem::app {

TimeSeries read_timeseries(const std::string& file) {
  TimeSeries s;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return s;
  std::istringstream h(line);
  for (std::string c; std::getline(h, c, ',');) s.cols.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::istringstream is(line);
    for (std::string c; std::getline(is, c, ',');) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      r.push_back(end != c.c_str() ? v : std::numeric_limits<double>::quiet_NaN());
    }
    if (r.size() == s.cols.size()) s.rows.push_back(std::move(r));
  }
  return s;
}

int TimeSeries::col(const std::string& c) const {
  auto it = std::find(cols.begin(), cols.end(), c);
  return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
}

namespace sweep {

Metrics compute_metrics(const Spec& s, const TimeSeries& ts) {
  Metrics m;
  m.fp_at.assign(s.phis.size(), kNaN);
  m.srr_at.assign(s.phis.size(), kNaN);
  const int ip = ts.col(s.piston + "_position_m"), iF = ts.col(s.piston + "_force_N"),
            iphi = ts.col("solid_fraction"), isrr = ts.col("wall_sigma_rr_Pa"),
            irat = ts.col("wall_stress_ratio"), ist = ts.col("ff_static_fraction");
  if (ts.rows.empty()) return m;
  if (iF >= 0)
    for (const auto& r : ts.rows)
      if (std::isfinite(r[static_cast<std::size_t>(iF)]))
        m.fp_max = std::isfinite(m.fp_max) ? std::max(m.fp_max, r[static_cast<std::size_t>(iF)])
                                           : r[static_cast<std::size_t>(iF)];
  if (ip < 0 || iphi < 0) return m;
  const auto at = [](const std::vector<double>& r, int c) {
    return r[static_cast<std::size_t>(c)];
  };
  std::size_t end = 0;
  double pmin = at(ts.rows[0], ip);
  for (std::size_t i = 0; i < ts.rows.size(); ++i) {
    const double p = at(ts.rows[i], ip);
    if (p <= pmin) {
      pmin = p;
      end = i;
    } else if (p > pmin + 1e-6) {
      break;
    }
  }
  m.phi_start = at(ts.rows[0], iphi);
  for (std::size_t i = 0; i <= end; ++i) {
    const double phi = at(ts.rows[i], iphi);
    if (std::isfinite(phi)) m.phi_max = std::isfinite(m.phi_max) ? std::max(m.phi_max, phi) : phi;
  }
  // Mean of column c over the first-loading rows with phi in [lo, hi].
  const auto mean_over = [&](int c, double lo, double hi) {
    if (c < 0) return kNaN;
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i <= end; ++i) {
      const double phi = at(ts.rows[i], iphi), v = at(ts.rows[i], c);
      if (phi >= lo && phi <= hi && std::isfinite(v)) {
        sum += v;
        ++n;
      }
    }
    return n ? sum / n : kNaN;
  };
  for (std::size_t k = 0; k < s.phis.size(); ++k) {
    const double target = s.phis[k];
    if (s.band > 0.0) {
      // Reached on the first loading at all?
      if (!(m.phi_max >= target)) continue;
      m.fp_at[k] = mean_over(iF, target - s.band, target + s.band);
      m.srr_at[k] = mean_over(isrr, target - s.band, target + s.band);
      continue;
    }
    // Linear interpolation at the first crossing.
    for (std::size_t i = 0; i < end; ++i) {
      const double a = at(ts.rows[i], iphi), b = at(ts.rows[i + 1], iphi);
      if (a < target && target <= b) {
        const double w = (target - a) / (b - a);
        if (iF >= 0) m.fp_at[k] = (1 - w) * at(ts.rows[i], iF) + w * at(ts.rows[i + 1], iF);
        if (isrr >= 0) m.srr_at[k] = (1 - w) * at(ts.rows[i], isrr) + w * at(ts.rows[i + 1], isrr);
        break;
      }
    }
  }
  m.ratio_mean = mean_over(irat, s.window_lo, s.window_hi);
  m.static_mean = mean_over(ist, s.window_lo, s.window_hi);
  return m;
}

}  // namespace sweep
}  // namespace fiberdem::app
