#include "fiberdem/calibration/kappa_fit.hpp"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "ceres_setup.hpp"
#include "fiberdem/calibration/statistics.hpp"

namespace fiberdem::calibration {
namespace {

// Huber / Cauchy tuning constants for 95 % efficiency under normal errors.
constexpr double huber_tuning = 1.345;
constexpr double cauchy_tuning = 2.3849;

// One data point: r = w (F_model(kappa, q) - F_data), w = 1 / sigma or 1.
struct ForceResidual {
  const ForceCurve* curve;
  const ContactMaterial* material;
  std::size_t index;
  double weight;

  template <class T>
  bool operator()(const T* kappa, const T* modulus_factor, T* residual) const {
    const T f =
        model_force(*curve, *material, kappa[0], modulus_factor[0], curve->overlap_m[index]);
    residual[0] = T(weight) * (f - T(curve->force_n[index]));
    return true;
  }
};

ceres::LossFunction* make_loss(LossKind kind, double scale) {
  switch (kind) {
    case LossKind::huber:
      return new ceres::HuberLoss(scale);
    case LossKind::cauchy:
      return new ceres::CauchyLoss(scale);
    case LossKind::none:
      break;
  }
  return nullptr;
}

struct Pass {
  ceres::Solver::Summary summary;
  double solve_time_s = 0.0;
};

// Builds and solves one least-squares problem from params (updated in place).
// With compute_covariance, also fills cov (2x2, row-major) from (J^T J)^-1.
bool solve_pass(const std::vector<ForceCurve>& curves, const KappaFitOptions& o, LossKind loss,
                double loss_scale, double* kappa, double* q, Pass& pass, std::array<double, 4>* cov,
                std::string& error) {
  ceres::Problem problem;
  // One shared loss object: the problem owns it once (Ceres counts shared pointers).
  ceres::LossFunction* loss_fn = make_loss(loss, loss_scale);
  for (const auto& c : curves) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double w = c.weighted() ? 1.0 / c.force_std_n[i] : 1.0;
      auto* cost = new ceres::AutoDiffCostFunction<ForceResidual, 1, 1, 1>(
          new ForceResidual{&c, &o.material, i, w});
      problem.AddResidualBlock(cost, loss_fn, kappa, q);
    }
  }
  problem.SetParameterLowerBound(kappa, 0, 0.0);
  problem.SetParameterLowerBound(q, 0, 1e-12);
  if (!o.fit_modulus) problem.SetParameterBlockConstant(q);

  ceres::Solver::Options so = dense_solver_options(o.max_iterations, 1e-15, 1e-14);
  so.gradient_tolerance = 1e-16;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(so, &problem, &pass.summary);
  pass.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!pass.summary.IsSolutionUsable()) {
    error = "Ceres did not converge: " + pass.summary.message;
    return false;
  }
  if (cov == nullptr) return true;

  ceres::Covariance::Options co = dense_covariance_options();
  co.null_space_rank = 0;
  co.min_reciprocal_condition_number = 1e-12;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{kappa, kappa}};
  if (o.fit_modulus) blocks.insert(blocks.end(), {{kappa, q}, {q, q}});
  if (!covariance.Compute(blocks, &problem)) {
    error =
        "the covariance matrix is rank deficient: the parameters are not identifiable "
        "from these data (kappa and E_c enter Eqs. 18-22 only as a product)";
    return false;
  }
  cov->fill(0.0);
  covariance.GetCovarianceBlock(kappa, kappa, &(*cov)[0]);
  if (o.fit_modulus) {
    covariance.GetCovarianceBlock(kappa, q, &(*cov)[1]);
    (*cov)[2] = (*cov)[1];
    covariance.GetCovarianceBlock(q, q, &(*cov)[3]);
  }
  return true;
}

}  // namespace

std::optional<LossKind> loss_from_string(std::string_view s) {
  if (s == "none") return LossKind::none;
  if (s == "huber") return LossKind::huber;
  if (s == "cauchy") return LossKind::cauchy;
  return std::nullopt;
}

std::string_view to_string(LossKind k) {
  switch (k) {
    case LossKind::huber:
      return "huber";
    case LossKind::cauchy:
      return "cauchy";
    case LossKind::none:
      break;
  }
  return "none";
}

std::string KappaFitOptions::validate() const {
  if (auto m = material.validate(); !m.empty()) return m;
  if (loss_scale && !(*loss_scale > 0.0)) return "loss_scale: must be > 0";
  if (!(kappa_initial > 0.0)) return "kappa_initial: must be > 0";
  if (max_iterations < 1) return "max_iterations: must be >= 1";
  return {};
}

