#pragma once
// Small statistics helpers for the fits: Student t quantiles for confidence
// intervals, the median absolute deviation for robust scales, and a portable
// normal random generator for synthetic data (std::normal_distribution is
// implementation-defined, so data files would differ between standard
// libraries).
#include <cstdint>
#include <random>
#include <vector>

namespace fiberdem::calibration {

// Regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1].
double incomplete_beta(double a, double b, double x);

// CDF of Student's t distribution with `dof` > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

// Quantile: the t with student_t_cdf(t, dof) = p, p in (0, 1).
double student_t_quantile(double p, double dof);

// Median absolute deviation from the median, times 1.4826 (a consistent
// estimate of the standard deviation for normal data).
double robust_sigma(std::vector<double> values);

// Standard normal deviates by the Box-Muller transform on a 64-bit Mersenne
// twister: the same numbers on every platform for the same seed.
class NormalGenerator {
 public:
  explicit NormalGenerator(std::uint64_t seed) : engine_(seed) {}
  double operator()();
  double uniform();  // in (0, 1)

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace fiberdem::calibration
