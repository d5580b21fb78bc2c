// fiberdem bench: medians of repeated timed runs of fixed scenes.
//
// Cases:
//   bonds  1000 free fibers x 11 nodes: bonds + integration, no contacts.
//   bed    the paper's dense bed (550 fibers x 11 nodes, solid fraction 0.4,
//          piston moving down at 5 mm/s, dt = 6 us): the whole engine, with
//          the share of each phase and the memory per element. The bed is
//          made once by pouring and pressing (data/scenes/bench/) and cached
//          in the cache folder (default out/bench); a stale cache (other
//          checkpoint version or scene) is rebuilt.
#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/io/output.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/resources.hpp"
#include "fiberdem/runner.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem::app {
namespace {

namespace fs = std::filesystem;

struct Measurement {
  double ns_per_item = 0.0;  // per node-step (bonds) or element-step (bed)
  double cpu_ns_per_item = 0.0;  // the same from the process CPU time (all threads)
  PhaseTimes phases;
  double wall = 0.0;
  std::size_t bytes = 0;  // heap bytes the simulation holds
  std::size_t elements = 0;
  double contacts_per_element = 0.0;
};

// Heap bytes in use (glibc): the difference around the simulation's life is
// what it allocated, whatever memory earlier runs left in the heap.
std::size_t heap_bytes() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

// CPU seconds of the whole process (all threads).
double process_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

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

// The bonds scene with machinery it does not need: the fiber-fiber contact
// search switched on (no two fibers come within reach: 5 mm apart, r =
// 1.2 mm), and in addition a floor and a container that no fiber touches.
// "A scene pays for nothing it does not contain": bonds is the scene without
// that machinery; these show what switching it on costs.
Scene bonds_search_scene() {
  Scene s = bonds_scene();
  s.source = "bench:bonds+search";
  s.contact.fiber_fiber = true;
  return s;
}
Scene bonds_walls_scene() {
  Scene s = bonds_search_scene();
  s.source = "bench:bonds+search+walls";
  Wall floor;
  floor.name = "floor";
  floor.point = Vec3(0.0, 0.0, -1.0);
  floor.normal = Vec3::UnitZ();
  Wall can;
  can.name = "container";
  can.kind = Wall::Kind::cylinder;
  can.point = Vec3(0.0, 0.1, 0.0);
  can.normal = Vec3::UnitZ();
  can.radius = 1.0;
  s.walls = {floor, can};
  return s;
}

Measurement run_bonds(int threads, Scene (*make)() = bonds_scene) {
  constexpr int steps = 2000;
  Simulation sim(make());
  sim.set_threads(threads);  // every parallel region takes it (num_threads clauses)
  std::mt19937_64 rng(42);
  std::normal_distribution<double> nd(0.0, 0.01);
  for (auto& v : sim.nodes().v) v = Vec3(nd(rng), nd(rng), nd(rng));
  sim.phase_times() = {};
  const double c0 = process_cpu();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) sim.step();
  Measurement m;
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double items = static_cast<double>(steps) * static_cast<double>(sim.nodes().size());
  m.ns_per_item = m.wall * 1e9 / items;
  m.cpu_ns_per_item = (process_cpu() - c0) * 1e9 / items;
  m.phases = sim.phase_times();
  m.elements = sim.bond_count();
  return m;
}

fs::path scene_dir() { return find_resources().data() / "scenes" / "bench"; }

