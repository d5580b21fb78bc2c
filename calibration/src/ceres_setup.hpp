#pragma once
// The Ceres settings the fits share: dense QR on one thread (the same bits on
// every machine), no log; the covariance by dense SVD (rank-revealing: it
// reports parameters the data do not identify).
#include <ceres/ceres.h>

#include <string>

namespace fiberdem::calibration {

inline ceres::Solver::Options dense_solver_options(int max_iterations, double function_tolerance,
                                                   double parameter_tolerance) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = function_tolerance;
  so.parameter_tolerance = parameter_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  return so;
}

inline ceres::Covariance::Options dense_covariance_options() {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  return co;
}

// Solves problem; fills res.iterations and res.ceres_brief, and res.message
// when the solution is not usable (then false).
template <class FitResult>
bool solve_fit(const ceres::Solver::Options& options, ceres::Problem& problem,
               ceres::Solver::Summary& summary, FitResult& res) {
  ceres::Solve(options, &problem, &summary);
  res.iterations = static_cast<int>(summary.iterations.size());
  res.ceres_brief = summary.BriefReport();
  if (summary.IsSolutionUsable()) return true;
  res.message = "Ceres did not converge: " + summary.message;
  return false;
}

}  // namespace fiberdem::calibration
