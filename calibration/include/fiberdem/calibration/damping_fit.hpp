#pragma once
// Fit of the contact damping coefficient beta_c (Eq. 27) to restitution data
// of end-to-end element impacts. The forward model is the contact ODE the
// simulator integrates (restitution.hpp); Ceres differentiates it
// numerically (central differences or Ridders' extrapolation) with respect to
// ln(beta_c); the standard error is mapped back by d beta = beta d(ln beta).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fiberdem/calibration/restitution.hpp"

namespace fiberdem::calibration {

struct RestitutionData {
  std::string source;
  std::vector<double> impact_speed_m_s;
  std::vector<double> restitution;
  std::vector<double> restitution_std;  // empty: unweighted
  std::vector<int> lines;
  std::size_t size() const { return impact_speed_m_s.size(); }
  bool weighted() const { return !restitution_std.empty(); }
};

// Checks speeds > 0, restitution in [0, 1], sigmas > 0, at least min_points;
// returns "file:line: message" or empty.
std::string validate_restitution(const RestitutionData& d, std::size_t min_points);

struct RestitutionResult {
  RestitutionData data;
  std::string error;
  bool ok() const { return error.empty(); }
};
// CSV columns impact_speed_m_s, restitution, optional restitution_std.
RestitutionResult load_restitution_data(const std::string& path, std::size_t min_points);

enum class DiffMethod { central, ridders };

struct DampingFitOptions {
  ImpactModel model;
  DiffMethod method = DiffMethod::central;
  std::optional<double> beta_initial;  // unset: from the linear-dashpot formula
  double beta_max = 1.4;               // upper bound (beta_c / sqrt(2) < 1)
  int max_iterations = 100;
  std::string validate() const;
};

struct DampingFitResult {
  bool success = false;
  bool bad_input = false;  // failure caused by the data/options (exit code 2)
  std::string message;
  double beta_c = 0.0;
  double beta_std = 0.0;
  std::array<double, 2> beta_ci95{};
  double rms_residual = 0.0;    // restitution residual RMS [-]
  double residual_sigma = 0.0;  // s = sqrt(2 cost / (N - p)) (unweighted)
  double reduced_chi2 = 0.0;
  bool weighted = false;
  int n_points = 0;
  double t_quantile = 0.0;
  int iterations = 0;
  std::int64_t forward_simulations = 0;  // impact simulations, solve + covariance
  double solve_time_s = 0.0;             // solve + covariance
  std::string ceres_brief;
  std::vector<double> fitted;    // model restitution per point
  std::vector<double> residual;  // data - model
};

DampingFitResult fit_beta_c(const RestitutionData& data, const DampingFitOptions& options);

}  // namespace fiberdem::calibration
