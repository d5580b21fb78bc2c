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
//   growth_150, growth_550, growth_2000, growth_8000 (group: growth)
//          cost against N (issue 22 item 6): the bed's cached dense bed
//          stacked to N fibers in the same cylinder (stack_bed.hpp) and
//          pressed again to solid fraction 0.40 (cached), then 300 untimed
//          settle and 600 timed steps under the piston at 5 mm/s.
//          Not in the default run (the 8,000-fiber case takes minutes).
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
#include "stack_bed.hpp"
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
  // growth_* cases only.
  std::size_t fibers = 0;
  std::size_t peak_rss = 0;          // peak RSS of the stepping minus RSS before the simulation
  double fw_per_element = 0.0;       // all fiber-wall contacts per element
  double ends_per_element = 0.0;     // elements touching the floor or the piston, per element
  double rebuilds = 0.0;             // candidate-list rebuilds in the timed steps
  double ke_peak_settle = 0.0;       // kinetic energy (J): largest during the settle,
  double ke_settled = 0.0;           // at its end,
  double ke_end = 0.0;               // at the end of the timed steps
  // Node displacements over the timed steps (m): largest, 99.9th and 50th
  // percentile, and the height of the node that moved most over the bed height.
  double move_max = 0.0, move_999 = 0.0, move_50 = 0.0, move_max_height = 0.0;
};

// Heap bytes in use (glibc): the difference around the simulation's life is
// what it allocated, whatever memory earlier runs left in the heap.
std::size_t heap_bytes() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

// Resident set of the process (kB lines of /proc/self/status), in bytes.
std::size_t status_bytes(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.rfind(k, 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(k.size()))) * 1024;
  return 0;
}
// Returns freed heap to the system and restarts the peak-RSS count
// (VmHWM) from the current RSS (Linux: clear_refs 5); false when refused.
bool reset_peak_rss() {
  malloc_trim(0);
  std::ofstream o("/proc/self/clear_refs");
  o << "5";
  o.flush();
  return static_cast<bool>(o);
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
// The bed's two preparation stages (pour, densify): the dense bed's checkpoint.
fs::path prepare_dense_bed(const fs::path& cache) {
  const fs::path pour = prepare_stage(cache, "bed_pour", {});
  return prepare_stage(cache, "bed_densify", {"packing.from=\"" + pour.string() + "\""});
}

Measurement run_bed(const fs::path& cache, int threads, int steps, const std::string& shape) {
  const fs::path dense = prepare_dense_bed(cache);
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

// Cost growth (issue 22 item 6). The dense bed of the bed case is stacked
// to `count` fibers (stack_bed.hpp: copies 10 um apart, copy k turned by k
// golden angles about the axis so that no two interfaces repeat) and
// pressed again as the bed was (bed_densify.toml: piston from 1 mm above the
// top, with its numerical drag, to count/550 x 73.3 mm, i.e. the bed's solid
// fraction 0.400), so that the interfaces, released from the floor and
// piston they were pressed against, close and come to rest, and the loose
// top of the last, partial copy (up to 40 mm above the target) is closed.
// Faster and shorter than the bed's press (1 m/s instead of 0.2, held
// 0.02 s instead of 0.15): the 8,000-fiber press takes ~3,000 steps of
// 80,000 elements, about 10 min on this machine. Cached in
// cache/growth_<count>/ (remade when the dense bed, the densify scene or
// these constants change).
constexpr double kGrowthClearance = 1e-5;  // m between copies
const double kGrowthAngle = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));  // golden angle
constexpr double kGrowthPressSpeed = 1.0;  // m/s (the bed's press: 0.2)
constexpr double kGrowthHold = 0.02;        // s held at the target height (the bed's: 0.15)
constexpr int kGrowthSettle = 300, kGrowthSteps = 600;

std::string num17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

double growth_height(std::size_t count) { return 0.0733 * static_cast<double>(count) / 550.0; }

