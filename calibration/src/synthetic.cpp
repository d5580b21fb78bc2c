#include "fiberdem/calibration/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "fiberdem/calibration/statistics.hpp"

namespace fiberdem::calibration {

std::string KappaSynthOptions::validate() const {
  if (auto m = material.validate(); !m.empty()) return m;
  if (!(kappa > 0.0)) return "kappa: must be > 0";
  if (!(modulus_factor > 0.0)) return "modulus_factor: must be > 0";
  if (!(max_overlap > 0.0)) return "max_overlap: must be > 0";
  if (points < 1) return "points: must be >= 1";
  if (!(noise >= 0.0) || !(noise_floor >= 0.0)) return "noise: must be >= 0";
  if (!(outlier_fraction >= 0.0 && outlier_fraction <= 1.0)) return "outliers: must be in [0, 1]";
  return {};
}

ForceCurve synth_force_curve(const KappaSynthOptions& o) {
  ForceCurve c;
  c.source = "synthetic";
  c.law = o.law;
  c.angle_rad = o.angle_rad;
  c.contact_length = o.contact_length;
  NormalGenerator rng(o.seed);
  const bool has_noise = o.noise > 0.0 || o.noise_floor > 0.0;
  for (int i = 1; i <= o.points; ++i) {
    const double delta = o.max_overlap * i / o.points;
    const double f = model_force(c, o.material, o.kappa, o.modulus_factor, delta);
    const double sigma = std::hypot(o.noise * f, o.noise_floor);
    double value = f + sigma * rng();
    // Always draw, so the noise is the same with and without outliers.
    const bool outlier = rng.uniform() < o.outlier_fraction;
    if (outlier) value *= o.outlier_factor;
    c.overlap_m.push_back(delta);
    c.force_n.push_back(value);
    if (o.write_std && has_noise) c.force_std_n.push_back(sigma);
    c.lines.push_back(i);
  }
  return c;
}

std::string DampingSynthOptions::validate() const {
  if (auto m = model.validate(); !m.empty()) return m;
  if (!(beta_c >= 0.0)) return "beta_c: must be >= 0";
  if (!(speed_min > 0.0 && speed_max >= speed_min)) return "speeds: need 0 < min <= max";
  if (points < 1) return "points: must be >= 1";
  if (!(noise >= 0.0)) return "noise: must be >= 0";
  return {};
}

SynthRestitution synth_restitution(const DampingSynthOptions& o) {
  SynthRestitution out;
  auto& d = out.data;
  d.source = "synthetic";
  NormalGenerator rng(o.seed);
  for (int i = 0; i < o.points; ++i) {
    const double v = o.points == 1 ? o.speed_min
                                   : o.speed_min + (o.speed_max - o.speed_min) * i / (o.points - 1);
    const auto sim = simulate_impact(o.model, o.beta_c, v);
    if (!sim.ok) {
      out.error = "forward simulation failed at " + std::to_string(v) + " m/s: " + sim.message;
      return out;
    }
    d.impact_speed_m_s.push_back(v);
    d.restitution.push_back(std::clamp(sim.restitution + o.noise * rng(), 0.0, 1.0));
    if (o.write_std && o.noise > 0.0) d.restitution_std.push_back(o.noise);
    d.lines.push_back(i + 1);
  }
  return out;
}

std::string RingDownSynthOptions::validate() const {
  if (auto m = model.validate(); !m.empty()) return m;
  if (!(beta_b > 0.0)) return "beta_b: must be > 0";
  if (!(periods > 0.0)) return "periods: must be > 0";
  if (points < 3) return "points: must be >= 3";
  if (!(noise >= 0.0)) return "noise: must be >= 0";
  return {};
}

SynthRingDown synth_ring_down(const RingDownSynthOptions& o) {
  SynthRingDown out;
  auto& d = out.data;
  d.source = "synthetic";
  const double t_end = o.periods * 2.0 * pi / o.model.first_mode_omega();
  for (int i = 1; i <= o.points; ++i) {
    d.time_s.push_back(t_end * i / o.points);
    d.lines.push_back(i);
  }
  const auto run = simulate_cantilever_decay(o.model, o.beta_b, o.tip_speed, d.time_s);
  if (!run.ok) {
    out.error = run.message;
    return out;
  }
  NormalGenerator rng(o.seed);
  for (double y : run.tip_displacement_m) d.tip_displacement_m.push_back(y + o.noise * rng());
  return out;
}

namespace {
bool write_columns(const std::string& path, const std::vector<std::string>& comments,
                   const std::string& header, const std::vector<const std::vector<double>*>& cols,
                   std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot open for writing";
    return false;
  }
  for (const auto& c : comments) out << "# " << c << '\n';
  out << header << '\n';
  const std::size_t n = cols.front()->size();
  char buf[64];
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) {
      std::snprintf(buf, sizeof buf, "%.17g", (*cols[j])[i]);
      out << (j ? "," : "") << buf;
    }
    out << '\n';
  }
  if (!out) {
    error = path + ": write failed";
    return false;
  }
  return true;
}
}  // namespace

bool write_force_curve_csv(const std::string& path, const ForceCurve& c,
                           const std::vector<std::string>& comments, std::string& error) {
  if (c.weighted()) {
    return write_columns(path, comments, "overlap_m,force_N,force_std_N",
                         {&c.overlap_m, &c.force_n, &c.force_std_n}, error);
  }
  return write_columns(path, comments, "overlap_m,force_N", {&c.overlap_m, &c.force_n}, error);
}

bool write_restitution_csv(const std::string& path, const RestitutionData& d,
                           const std::vector<std::string>& comments, std::string& error) {
  if (d.weighted()) {
    return write_columns(path, comments, "impact_speed_m_s,restitution,restitution_std",
                         {&d.impact_speed_m_s, &d.restitution, &d.restitution_std}, error);
  }
  return write_columns(path, comments, "impact_speed_m_s,restitution",
                       {&d.impact_speed_m_s, &d.restitution}, error);
}

bool write_decay_csv(const std::string& path, const DecayData& d,
                     const std::vector<std::string>& comments, std::string& error) {
  return write_columns(path, comments, "time_s,tip_displacement_m",
                       {&d.time_s, &d.tip_displacement_m}, error);
}

}  // namespace fiberdem::calibration
