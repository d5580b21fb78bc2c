// Contact kernel benchmark: ns per candidate pair (geometry + classification,
// most pairs not in contact) and per active contact (evaluate_contact, and
// the full chain geometry + kernel + distribution to both elements).
// Run: build/bin/bench_contact --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "contact/contact.hpp"

namespace {

using namespace fiberdem::contact;
using Eigen::Vector3d;

constexpr double r = 1.2e-3;
constexpr double lb = 6e-3;
constexpr std::size_t n_pairs = 4096;  // 4096 pairs x 2 x 48 B: stays in L2

struct Pair {
  Segment a, b;
};

// Random element pairs (6 mm long, random directions) whose centres lie
// within a cube of side `box`: 57 % touch at box = 8 mm, 10 % at 16 mm (a
// Verlet list with a 1-2 mm skin yields candidates between these; most are
// not in contact).
std::vector<Pair> random_pairs(double box, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Pair> pairs;
  pairs.reserve(n_pairs);
  while (pairs.size() < n_pairs) {
    const auto seg = [&](const Vector3d& c) {
      const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized() * (0.5 * lb);
      return Segment{c - d, c + d};
    };
    pairs.push_back({seg(Vector3d::Zero()), seg(Vector3d(u(rng), u(rng), u(rng)) * box)});
  }
  return pairs;
}

PairParams params() {
  PairParams p;
  p.e_star = fiber_effective_modulus(6.35e6, 0.3);
  p.g_star = shear_effective_modulus(6.35e6, 0.3, 6.35e6, 0.3);
  p.mu = 1.4;
  p.beta_c = 0.016;
  return p;
}

void BM_CandidatePair(benchmark::State& state) {
  const auto pairs = random_pairs(static_cast<double>(state.range(0)) * 1e-3, 1);
  std::size_t in_contact = 0;
  for (const auto& p : pairs) in_contact += element_contact(p.a, r, p.b, r).has_value();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = pairs[i];
    auto g = element_contact(p.a, r, p.b, r);
    benchmark::DoNotOptimize(g);
    i = (i + 1) % n_pairs;
  }
  state.counters["contact_fraction"] =
      static_cast<double>(in_contact) / static_cast<double>(n_pairs);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CandidatePair)->Arg(8)->Arg(16)->ArgName("box_mm");

// Active contacts only: geometries precomputed, one Mindlin step each.
void BM_EvaluateContact(benchmark::State& state) {
  const auto model = static_cast<TangentialModel>(state.range(0));
  std::vector<ContactGeometry> geoms;
  for (const auto& p : random_pairs(4e-3, 2)) {
    if (auto g = element_contact(p.a, r, p.b, r)) geoms.push_back(*g);
  }
  std::vector<ContactHistory> hist(geoms.size());
  auto par = params();
  par.tangential = model;
  const Vector3d v(1e-3, -2e-3, 5e-4);
  std::size_t i = 0;
  for (auto _ : state) {
    auto res = evaluate_contact(geoms[i], par, r, 2.5e-5, v, 6e-6, hist[i]);
    benchmark::DoNotOptimize(res);
    i = (i + 1) % geoms.size();
  }
  state.counters["contacts"] = static_cast<double>(geoms.size());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EvaluateContact)->Arg(0)->Arg(1)->ArgName("coulomb");

// Full chain for an active contact: geometry, kernel, distribution to a and b.
void BM_FullActiveContact(benchmark::State& state) {
  std::vector<Pair> active;
  for (const auto& p : random_pairs(4e-3, 3)) {
    if (element_contact(p.a, r, p.b, r)) active.push_back(p);
  }
  std::vector<ContactHistory> hist(active.size());
  const auto par = params();
  const Vector3d v(1e-3, -2e-3, 5e-4);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& p = active[i];
    const auto g = element_contact(p.a, r, p.b, r);
    const auto res = evaluate_contact(*g, par, r, 2.5e-5, v, 6e-6, hist[i]);
    auto la = distribute(p.a, g->s, g->point, res.force_on_a);
    auto lb_ = distribute(p.b, g->t, g->point, -res.force_on_a);
    benchmark::DoNotOptimize(la);
    benchmark::DoNotOptimize(lb_);
    i = (i + 1) % active.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FullActiveContact);

}  // namespace

BENCHMARK_MAIN();
