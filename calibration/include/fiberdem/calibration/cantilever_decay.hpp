#pragma once
// Forward model and fit for the bond damping coefficient beta_b (Eqs. 7-10)
// from the free vibration of a clamped fiber (cantilever). The forward model
// is the simulator itself (fiberdem::Simulation): one straight fiber, node 0
// clamped, no gravity, started at rest in its straight shape with the
// velocity field of the first cantilever bending mode (tip speed v0, in y).
// An experiment matches this start when t = 0 is taken at a zero crossing of
// the tip displacement (first-mode dominated ring-down), so v0 is fitted too.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fiberdem/model/scene.hpp"

namespace fiberdem::calibration {

struct CantileverDecayModel {
  double radius = 1.2e-3;   // r [m]
  double length = 60e-3;    // L, tip to tip [m]
  double density = 1157.5;  // rho [kg/m^3]
  int nodes = 11;           // N_n
  double youngs = 6.35e6;   // E_b [Pa]
  double poisson = 0.3;
  double dt = 0.0;  // [s]; 0: half the simulator's critical step estimate
  NodeInertia inertia = NodeInertia::rod;
  std::string validate() const;
  // Continuum first bending frequency of the clamped span L - 2r (rad/s):
  // 1.8751^2 sqrt(E I / (rho A l^4)); for starting values and data spans.
  double first_mode_omega() const;
};

struct DecayRun {
  bool ok = false;
  std::string message;
  std::vector<double> tip_displacement_m;  // y of the tip node at the requested times
  std::int64_t steps = 0;
  double dt = 0.0;
};

// Runs the simulator to max(times) and samples the tip's y displacement
// (linear interpolation between steps). times must be >= 0 and sorted.
DecayRun simulate_cantilever_decay(const CantileverDecayModel& model, double beta_b,
                                   double tip_speed, const std::vector<double>& times);

struct DecayData {
  std::string source;
  std::vector<double> time_s;
  std::vector<double> tip_displacement_m;
  std::vector<int> lines;
  std::size_t size() const { return time_s.size(); }
};
struct DecayDataResult {
  DecayData data;
  std::string error;
  bool ok() const { return error.empty(); }
};
// CSV columns time_s, tip_displacement_m; times >= 0 and increasing.
DecayDataResult load_decay_data(const std::string& path, std::size_t min_points);

struct BondDampingFitOptions {
  CantileverDecayModel model;
  double beta_initial = 0.05;
  int max_iterations = 50;
  std::string validate() const;
};

struct BondDampingFitResult {
  bool success = false;
  bool bad_input = false;
  std::string message;
  double beta_b = 0.0, beta_std = 0.0;
  std::array<double, 2> beta_ci95{};
  double tip_speed = 0.0, tip_speed_std = 0.0;
  double correlation = 0.0;  // corr(beta_b, v0)
  double rms_residual_m = 0.0;
  int n_points = 0;
  double t_quantile = 0.0;
  int iterations = 0;
  std::int64_t forward_simulations = 0;
  double solve_time_s = 0.0;
  double dt = 0.0;
  std::string ceres_brief;
  std::vector<double> fitted_m, residual_m;
};

// Unweighted least squares in (ln beta_b, v0), central differences; the
// covariance is scaled by s^2 = 2 cost / (N - 2).
BondDampingFitResult fit_beta_b(const DecayData& data, const BondDampingFitOptions& options);

}  // namespace fiberdem::calibration
