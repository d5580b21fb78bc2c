#include "fiberdem/calibration/cantilever_decay.hpp"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>

#include "ceres_setup.hpp"
#include "fiberdem/calibration/statistics.hpp"
#include "fiberdem/calibration/table.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem::calibration {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double mode1_beta = 1.87510407;    // first root of cos b cosh b = -1
constexpr double mode1_sigma = 0.734095514;  // (cosh b + cos b) / (sinh b + sin b)

// First cantilever mode phi(s) on s in [0, 1] and dphi/ds.
double mode1(double s) {
  const double b = mode1_beta * s;
  return std::cosh(b) - std::cos(b) - mode1_sigma * (std::sinh(b) - std::sin(b));
}
double mode1_slope(double s) {
  const double b = mode1_beta * s;
  return mode1_beta * (std::sinh(b) + std::sin(b) - mode1_sigma * (std::cosh(b) - std::cos(b)));
}

Scene decay_scene(const CantileverDecayModel& m, double beta_b) {
  Scene s;
  s.source = "calibration: cantilever free vibration";
  Material mat;
  mat.name = "fiber";
  mat.density = m.density;
  mat.youngs = mat.bond_youngs = m.youngs;
  mat.poisson = m.poisson;
  mat.bond_damping = beta_b;
  s.materials.push_back(mat);
  FiberSpec f;
  f.radius = m.radius;
  f.length = m.length;
  f.nodes = m.nodes;
  f.direction = Eigen::Vector3d::UnitX();
  s.fibers.push_back(f);
  s.fixed.push_back(FixedNode{0, 0, true, true});
  s.node_inertia = m.inertia;
  s.output.vtk = false;
  return s;
}

}  // namespace

std::string CantileverDecayModel::validate() const {
  if (!(radius > 0.0)) return "radius: must be > 0";
  if (!(length > 2.0 * radius)) return "length: must exceed 2 r";
  if (!(density > 0.0)) return "density: must be > 0";
  if (nodes < 3) return "nodes: must be >= 3";
  if (!(youngs > 0.0)) return "youngs: must be > 0";
  if (!(poisson > -1.0 && poisson < 0.5)) return "poisson: must be in (-1, 0.5)";
  if (!(dt >= 0.0)) return "dt: must be >= 0 (0 = automatic)";
  return {};
}

double CantileverDecayModel::first_mode_omega() const {
  const double ei = youngs * pi * std::pow(radius, 4) / 4.0;
  const double mass_per_length = density * fiber_volume(length, radius) / length;
  const double span = length - 2.0 * radius;
  return mode1_beta * mode1_beta * std::sqrt(ei / (mass_per_length * std::pow(span, 4)));
}

DecayRun simulate_cantilever_decay(const CantileverDecayModel& m, double beta_b, double tip_speed,
                                   const std::vector<double>& times) {
  DecayRun run;
  if (!(beta_b >= 0.0) || !std::isfinite(beta_b) || !std::isfinite(tip_speed)) {
    run.message = "beta_b must be >= 0 and v0 finite";
    return run;
  }
  Scene scene = decay_scene(m, beta_b);
  Simulation sim(scene);
  run.dt = m.dt > 0.0 ? m.dt : 0.5 * sim.critical_time_step();
  sim.set_dt(run.dt);
  // First-mode velocity field: v_y = v0 phi(s)/phi(1), w_z = dv_y/dx.
  const auto i0 = sim.node_index(0, 0);
  const auto it = sim.node_index(0, -1);
  const double x0 = sim.nodes().x[i0].x();
  const double span = sim.nodes().x[it].x() - x0;
  const double phi_tip = mode1(1.0);
  for (auto i = i0; i <= it; ++i) {
    const double s = (sim.nodes().x[i].x() - x0) / span;
    if (i == i0) continue;  // clamped
    sim.nodes().v[i] = Eigen::Vector3d(0.0, tip_speed * mode1(s) / phi_tip, 0.0);
    sim.nodes().w[i] = Eigen::Vector3d(0.0, 0.0, tip_speed * mode1_slope(s) / phi_tip / span);
  }
  const double y0 = sim.nodes().x[it].y();
  double t_prev = 0.0;
  double y_prev = 0.0;
  std::size_t k = 0;
  run.tip_displacement_m.assign(times.size(), 0.0);
  while (k < times.size() && times[k] <= 0.0) run.tip_displacement_m[k++] = 0.0;
  while (k < times.size()) {
    sim.step();
    ++run.steps;
    const double t = sim.time();
    const double y = sim.nodes().x[it].y() - y0;
    if (!std::isfinite(y) || std::abs(y) > span) {
      run.message = "blow-up at t = " + std::to_string(t) + " s (tip displacement " +
                    std::to_string(y) + " m)";
      return run;
    }
    while (k < times.size() && times[k] <= t) {
      const double a = (times[k] - t_prev) / (t - t_prev);
      run.tip_displacement_m[k++] = y_prev + a * (y - y_prev);
    }
    t_prev = t;
    y_prev = y;
  }
  run.ok = true;
  return run;
}

