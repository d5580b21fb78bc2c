// Build cost of the Verlet list versus scene size (issue 4, section 1):
// straight fibers of 11 nodes, r = 1.2 mm, 60 mm tip to tip, random centres
// and orientations in a cube sized for a solid fraction of 0.2 (fibers may
// overlap: this is a neighbor-search load, not a packing).
// Run: build-neighbor/bin/bench_neighbor --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>

#include <omp.h>

#include "fiber_scene.hpp"
#include "neighbor/verlet_list.hpp"

namespace {

using fiberdem::neighbor::Options;
using fiberdem::neighbor::VerletList;
using fiberdem::neighbor::testing::FiberScene;

constexpr double kR = 1.2e-3;
constexpr double kLength = 60e-3;  // tip to tip
constexpr int kNodes = 11;
constexpr double kLb = (kLength - 2.0 * kR) / (kNodes - 1);  // 5.76 mm
constexpr double kSolidFraction = 0.2;
constexpr double kSkin = 0.3e-3;  // r/4

FiberScene bench_scene(int n_fibers, std::uint64_t seed) {
  const double pi = std::numbers::pi;
  const double v_fiber = pi * kR * kR * (kLength - 2.0 * kR) + 4.0 / 3.0 * pi * kR * kR * kR;
  const double box = std::cbrt(n_fibers * v_fiber / kSolidFraction);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, box);
  FiberScene s;
  for (int f = 0; f < n_fibers; ++f) {
    const Eigen::Vector3d centre(u(rng), u(rng), u(rng));
    const Eigen::Vector3d dir = fiberdem::neighbor::testing::random_unit(rng);
    const auto first = static_cast<std::uint32_t>(s.nodes.size());
    for (int k = 0; k < kNodes; ++k) {
      s.nodes.push_back(centre + (k - 0.5 * (kNodes - 1)) * kLb * dir);
    }
    for (std::uint32_t k = 0; k + 1 < kNodes; ++k) {
      s.elements.push_back({first + k, first + k + 1});
      s.radius.push_back(kR);
    }
  }
  return s;
}

void BM_Build(benchmark::State& state) {
  const auto n_fibers = static_cast<int>(state.range(0));
  const auto threads = static_cast<int>(state.range(1));
  const FiberScene s = bench_scene(n_fibers, 2024);
  Options opt;
  opt.skin = kSkin;
  omp_set_num_threads(threads);
  VerletList list;
  list.build(s.nodes, s.elements, s.radius, opt);  // warm-up: allocations happen here
  for (auto _ : state) {
    list.build(s.nodes, s.elements, s.radius, opt);
    benchmark::DoNotOptimize(list.pairs().data());
  }
  const auto n_el = static_cast<double>(s.elements.size());
  state.counters["elements"] = n_el;
  state.counters["pairs_per_el"] = static_cast<double>(list.pairs().size()) / n_el;
  state.counters["box_tests_per_el"] = static_cast<double>(list.box_tests()) / n_el;
  state.counters["dist_tests_per_el"] = static_cast<double>(list.distance_tests()) / n_el;
  state.counters["el_per_cell"] = n_el / static_cast<double>(list.num_cells());
  state.counters["sec_per_el"] = benchmark::Counter(
      n_el, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Build)
    ->ArgsProduct({{100, 300, 550, 1000, 3000, 10000}, {1, 2}})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

void BM_NeedsRebuild(benchmark::State& state) {
  const FiberScene s = bench_scene(static_cast<int>(state.range(0)), 2024);
  Options opt;
  opt.skin = kSkin;
  VerletList list;
  list.build(s.nodes, s.elements, s.radius, opt);
  for (auto _ : state) {
    benchmark::DoNotOptimize(list.needs_rebuild(s.nodes));
  }
  state.counters["sec_per_node"] = benchmark::Counter(
      static_cast<double>(s.nodes.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_NeedsRebuild)->Arg(550)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
