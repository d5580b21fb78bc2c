// fiberdem bench: medians of repeated timed runs of fixed scenes.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fiberdem/io/output.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem::app {
namespace {

struct BenchCase {
  std::string name;
  std::string description;
  Scene (*make)();
  int steps;
};

// 1000 free fibers of 11 nodes (paper fiber), no contacts, no gravity,
// random initial velocities so every bond is loaded.
Scene bonds_scene() {
  Scene s;
  s.source = "bench:bonds";
  Material m;
  m.name = "rubber";
  m.bond_damping = 0.0335;
  s.materials.push_back(m);
  for (int i = 0; i < 1000; ++i) {
    FiberSpec f;
    f.start = Vec3(0.0, 0.005 * (i % 40), 0.005 * (i / 40));
    f.direction = Vec3::UnitX();
    s.fibers.push_back(f);
  }
  s.dt = 6e-6;
  s.duration = 1.0;
  s.output.vtk = false;
  return s;
}

double run_once(const BenchCase& c, int threads, double& per_node_ns) {
  Simulation sim(c.make());
  sim.set_threads(threads);
  omp_set_num_threads(threads);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> nd(0.0, 0.01);
  for (auto& v : sim.nodes().v) v = Vec3(nd(rng), nd(rng), nd(rng));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < c.steps; ++i) sim.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  per_node_ns = wall * 1e9 / (static_cast<double>(c.steps) * static_cast<double>(sim.nodes().size()));
  return wall;
}

}  // namespace

int cmd_bench(const std::vector<std::string>& names, const std::string& json, int reps) {
  const std::vector<BenchCase> all = {
      {"bonds", "1000 fibers x 11 nodes, bonds + integration, no contacts", bonds_scene, 2000}};
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  for (const auto& c : all) {
    if (!names.empty() && std::find(names.begin(), names.end(), c.name) == names.end()) continue;
    for (int threads : {1, 2}) {
      std::vector<double> v;
      for (int r = 0; r < reps; ++r) {
        double ns = 0.0;
        run_once(c, threads, ns);
        v.push_back(ns);
      }
      std::sort(v.begin(), v.end());
      const double med = v[v.size() / 2];
      std::printf("%-8s threads=%d  %.1f ns per node-step (median of %d; min %.1f, max %.1f)\n",
                  c.name.c_str(), threads, med, reps, v.front(), v.back());
      j["cases"].push_back({{"name", c.name}, {"threads", threads}, {"ns_per_node_step", med},
                            {"repetitions", reps}, {"description", c.description}});
    }
  }
  if (!json.empty()) write_file_atomic(json, j.dump(2) + "\n");
  return 0;
}

}  // namespace fiberdem::app