DecayDataResult load_decay_data(const std::string& path, std::size_t min_points) {
  DecayDataResult res;
  const auto t = read_table(path, {"time_s", "tip_displacement_m"});
  if (!t.ok()) {
    res.error = t.error;
    return res;
  }
  auto& d = res.data;
  d.source = path;
  d.time_s = t.table.column("time_s");
  d.tip_displacement_m = t.table.column("tip_displacement_m");
  d.lines = t.table.row_lines;
  if (d.size() < min_points) {
    res.error = path + ": only " + std::to_string(d.size()) + " data points; need at least " +
                std::to_string(min_points) + " (more points than parameters)";
    return res;
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d.time_s[i] < 0.0 || (i > 0 && d.time_s[i] <= d.time_s[i - 1])) {
      res.error = t.table.location(i) + ": time_s must be >= 0 and increasing";
      return res;
    }
  }
  return res;
}

std::string BondDampingFitOptions::validate() const {
  if (auto m = model.validate(); !m.empty()) return m;
  if (!(beta_initial > 0.0)) return "beta_initial: must be > 0";
  if (max_iterations < 1) return "max_iterations: must be >= 1";
  return {};
}

namespace {
// All residuals from one simulation: r_i = y_model(t_i) - y_i; x = (ln beta_b, v0).
struct DecayResidual {
  const CantileverDecayModel* model;
  const DecayData* data;
  std::int64_t* counter;
  bool operator()(double const* const* x, double* residual) const {
    ++*counter;
    const auto run = simulate_cantilever_decay(*model, std::exp(x[0][0]), x[0][1], data->time_s);
    if (!run.ok) return false;
    for (std::size_t i = 0; i < data->size(); ++i) {
      residual[i] = run.tip_displacement_m[i] - data->tip_displacement_m[i];
    }
    return true;
  }
};
}  // namespace

BondDampingFitResult fit_beta_b(const DecayData& data, const BondDampingFitOptions& o) {
  BondDampingFitResult res;
  if (auto m = o.validate(); !m.empty()) {
    res.bad_input = true;
    res.message = m;
    return res;
  }
  const std::size_t n = data.size();
  if (n < 3) {
    res.bad_input = true;
    res.message = data.source + ": need at least 3 points for 2 parameters";
    return res;
  }
  res.n_points = static_cast<int>(n);
  // Start: v0 from the largest displacement in the first period, y ~ v0/omega.
  const double omega = o.model.first_mode_omega();
  double ymax = 0.0;
  for (std::size_t i = 0; i < n && data.time_s[i] <= 2.0 * pi / omega; ++i) {
    ymax = std::max(ymax, std::abs(data.tip_displacement_m[i]));
  }
  std::array<double, 2> x = {std::log(o.beta_initial), ymax * omega};
  for (std::size_t i = 0; i < n; ++i) {  // sign of the first clear excursion
    if (std::abs(data.tip_displacement_m[i]) > 0.5 * ymax) {
      if (data.tip_displacement_m[i] < 0.0) x[1] = -x[1];
      break;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Problem problem;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<DecayResidual, ceres::CENTRAL>(
      new DecayResidual{&o.model, &data, &res.forward_simulations});
  cost->AddParameterBlock(2);
  cost->SetNumResiduals(static_cast<int>(n));
  problem.AddResidualBlock(cost, nullptr, x.data());
  problem.SetParameterLowerBound(x.data(), 0, std::log(1e-6));
  problem.SetParameterUpperBound(x.data(), 0, std::log(10.0));
  ceres::Solver::Summary summary;
  if (!solve_fit(dense_solver_options(o.max_iterations, 1e-10, 1e-10), problem, summary, res))
    return res;
  ceres::Covariance covariance(dense_covariance_options());
  const std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
  if (!covariance.Compute(blocks, &problem)) {
    res.message = "covariance failed: beta_b and v0 are not identifiable from these data";
    return res;
  }
  double cov[4];
  covariance.GetCovarianceBlock(x.data(), x.data(), cov);
  res.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double dof = static_cast<double>(n) - 2.0;
  const double s2 = 2.0 * summary.final_cost / dof;  // unit-variance residuals assumed by Ceres
  res.beta_b = std::exp(x[0]);
  res.beta_std = res.beta_b * std::sqrt(cov[0] * s2);  // d beta = beta d(ln beta)
  res.tip_speed = x[1];
  res.tip_speed_std = std::sqrt(cov[3] * s2);
  res.correlation = cov[1] / std::sqrt(cov[0] * cov[3]);
  res.t_quantile = student_t_quantile(0.975, dof);
  res.beta_ci95 = {res.beta_b - res.t_quantile * res.beta_std,
                   res.beta_b + res.t_quantile * res.beta_std};
  ++res.forward_simulations;
  const auto run = simulate_cantilever_decay(o.model, res.beta_b, res.tip_speed, data.time_s);
  if (!run.ok) {
    res.message = "forward simulation failed at the fit: " + run.message;
    return res;
  }
  res.dt = run.dt;
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    res.fitted_m.push_back(run.tip_displacement_m[i]);
    res.residual_m.push_back(data.tip_displacement_m[i] - run.tip_displacement_m[i]);
    ss += res.residual_m.back() * res.residual_m.back();
  }
  res.rms_residual_m = std::sqrt(ss / static_cast<double>(n));
  res.success = true;
  return res;
}

}  // namespace fiberdem::calibration