// The timed scene: bed_bench.toml with `count` fibers from the pressed
// stack, the piston where the press left it (as the bed case's 73.3 mm).
std::vector<std::string> growth_overrides(std::size_t count, const fs::path& from) {
  const std::string h = num17(growth_height(count));
  return {"packing.count=" + std::to_string(count), "packing.from=\"" + from.string() + "\"",
          "walls.2.point=[0, 0, " + h + "]"};
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

fs::path prepare_growth(const fs::path& cache, std::size_t count) {
  const fs::path dense = prepare_dense_bed(cache);
  const fs::path dir = cache / ("growth_" + std::to_string(count));
  const fs::path stacked = dir / "stacked.bin", press = dir / "press", ckpt = press / "checkpoint.bin";
  const fs::path densify = scene_dir() / "bed_densify.toml";
  const std::vector<std::string> press_set = {
      "packing.count=" + std::to_string(count), "packing.from=\"" + stacked.string() + "\"",
      "walls.2.motion.0.velocity=" + num17(-kGrowthPressSpeed),
      "walls.2.motion.0.until_position=" + num17(growth_height(count)),
      "walls.2.motion.1.duration=" + num17(kGrowthHold)};
  // The key names no absolute path: a prepared cache folder can be copied.
  std::string key = slurp(densify) + "\n";
  for (std::size_t k = 0; k < press_set.size(); ++k)
    key += (k == 1 ? std::string("packing.from=CACHE/growth_N/stacked.bin") : press_set[k]) + "\n";
  key += "clearance " + num17(kGrowthClearance) + ", angle " + num17(kGrowthAngle) + ", dense bed " +
         std::to_string(std::hash<std::string>{}(slurp(dense))) + "\n";
  if (fs::exists(ckpt) && fs::exists(dir / "made_from.txt") && slurp(dir / "made_from.txt") == key) {
    try {
      Simulation probe(load_scene(scene_dir() / "bed_bench.toml", growth_overrides(count, ckpt)));
      load_checkpoint(probe, ckpt, RestoreMode::packing);
      return ckpt;
    } catch (const CheckpointError& e) {
      std::fprintf(stderr, "bench: cached %s is stale (%s); making it again\n", ckpt.c_str(), e.what());
    }
  }
  const fs::path bench = scene_dir() / "bed_bench.toml";
  Simulation bed(load_scene(bench, {"packing.from=\"" + dense.string() + "\""}));
  load_checkpoint(bed, dense, RestoreMode::packing);
  const Scene& bs = bed.scene();
  const StackedBed st = stack_bed(bed.nodes().x, bed.bond_states(), static_cast<std::size_t>(bs.packing.nodes),
                                  bs.packing.radius, count, kGrowthClearance, kGrowthAngle);
  // A simulation of `count` fibers of the press scene holds the stacked
  // state; its checkpoint is the press stage's packing.
  fs::create_directories(dir);
  {
    std::vector<std::string> holder = press_set;
    holder[1] = "packing.from=\"" + dense.string() + "\"";  // load_scene wants an existing file
    Simulation out(load_scene(densify, holder));
    if (out.nodes().size() != st.x.size() || out.bond_states().size() != st.bonds.size())
      throw std::runtime_error("bench: the stacked bed does not match the scene of " + std::to_string(count) +
                               " fibers");
    out.nodes().x = st.x;
    out.bond_states() = st.bonds;
    save_checkpoint(out, stacked);
  }
  std::fprintf(stderr,
               "bench: preparing growth_%zu (once; cached in %s): %zu copies of the %zu-fiber bed, %.2f mm "
               "apart, pressed to %.2f mm\n",
               count, dir.c_str(), st.copies, bed.fibers().size(), 1e3 * st.shift, 1e3 * growth_height(count));
  const Scene press_scene = load_scene(densify, press_set);
  RunOptions opt;
  opt.out_dir = press;
  opt.force = true;
  opt.threads = 1;  // the machine may be shared: no spinning worker threads
  opt.progress = true;  // minutes for 8,000 fibers
  const RunSummary s = run_scene(press_scene, opt);
  if (s.status != RunStatus::success)
    throw std::runtime_error("bench: pressing growth_" + std::to_string(count) + " failed: " + s.message);
  write_file_atomic(dir / "made_from.txt", key);
  return ckpt;
}

double column(const Simulation& sim, const std::string& name) {
  const std::vector<std::string> cols = timeseries_columns(sim);
  const std::vector<double> vals = timeseries_values(sim);
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return vals[i];
  throw std::runtime_error("bench: no time-series column " + name);
}

Measurement run_growth(const fs::path& ckpt, std::size_t count, int threads) {
  const Scene scene = load_scene(scene_dir() / "bed_bench.toml", growth_overrides(count, ckpt));
  Measurement m;
  // Memory, the same way for every N: the heap the simulation holds after
  // the timed steps minus the heap before it was made (mallinfo2, as the bed
  // case), and the peak RSS of the stepping (settle + timed steps) minus the
  // RSS before the simulation was made (freed heap returned first).
  const bool rss = reset_peak_rss();
  const std::size_t rss0 = status_bytes("VmRSS");
  const std::size_t heap0 = heap_bytes();
  Simulation sim(scene);
  sim.set_threads(threads);
  start_fresh(sim);
  reset_peak_rss();  // the checkpoint's read buffers are not the engine's
  for (int i = 0; i < kGrowthSettle; ++i) {
    sim.step();
    if (i % 10 == 9) m.ke_peak_settle = std::max(m.ke_peak_settle, sim.energies().kinetic());
  }
  m.ke_settled = sim.energies().kinetic();
  const double rebuilds0 = column(sim, "neighbor_rebuilds");
  const std::vector<Vec3> x0 = sim.nodes().x;
  sim.phase_times() = {};
  const double c0 = process_cpu();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kGrowthSteps; ++i) sim.step();
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = process_cpu() - c0;
  {
    std::vector<double> d(x0.size());
    std::size_t arg = 0;
    for (std::size_t k = 0; k < d.size(); ++k) {
      d[k] = (sim.nodes().x[k] - x0[k]).norm();
      if (d[k] > d[arg]) arg = k;
    }
    m.move_max = d[arg];
    m.move_max_height = x0[arg].z() / growth_height(count);
    std::sort(d.begin(), d.end());
    m.move_999 = d[static_cast<std::size_t>(0.999 * static_cast<double>(d.size() - 1))];
    m.move_50 = d[d.size() / 2];
  }
  m.bytes = heap_bytes() - std::min(heap0, heap_bytes());
  const std::size_t hwm = status_bytes("VmHWM");
  m.peak_rss = rss ? hwm - std::min(rss0, hwm) : 0;
  m.fibers = sim.fibers().size();
  m.elements = sim.bond_count();
  const double ne = static_cast<double>(m.elements);
  const double items = static_cast<double>(kGrowthSteps) * ne;
  m.ns_per_item = m.wall * 1e9 / items;
  m.cpu_ns_per_item = cpu * 1e9 / items;
  m.phases = sim.phase_times();
  m.contacts_per_element = column(sim, "ff_contacts") / ne;
  m.fw_per_element = column(sim, "fw_contacts") / ne;
  m.rebuilds = column(sim, "neighbor_rebuilds") - rebuilds0;
  m.ke_end = sim.energies().kinetic();
  // Elements within reach of the floor (z = 0) or the piston: the share of
  // the bed that the two end walls touch, which falls as 1/N.
  const double piston = column(sim, "piston_position_m"), r = scene.packing.radius;
  std::size_t ends = 0;
  for (const FiberRange& f : sim.fibers())
    for (std::uint32_t k = 0; k + 1 < f.nodes; ++k) {
      const double z0 = sim.nodes().x[f.first_node + k].z(), z1 = sim.nodes().x[f.first_node + k + 1].z();
      if (std::min(z0, z1) < r || std::max(z0, z1) > piston - r) ++ends;
    }
  m.ends_per_element = static_cast<double>(ends) / ne;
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
              "bed_curved     the same bed and steps with contact.element_shape = \"curved\" (issue 17)\n"
              "growth_150     the bed's dense bed stacked to 150 fibers: cost against N (not in the default run)\n"
              "growth_550     ... 550 fibers (one copy, pressed again; 300 settle + 600 timed steps)\n"
              "growth_2000    ... 2,000 fibers\n"
              "growth_8000    ... 8,000 fibers\n"
              "growth         the four growth cases\n");
  return 0;
}

