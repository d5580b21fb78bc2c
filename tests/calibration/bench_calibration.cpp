// Calibration benchmarks (not tests). Run:
//   build-calib/bin/bench_calibration --benchmark_repetitions=5
//   (same line) --benchmark_report_aggregates_only=true
// Figures go to docs/performance.md, section Calibration.
#include <benchmark/benchmark.h>

#include "fiberdem/calibration/damping_fit.hpp"
#include "fiberdem/calibration/kappa_fit.hpp"
#include "fiberdem/calibration/synthetic.hpp"

namespace fc = fiberdem::calibration;

namespace {

fc::ContactMaterial cord() {
  fc::ContactMaterial m;
  m.radius = 0.01;
  m.youngs = 6.35e6;
  m.poisson = 0.3;
  return m;
}

// Whole fit_kappa call (all passes, covariance) on N points with 5 % noise.
void BM_KappaFit(benchmark::State& state) {
  fc::KappaSynthOptions s;
  s.material = cord();
  s.points = static_cast<int>(state.range(0));
  s.max_overlap = 3e-3;
  s.noise = 0.05;
  s.write_std = state.range(1) != 0;
  const auto curve = fc::synth_force_curve(s);
  fc::KappaFitOptions o;
  o.material = cord();
  o.loss = state.range(2) != 0 ? fc::LossKind::huber : fc::LossKind::none;
  int iterations = 0;
  for (auto _ : state) {
    auto r = fc::fit_kappa({curve}, o);
    if (!r.success) state.SkipWithError(r.message.c_str());
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.kappa);
  }
  state.counters["ceres_iterations"] = iterations;
}
BENCHMARK(BM_KappaFit)
    ->ArgNames({"points", "weighted", "huber"})
    ->Args({1000, 1, 0})
    ->Args({1000, 0, 0})
    ->Args({1000, 0, 1})
    ->Args({30, 1, 0})
    ->Unit(benchmark::kMillisecond);

// Whole fit_beta_c call on 20 impacts (0.05-1 m/s), Table 1 fiber, dt = 6 us.
void BM_DampingFit(benchmark::State& state) {
  fc::DampingSynthOptions s;
  s.points = 20;
  s.noise = 0.002;
  const auto data = fc::synth_restitution(s).data;
  fc::DampingFitOptions o;
  o.method = state.range(0) != 0 ? fc::DiffMethod::ridders : fc::DiffMethod::central;
  std::int64_t sims = 0;
  int iterations = 0;
  for (auto _ : state) {
    auto r = fc::fit_beta_c(data, o);
    if (!r.success) state.SkipWithError(r.message.c_str());
    sims = r.forward_simulations;
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.beta_c);
  }
  state.counters["forward_sims"] = static_cast<double>(sims);
  state.counters["ceres_iterations"] = iterations;
}
BENCHMARK(BM_DampingFit)->ArgNames({"ridders"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One forward impact simulation.
void BM_ImpactSimulation(benchmark::State& state) {
  const fc::ImpactModel m;
  const double v = static_cast<double>(state.range(0)) / 100.0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    auto r = fc::simulate_impact(m, 0.016, v);
    steps = r.steps;
    benchmark::DoNotOptimize(r.restitution);
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_ImpactSimulation)->ArgNames({"speed_cm_s"})->Arg(5)->Arg(100);

}  // namespace

BENCHMARK_MAIN();