// Runs a preparation stage unless its checkpoint exists and loads into the
// stage's scene (a stale cache after a format change is made again).
fs::path prepare_stage(const fs::path& cache, const std::string& name,
                       const std::vector<std::string>& overrides) {
  const fs::path out = cache / name;
  const fs::path ckpt = out / "checkpoint.bin";
  const fs::path scene_file = scene_dir() / (name + ".toml");
  const Scene scene = load_scene(scene_file, overrides);
  const auto slurp = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // The cache is valid for the scene text it was made from.
  const std::string text = slurp(scene_file);
  if (fs::exists(out / "summary.json") && fs::exists(ckpt) && slurp(out / "scene_used.toml") == text) {
    try {
      Simulation probe(scene);
      load_checkpoint(probe, ckpt, RestoreMode::packing);
      return ckpt;
    } catch (const CheckpointError& e) {
      std::fprintf(stderr, "bench: cached %s is stale (%s); making it again\n", out.c_str(), e.what());
    }
  }
  std::fprintf(stderr, "bench: preparing the bed, stage %s (once; cached in %s)\n", name.c_str(),
               cache.c_str());
  RunOptions opt;
  opt.out_dir = out;
  opt.force = true;
  opt.threads = 1;  // the machine may be shared: no spinning worker threads
  opt.progress = false;
  const RunSummary s = run_scene(scene, opt);
  if (s.status != RunStatus::success)
    throw std::runtime_error("bench: preparing stage " + name + " failed: " + s.message);
  write_file_atomic(out / "scene_used.toml", text);
  return ckpt;
}

// The timed stage from the cached dense bed; `shape` is contact.element_shape
// ("straight": the paper's rigid elements; "curved": issue 17's formulation,
// timed on the same prepared bed).
Measurement run_bed(const fs::path& cache, int threads, int steps, const std::string& shape) {
  const fs::path pour = prepare_stage(cache, "bed_pour", {});
  const fs::path dense =
      prepare_stage(cache, "bed_densify", {"packing.from=\"" + pour.string() + "\""});
  const Scene scene = load_scene(scene_dir() / "bed_bench.toml",
                                 {"packing.from=\"" + dense.string() + "\"",
                                  "contact.element_shape=\"" + shape + "\""});
  Measurement m;
  const std::size_t heap0 = heap_bytes();
  Simulation sim(scene);
  sim.set_threads(threads);  // every parallel region takes it (num_threads clauses)
  start_fresh(sim);
  // Let the restored bed meet the piston before timing (and fill the lists).
  for (int i = 0; i < 200; ++i) sim.step();
  sim.phase_times() = {};
  const double c0 = process_cpu();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) sim.step();
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.bytes = heap_bytes() - std::min(heap0, heap_bytes());
  m.elements = sim.bond_count();
  const double items = static_cast<double>(steps) * static_cast<double>(m.elements);
  m.ns_per_item = m.wall * 1e9 / items;
  m.cpu_ns_per_item = (process_cpu() - c0) * 1e9 / items;
  m.phases = sim.phase_times();
  std::vector<std::string> cols = timeseries_columns(sim);
  std::vector<double> vals = timeseries_values(sim);
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == "ff_contacts") m.contacts_per_element = vals[i] / static_cast<double>(m.elements);
  return m;
}

nlohmann::json phases_json(const PhaseTimes& p) {
  const double t = p.total() > 0.0 ? p.total() : 1.0;
  return {{"neighbor", p.neighbor / t},       {"fiber_contacts", p.fiber_contacts / t},
          {"wall_contacts", p.wall_contacts / t}, {"bonds", p.bonds / t},
          {"integration", p.integration / t}};
}

}  // namespace

int cmd_bench_list() {
  std::printf("bonds          free bonded fibers, no contact search (ns per node-step)\n"
              "bonds_search   the same fibers with the fiber-fiber contact search on\n"
              "bonds_walls    the same fibers with walls\n"
              "bed            a dense poured bed under compression (ns per element-step; prepared once in --cache)\n"
              "bed_curved     the same bed and steps with contact.element_shape = \"curved\" (issue 17)\n");
  return 0;
}