int cmd_bench(const std::vector<std::string>& names_in, const std::string& json, int reps,
              const std::string& cache_dir) {
  const std::vector<std::string> defaults = {"bonds", "bonds_search", "bonds_walls", "bed", "bed_curved"};
  const std::vector<std::string> growth = {"growth_150", "growth_550", "growth_2000", "growth_8000"};
  std::vector<std::string> all = defaults;
  all.insert(all.end(), growth.begin(), growth.end());
  std::vector<std::string> names;
  for (const auto& n : names_in) {
    if (n == "growth") {
      names.insert(names.end(), growth.begin(), growth.end());
      continue;
    }
    if (std::find(all.begin(), all.end(), n) == all.end()) {
      std::fprintf(stderr,
                   "error: unknown benchmark case '%s' (cases: bonds, bonds_search, bonds_walls, bed, bed_curved, "
                   "growth_150, growth_550, growth_2000, growth_8000, growth)\n",
                   n.c_str());
      return 2;
    }
    names.push_back(n);
  }
  if (names.empty()) names = defaults;  // the growth cases only when asked for
  // Absolute: packing.from is resolved against the scene file's folder.
  const fs::path cache = fs::absolute(cache_dir.empty() ? fs::path("out/bench") : fs::path(cache_dir));
  nlohmann::json j;
  j["cases"] = nlohmann::json::array();
  j["machine"] = {{"cores", omp_get_num_procs()}};
  for (const auto& name : all) {
    if (std::find(names.begin(), names.end(), name) == names.end()) continue;
    const bool grow = name.rfind("growth_", 0) == 0;
    const std::size_t count = grow ? std::stoul(name.substr(7)) : 0;
    const fs::path grow_ckpt = grow ? prepare_growth(cache, count) : fs::path();
    std::vector<double> medians;
    for (int threads : {1, 2}) {
      std::vector<Measurement> v;
      for (int r = 0; r < reps; ++r)
        v.push_back(name == "bonds"          ? run_bonds(threads)
                    : name == "bonds_search" ? run_bonds(threads, bonds_search_scene)
                    : name == "bonds_walls"  ? run_bonds(threads, bonds_walls_scene)
                    : name == "bed"          ? run_bed(cache, threads, 1500, "straight")
                    : grow                   ? run_growth(grow_ckpt, count, threads)
                                             : run_bed(cache, threads, 1500, "curved"));
      std::sort(v.begin(), v.end(),
                [](const Measurement& a, const Measurement& b) { return a.ns_per_item < b.ns_per_item; });
      const Measurement& med = v[v.size() / 2];
      medians.push_back(med.ns_per_item);
      const bool bed = name == "bed" || name == "bed_curved" || grow;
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
      const double ne = static_cast<double>(med.elements);
      if (grow)
        std::printf("        %zu fibers, %zu elements; peak RSS %.0f B per element; %.3f wall contacts per "
                    "element (%.3f of the elements at the floor or piston); %.0f rebuilds in %d steps; "
                    "kinetic energy %.3g J (settle peak), %.3g J (settled), %.3g J (end)\n",
                    med.fibers, med.elements, static_cast<double>(med.peak_rss) / ne, med.fw_per_element,
                    med.ends_per_element, med.rebuilds, kGrowthSteps, med.ke_peak_settle, med.ke_settled,
                    med.ke_end);
      if (grow)
        std::printf("        node travel in the timed steps: max %.3g mm (at %.2f of the bed height), "
                    "99.9th percentile %.3g mm, median %.3g mm\n",
                    1e3 * med.move_max, med.move_max_height, 1e3 * med.move_999, 1e3 * med.move_50);
      nlohmann::json c = {{"name", name},
                          {"threads", threads},
                          {"repetitions", reps},
                          {"min", v.front().ns_per_item},
                          {"max", v.back().ns_per_item},
                          {"cpu_ns_per_item", med.cpu_ns_per_item},
                          {"phase_share", phases_json(p)}};
      c[bed ? "ns_per_element_step" : "ns_per_node_step"] = med.ns_per_item;
      if (grow) {
        c["description"] = "the bed's dense bed stacked to " + std::to_string(count) +
                           " fibers x 11 nodes in the 80 mm cell, piston on top at 5 mm/s, dt 6 us, " +
                           std::to_string(kGrowthSettle) + " settle + " + std::to_string(kGrowthSteps) +
                           " timed steps";
        c["fibers"] = med.fibers;
        c["elements"] = med.elements;
        c["ff_contacts_per_element"] = med.contacts_per_element;
        c["bytes_per_element"] = static_cast<double>(med.bytes) / ne;
        c["peak_rss_bytes_per_element"] = static_cast<double>(med.peak_rss) / ne;
        c["fw_contacts_per_element"] = med.fw_per_element;
        c["floor_piston_elements_per_element"] = med.ends_per_element;
        c["neighbor_rebuilds"] = med.rebuilds;
        c["steps"] = kGrowthSteps;
        c["node_travel_m"] = {{"max", med.move_max},
                              {"max_at_height_fraction", med.move_max_height},
                              {"p99_9", med.move_999},
                              {"median", med.move_50}};
        c["kinetic_energy_J"] = {{"settle_peak", med.ke_peak_settle},
                                 {"settled", med.ke_settled},
                                 {"end", med.ke_end}};
      } else if (bed) {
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
