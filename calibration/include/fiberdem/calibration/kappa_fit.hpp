#pragma once
// Least-squares fit of the normal-law scaling constant kappa (Eqs. 18-22) to
// force-overlap curves, optionally together with the contact modulus E_c.
//
// Identifiability: kappa and E_c enter Eqs. 18-22 only as the product
// kappa * E_c, so curves of those laws alone cannot separate them; fitting
// E_c needs at least one curve of a law without kappa (Eq. 16,
// hemisphere-hemisphere). fit_kappa refuses otherwise.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fiberdem/calibration/force_curve.hpp"

namespace fiberdem::calibration {

enum class LossKind { none, huber, cauchy };
std::optional<LossKind> loss_from_string(std::string_view s);
std::string_view to_string(LossKind k);

struct KappaFitOptions {
  ContactMaterial material;
  LossKind loss = LossKind::none;
  // Robust-loss scale in residual units (N unweighted, sigmas weighted).
  // Unset: tuning constant (Huber 1.345, Cauchy 2.385) times a MAD estimate
  // of the residual spread, re-estimated once after the first robust pass.
  std::optional<double> loss_scale;
  bool fit_modulus = false;
  double kappa_initial = 1.0;
  int max_iterations = 200;
  std::string validate() const;  // empty when valid
};

struct KappaFitResult {
  bool success = false;
  bool bad_input = false;  // failure caused by the data/options (exit code 2), not the solver
  std::string message;     // why it failed
  double kappa = 0.0;
  double kappa_std = 0.0;
  std::array<double, 2> kappa_ci95{};  // Student t, N - p degrees of freedom
  double youngs = 0.0;                 // E_c (fitted or given)
  double youngs_std = 0.0;             // 0 when not fitted
  std::optional<double> correlation;   // corr(kappa, E_c) when E_c is fitted
  double rms_residual_n = 0.0;         // unweighted force residual RMS [N]
  double residual_sigma = 0.0;         // s = sqrt(2 cost / (N - p)) (MAD-based if robust)
  double reduced_chi2 = 0.0;           // weighted fits: sum (r/sigma)^2 / (N - p)
  bool weighted = false;               // residuals weighted by 1/force_std_N
  bool covariance_scaled = false;      // covariance multiplied by s^2
  double loss_scale = 0.0;             // robust scale used (0 without loss)
  int n_points = 0;
  int n_parameters = 0;
  double t_quantile = 0.0;  // t_{0.975, N - p}
  int iterations = 0;       // Ceres iterations, all passes
  double solve_time_s = 0.0;
  std::string ceres_brief;         // Solver::Summary::BriefReport() of the last pass
  std::vector<double> fitted_n;    // model force per point, curves concatenated
  std::vector<double> residual_n;  // data - model [N]
  std::vector<int> curve_index;    // which curve each point belongs to
};

KappaFitResult fit_kappa(const std::vector<ForceCurve>& curves, const KappaFitOptions& options);

}  // namespace fiberdem::calibration
