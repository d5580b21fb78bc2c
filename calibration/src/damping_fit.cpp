#include "fiberdem/calibration/damping_fit.hpp"

// g++ 12 -O3 reports a false "maybe-uninitialized" inside Ceres' Ridders
// differentiation (FixedArray residual buffer, inlined Eigen assignment).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <ceres/ceres.h>

#include <chrono>
#include <cmath>

#include "ceres_setup.hpp"
#include "fiberdem/calibration/statistics.hpp"
#include "fiberdem/calibration/table.hpp"

namespace fiberdem::calibration {
namespace {

constexpr double min_beta =
    1e-8;  // lower bound of the search (beta_c = 0 is not representable in ln)

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// One impact: r = w (e_model(beta_c, v_i) - e_i), parameter x = ln(beta_c).
// The log keeps beta_c > 0 for every trial step: Ceres' Ridders method starts
// with an absolute step of at least 0.01 * 2^5 (NumericDiffOptions defaults),
// larger than beta_c itself. A forward simulation that fails returns false,
// and Ceres backs off the step.
struct ImpactResidual {
  const ImpactModel* model;
  double speed;
  double restitution;
  double weight;
  std::int64_t* counter;  // forward simulations, owned by fit_beta_c

  bool operator()(const double* beta, double* residual) const {
    ++*counter;
    const auto r = simulate_impact(*model, std::exp(beta[0]), speed);
    if (!r.ok) return false;
    residual[0] = weight * (r.restitution - restitution);
    return true;
  }
};

template <ceres::NumericDiffMethodType Method>
ceres::CostFunction* make_cost(ImpactResidual* functor) {
  return new ceres::NumericDiffCostFunction<ImpactResidual, Method, 1, 1>(functor);
}

}  // namespace

std::string validate_restitution(const RestitutionData& d, std::size_t min_points) {
  const auto where = [&](std::size_t i) {
    return d.source + ":" + (i < d.lines.size() ? std::to_string(d.lines[i]) : std::string("?"));
  };
  if (d.restitution.size() != d.size() || (d.weighted() && d.restitution_std.size() != d.size())) {
    return d.source + ": column lengths differ";
  }
  if (d.size() < min_points) {
    return (d.lines.empty() ? d.source : where(d.size() - 1)) + ": only " +
           std::to_string(d.size()) + " data points; need at least " + std::to_string(min_points) +
           " (more points than parameters)";
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!(d.impact_speed_m_s[i] > 0.0)) {
      return where(i) + ": impact_speed_m_s = " + num(d.impact_speed_m_s[i]) + ": must be > 0";
    }
    if (!(d.restitution[i] >= 0.0 && d.restitution[i] <= 1.0)) {
      return where(i) + ": restitution = " + num(d.restitution[i]) + ": must be in [0, 1]";
    }
    if (d.weighted() && !(d.restitution_std[i] > 0.0)) {
      return where(i) + ": restitution_std = " + num(d.restitution_std[i]) + ": must be > 0";
    }
  }
  return {};
}

RestitutionResult load_restitution_data(const std::string& path, std::size_t min_points) {
  RestitutionResult res;
  const auto t = read_table(path, {"impact_speed_m_s", "restitution"});
  if (!t.ok()) {
    res.error = t.error;
    return res;
  }
  auto& d = res.data;
  d.source = path;
  d.impact_speed_m_s = t.table.column("impact_speed_m_s");
  d.restitution = t.table.column("restitution");
  if (t.table.column_index("restitution_std"))
    d.restitution_std = t.table.column("restitution_std");
  d.lines = t.table.row_lines;
  res.error = validate_restitution(d, min_points);
  return res;
}

std::string DampingFitOptions::validate() const {
  if (auto m = model.validate(); !m.empty()) return m;
  if (beta_initial && !(*beta_initial >= 0.0 && *beta_initial < beta_max)) {
    return "beta_initial: must be in [0, beta_max)";
  }
  if (!(beta_max > 0.0)) return "beta_max: must be > 0";
  if (max_iterations < 1) return "max_iterations: must be >= 1";
  return {};
}