KappaFitResult fit_kappa(const std::vector<ForceCurve>& curves, const KappaFitOptions& o) {
  KappaFitResult res;
  res.bad_input = true;  // until the checks of the input have passed
  if (auto m = o.validate(); !m.empty()) {
    res.message = m;
    return res;
  }
  const int p = o.fit_modulus ? 2 : 1;
  res.n_parameters = p;
  bool any_kappa_law = false;
  bool any_kappa_free_law = false;
  std::size_t n = 0;
  for (const auto& c : curves) {
    (c.law == CurveLaw::hemisphere_hemisphere ? any_kappa_free_law : any_kappa_law) = true;
    if (c.weighted() != curves.front().weighted()) {
      res.message = c.source + ": either every curve has force_std_N or none has";
      return res;
    }
    if (auto m = validate_curve(c, 1); !m.empty()) {
      res.message = m;
      return res;
    }
    n += c.size();
  }
  if (!any_kappa_law) {
    res.message = "no curve of a law that contains kappa (Eqs. 18-22): kappa is not identifiable";
    return res;
  }
  if (o.fit_modulus && !any_kappa_free_law) {
    res.message =
        "cannot fit E_c together with kappa: kappa and E_c enter Eqs. 18-22 only as the product "
        "kappa * E_c, so curves of these laws (any angle) determine only that product. Add a "
        "curve of a law without kappa (hemisphere-hemisphere, Eq. 16) or fix E_c";
    return res;
  }
  if (n <= static_cast<std::size_t>(p)) {
    res.message = std::to_string(n) + " data points for " + std::to_string(p) +
                  " parameter(s): need more points than parameters";
    return res;
  }
  res.n_points = static_cast<int>(n);
  res.weighted = curves.front().weighted();
  res.bad_input = false;
  const double dof = static_cast<double>(n) - p;

  double kappa = o.kappa_initial;
  double q = 1.0;
  std::array<double, 4> cov{};
  Pass pass;
  // Residuals (weighted, in the units the loss sees) at the current parameters.
  const auto scaled_residuals = [&]() {
    std::vector<double> r;
    r.reserve(n);
    for (const auto& c : curves) {
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double w = c.weighted() ? 1.0 / c.force_std_n[i] : 1.0;
        r.push_back(w * (model_force(c, o.material, kappa, q, c.overlap_m[i]) - c.force_n[i]));
      }
    }
    return r;
  };

  // Pass 1: plain least squares (also the start of a robust fit).
  const bool robust = o.loss != LossKind::none;
  std::string error;
  if (!solve_pass(curves, o, LossKind::none, 0.0, &kappa, &q, pass, robust ? nullptr : &cov,
                  error)) {
    res.message = error;
    return res;
  }
  res.iterations += static_cast<int>(pass.summary.iterations.size());
  res.solve_time_s += pass.solve_time_s;
  double sigma_hat = 0.0;
  if (robust) {
    // Passes 2-3: robust loss; the automatic scale is re-estimated once from
    // the residuals of the first robust pass (less biased by the outliers).
    const double tuning = o.loss == LossKind::huber ? huber_tuning : cauchy_tuning;
    const int passes = o.loss_scale ? 1 : 2;
    for (int k = 0; k < passes; ++k) {
      sigma_hat = robust_sigma(scaled_residuals());
      res.loss_scale = o.loss_scale.value_or(tuning * sigma_hat);
      if (!(res.loss_scale > 0.0)) res.loss_scale = 1e-300;  // exact data: any scale works
      if (!solve_pass(curves, o, o.loss, res.loss_scale, &kappa, &q, pass,
                      k + 1 == passes ? &cov : nullptr, error)) {
        res.message = error;
        return res;
      }
      res.iterations += static_cast<int>(pass.summary.iterations.size());
      res.solve_time_s += pass.solve_time_s;
    }
    sigma_hat = robust_sigma(scaled_residuals());
  }

  res.kappa = kappa;
  res.youngs = q * o.material.youngs;
  res.ceres_brief = pass.summary.BriefReport();
  double sum_sq_force = 0.0;
  double sum_sq_scaled = 0.0;
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const auto& c = curves[ci];
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double f = model_force(c, o.material, kappa, q, c.overlap_m[i]);
      const double r = c.force_n[i] - f;
      const double w = c.weighted() ? 1.0 / c.force_std_n[i] : 1.0;
      res.fitted_n.push_back(f);
      res.residual_n.push_back(r);
      res.curve_index.push_back(static_cast<int>(ci));
      sum_sq_force += r * r;
      sum_sq_scaled += w * w * r * r;
    }
  }
  res.rms_residual_n = std::sqrt(sum_sq_force / static_cast<double>(n));
  res.reduced_chi2 = sum_sq_scaled / dof;
  // Ceres' covariance is (J^T J)^-1 for unit-variance residuals. Weighted
  // residuals already are (force_std_N is taken as the absolute sigma);
  // unweighted ones are scaled by s^2 = 2 cost / (N - p) = sum r^2 / (N - p),
  // or by the robust MAD sigma^2 when a robust loss discounts outliers.
  res.residual_sigma = robust ? sigma_hat : std::sqrt(sum_sq_scaled / dof);
  const double scale = res.weighted ? 1.0 : res.residual_sigma * res.residual_sigma;
  res.covariance_scaled = !res.weighted;
  res.kappa_std = std::sqrt(cov[0] * scale);
  res.t_quantile = student_t_quantile(0.975, dof);
  res.kappa_ci95 = {kappa - res.t_quantile * res.kappa_std, kappa + res.t_quantile * res.kappa_std};
  if (o.fit_modulus) {
    res.youngs_std = std::sqrt(cov[3] * scale) * o.material.youngs;
    const double denom = std::sqrt(cov[0] * cov[3]);
    res.correlation = denom > 0.0 ? cov[1] / denom : 0.0;
  }
  res.success = true;
  return res;
}

}  // namespace fiberdem::calibration