int cmd_bench(const std::vector<std::string>& names, const std::string& json, int reps,
              const std::string& cache_dir) {
  const std::vector<std::string> all = {"bonds", "bonds_search", "bonds_walls", "bed", "bed_curved"};
  for (const auto& n : names)
    if (std::find(all.begin(), all.end(), n) == all.end()) {
      std::fprintf(stderr, "error: unknown benchmark case '%s' (cases: bonds, bonds_search, bonds_walls, bed, bed_curved)\n",
                   n.c_str());
      return 2;
    }
  // Absolute: packing.from is resolved against the scene file's folder.
  const fs::path cache = fs::absolute(cache_dir.empty() ? fs::path("out/bench") : fs::path(cache_dir));
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  j["machine"] = {{"cores", omp_get_num_procs()}};
  for (const auto& name : all) {
    if (!names.empty() && std::find(names.begin(), names.end(), name) == names.end()) continue;
    std::vector<double> medians;
    for (int threads : {1, 2}) {
      std::vector<Measurement> v;
      for (int r = 0; r < reps; ++r)
        v.push_back(name == "bonds"          ? run_bonds(threads)
                    : name == "bonds_search" ? run_bonds(threads, bonds_search_scene)
                    : name == "bonds_walls"  ? run_bonds(threads, bonds_walls_scene)
                    : name == "bed"          ? run_bed(cache, threads, 1500, "straight")
                                             : run_bed(cache, threads, 1500, "curved"));
      std::sort(v.begin(), v.end(),
                [](const Measurement& a, const Measurement& b) { return a.ns_per_item < b.ns_per_item; });
      const Measurement& med = v[v.size() / 2];
      medians.push_back(med.ns_per_item);
      const bool bed = name == "bed" || name == "bed_curved";
      const char* unit = bed ? "element-step" : "node-step";
      std::printf("%-6s threads=%d  %.1f ns per %s (median of %d; min %.1f, max %.1f; CPU %.1f)",
                  name.c_str(), threads, med.ns_per_item, unit, reps, v.front().ns_per_item,
                  v.back().ns_per_item, med.cpu_ns_per_item);
      const PhaseTimes& p = med.phases;
      const double t = p.total() > 0.0 ? p.total() : 1.0;
      std::printf("\n        share: neighbor %.0f%%, fiber contacts %.0f%%, walls %.0f%%, bonds %.0f%%, "
                  "integration %.0f%%",
                  100 * p.neighbor / t, 100 * p.fiber_contacts / t, 100 * p.wall_contacts / t,
                  100 * p.bonds / t, 100 * p.integration / t);
      if (bed)
        std::printf("; %.2f fiber-fiber contacts per element; memory %.0f B per element",
                    med.contacts_per_element,
                    static_cast<double>(med.bytes) / static_cast<double>(med.elements));
      std::printf("\n");
      nlohmann::json c = {{"name", name},
                          {"threads", threads},
                          {"repetitions", reps},
                          {"min", v.front().ns_per_item},
                          {"max", v.back().ns_per_item},
                          {"cpu_ns_per_item", med.cpu_ns_per_item},
                          {"phase_share", phases_json(p)}};
      c[bed ? "ns_per_element_step" : "ns_per_node_step"] = med.ns_per_item;
      if (bed) {
        c["description"] = std::string("550 fibers x 11 nodes, solid fraction 0.4, piston 5 mm/s, dt 6 us, 1500 steps") +
                           (name == "bed_curved" ? ", curved elements" : "");
        c["ff_contacts_per_element"] = med.contacts_per_element;
        c["bytes_per_element"] = static_cast<double>(med.bytes) / static_cast<double>(med.elements);
      } else if (name == "bonds") {
        c["description"] = "1000 fibers x 11 nodes, bonds + integration, no contacts, 2000 steps";
      } else {
        c["description"] = name == "bonds_search"
                               ? "bonds scene with the fiber-fiber contact search on (no pair in reach)"
                               : "bonds scene with contact search and a floor + container no fiber touches";
      }
      j["cases"].push_back(c);
    }
    std::printf("%-6s speed-up 2 vs 1 thread: %.2f\n", name.c_str(), medians[0] / medians[1]);
  }
  if (!json.empty()) write_file_atomic(json, j.dump(2) + "\n");
  return 0;
}

}  // namespace fiberdem::app