DampingFitResult fit_beta_c(const RestitutionData& data, const DampingFitOptions& o) {
  DampingFitResult res;
  if (auto m = o.validate(); !m.empty()) {
    res.bad_input = true;
    res.message = m;
    return res;
  }
  if (auto m = validate_restitution(data, 2); !m.empty()) {
    res.bad_input = true;
    res.message = m;
    return res;
  }
  const std::size_t n = data.size();
  res.n_points = static_cast<int>(n);
  res.weighted = data.weighted();
  const double dof = static_cast<double>(n) - 1.0;

  double beta = 0.0;
  if (o.beta_initial) {
    beta = *o.beta_initial;
  } else {
    double mean_e = 0.0;
    for (double e : data.restitution) mean_e += e / static_cast<double>(n);
    beta = std::min(beta_from_linear_restitution(mean_e), 0.5 * o.beta_max);
  }
  beta = std::max(beta, 1e-3);  // keep the start off the lower bound
  double log_beta = std::log(beta);

  const auto t0 = std::chrono::steady_clock::now();
  ceres::Problem problem;
  for (std::size_t i = 0; i < n; ++i) {
    auto* f = new ImpactResidual{&o.model, data.impact_speed_m_s[i], data.restitution[i],
                                 data.weighted() ? 1.0 / data.restitution_std[i] : 1.0,
                                 &res.forward_simulations};
    problem.AddResidualBlock(o.method == DiffMethod::ridders ? make_cost<ceres::RIDDERS>(f)
                                                             : make_cost<ceres::CENTRAL>(f),
                             nullptr, &log_beta);
  }
  problem.SetParameterLowerBound(&log_beta, 0, std::log(min_beta));
  problem.SetParameterUpperBound(&log_beta, 0, std::log(o.beta_max));

  ceres::Solver::Summary summary;
  if (!solve_fit(dense_solver_options(o.max_iterations, 1e-12, 1e-10), problem, summary, res))
    return res;

  ceres::Covariance covariance(dense_covariance_options());
  const std::vector<std::pair<const double*, const double*>> blocks = {{&log_beta, &log_beta}};
  if (!covariance.Compute(blocks, &problem)) {
    res.message = "covariance failed: restitution does not depend on beta_c here";
    return res;
  }
  double var_log = 0.0;
  covariance.GetCovarianceBlock(&log_beta, &log_beta, &var_log);
  beta = std::exp(log_beta);
  const double var = var_log * beta * beta;  // d beta = beta d(ln beta)
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  res.beta_c = beta;
  double ss = 0.0;
  double ss_w = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ++res.forward_simulations;
    const auto sim = simulate_impact(o.model, beta, data.impact_speed_m_s[i]);
    if (!sim.ok) {
      res.message = data.source + ":" + std::to_string(data.lines.at(i)) +
                    ": forward simulation failed at the fitted beta_c: " + sim.message;
      return res;
    }
    const double r = data.restitution[i] - sim.restitution;
    const double w = data.weighted() ? 1.0 / data.restitution_std[i] : 1.0;
    res.fitted.push_back(sim.restitution);
    res.residual.push_back(r);
    ss += r * r;
    ss_w += w * w * r * r;
  }
  res.rms_residual = std::sqrt(ss / static_cast<double>(n));
  res.reduced_chi2 = ss_w / dof;
  res.residual_sigma = std::sqrt(ss_w / dof);
  // (J^T J)^-1 assumes unit-variance residuals: scale by s^2 unless weighted.
  const double scale = data.weighted() ? 1.0 : res.residual_sigma * res.residual_sigma;
  res.beta_std = std::sqrt(var * scale);
  res.t_quantile = student_t_quantile(0.975, dof);
  res.beta_ci95 = {beta - res.t_quantile * res.beta_std, beta + res.t_quantile * res.beta_std};
  res.success = true;
  return res;
}

}  // namespace fiberdem::calibration
