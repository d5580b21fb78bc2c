// Readers of the scene file's sections. Rules are stated in the messages and
// in docs/scene-format.md.
#include <cmath>
#include <limits>
#include <sstream>

#include "io/scene_sections.hpp"

#include <filesystem>
#include <stdexcept>

#include "model/packing.hpp"
#include "fiberdem/model/quality.hpp"

namespace fiberdem::io {
namespace {

std::string idx_path(const char* name, std::size_t i) {
  return std::string(name) + "[" + std::to_string(i) + "]";
}

template <class F>
void for_each_table(const TableReader& parent, const char* key, F&& f) {
  const toml::array* a = parent.array(key);
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    if (!t) parent.fail(key, "must be an array of tables ([[" + std::string(key) + "]])");
    TableReader r(*t, idx_path(key, i), parent.file());
    f(r, i);
  }
}

int material_index(const TableReader& r, const Scene& scene) {
  if (!r.has("material")) {
    r.require(scene.materials.size() == 1, "material",
              "is required when the scene defines several materials");
    return 0;
  }
  const std::string name = r.string("material", "");
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].name == name) return static_cast<int>(i);
  std::vector<std::string> names;
  for (const auto& m : scene.materials) names.push_back(m.name);
  const std::string near = nearest_key(name, names);
  r.fail("material", "no material of that name" +
                         (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
}

void normalize_if_valid(Eigen::Vector3d& v) {
  if (v.allFinite() && v.norm() > 0.0) v.normalize();
}

}  // namespace

void read_simulation(const TableReader& top, Scene& s) {
  if (const toml::table* t = top.table("simulation")) {
    TableReader r(*t, "simulation", top.file());
    r.allow({"dt", "duration", "gravity", "global_damping", "allow_unstable_dt", "node_inertia",
             "threads", "threads_adaptive", "seed", "quality"});
    r.reject_unknown();
    if (r.has("quality")) {
      s.quality = r.string("quality", "");
      std::string names;
      for (const auto& q : quality_presets()) names += std::string(names.empty() ? "" : ", ") + "\"" + q.name + "\"";
      const QualityPreset* q = find_quality_preset(s.quality);
      r.require(q != nullptr, "quality", "must be one of " + names + " (docs/tradeoffs.md)");
      if (!r.has("dt")) {
        s.dt = q->dt;
        s.dt_from_quality = true;
      }
    }
    s.dt = r.number("dt", s.dt);
    s.duration = r.number("duration", s.duration);
    s.gravity = r.vec3("gravity", s.gravity);
    s.global_damping = r.number("global_damping", 0.0);
    s.allow_unstable_dt = r.boolean("allow_unstable_dt", false);
    const std::string inertia = r.string("node_inertia", "rod");
    r.require(inertia == "rod" || inertia == "sphere", "node_inertia",
              "must be \"rod\" or \"sphere\"");
    s.node_inertia = inertia == "rod" ? NodeInertia::rod : NodeInertia::sphere;
    s.threads = r.integer("threads", 1);
    s.threads_adaptive = r.boolean("threads_adaptive", true);
    // 64-bit: any seed in [0, 2^63 - 1] (validate() cannot see a negative one).
    const std::int64_t seed = r.integer64("seed", 1);
    r.require(seed >= 0, "seed", "must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (const toml::table* t = top.table("stop")) {
    TableReader r(*t, "stop", top.file());
    r.allow({"kinetic_energy_below", "max_force_below", "min_time", "check_interval"});
    r.reject_unknown();
    s.stop.kinetic_energy_below = r.number("kinetic_energy_below", 0.0);
    s.stop.max_force_below = r.number("max_force_below", 0.0);
    s.stop.min_time = r.number("min_time", 0.0);
    s.stop.check_interval = r.integer("check_interval", 1000);
    r.require(s.stop.check_interval >= 1, "check_interval", "must be >= 1 (steps)");
  }
  if (const toml::table* t = top.table("output")) {
    TableReader r(*t, "output", top.file());
    r.allow({"interval", "vtk_interval", "checkpoint_interval", "vtk", "force_sample_interval",
             "force_sample_phi_min", "force_sample_phi_max", "vtk_format", "vtk_contacts", "dir"});
    r.reject_unknown();
    s.output.interval = r.number("interval", 0.0);
    s.output.vtk_interval = r.number("vtk_interval", 0.0);
    s.output.checkpoint_interval = r.number("checkpoint_interval", 0.0);
    s.output.vtk = r.boolean("vtk", true);
    s.output.force_sample_interval = r.number("force_sample_interval", 0.0);
    s.output.force_sample_phi_min = r.number("force_sample_phi_min", 0.2);
    s.output.force_sample_phi_max = r.number("force_sample_phi_max", 0.55);
    const std::string vf = r.string("vtk_format", "ascii");
    const auto vfe = contact::enum_from_string<VtkFormat>(vtk_format_names, vf);
    r.require(vfe.has_value(), "vtk_format", "must be \"ascii\" or \"binary\"");
    s.output.vtk_format = *vfe;
    s.output.vtk_contacts = r.boolean("vtk_contacts", false);
    s.output.dir = r.string("dir", "");
    r.require(!r.has("dir") || !s.output.dir.empty(), "dir", "must not be empty (omit it for out/<scene name>)");
  }
}

void read_materials(const TableReader& top, Scene& s) {
  for_each_table(top, "materials", [&](TableReader& r, std::size_t i) {
    r.allow({"name", "density", "youngs", "bond_youngs", "poisson", "bond_damping",
             "contact_damping", "damping_length", "shear_coefficient"});
    r.reject_unknown();
    Material m;
    m.name = r.string("name", "material" + std::to_string(i));
    m.density = r.number("density", m.density);
    m.youngs = r.number("youngs", m.youngs);
    m.bond_youngs = r.number("bond_youngs", m.youngs);
    m.poisson = r.number("poisson", m.poisson);
    m.bond_damping = r.number("bond_damping", 0.0);
    m.contact_damping = r.number("contact_damping", 0.0);
    m.damping_length = r.number("damping_length", 0.0);
    m.shear_coefficient = r.number("shear_coefficient", 1.0);
    for (const auto& o : s.materials)
      r.require(o.name != m.name, "name", "duplicates an earlier material name");
    s.materials.push_back(m);
  });
  if (s.materials.empty()) s.materials.push_back(Material{"default"});
}

void read_fibers(const TableReader& top, Scene& s) {
  for_each_table(top, "fibers", [&](TableReader& r, std::size_t) {
    r.allow({"material", "start", "direction", "length", "radius", "nodes", "velocity",
             "angular_velocity", "node_velocities", "node_angular_velocities"});
    r.reject_unknown();
    FiberSpec f;
    f.material = material_index(r, s);
    f.start = r.vec3("start", f.start);
    f.direction = r.vec3("direction", f.direction);
    normalize_if_valid(f.direction);  // Scene::validate() reports a zero or non-finite one
    f.radius = r.number("radius", f.radius);
    f.length = r.number("length", f.length);
    f.nodes = r.integer("nodes", f.nodes);
    read_initial_motion(r, f);
    s.fibers.push_back(f);
  });
}

void read_constraints(const TableReader& top, Scene& s) {
  for_each_table(top, "fixed", [&](TableReader& r, std::size_t) {
    r.allow({"fiber", "node", "translation", "rotation"});
    r.reject_unknown();
    FixedNode fx;
    fx.fiber = r.integer("fiber", 0);
    fx.node = r.integer("node", 0);
    fx.translation = r.boolean("translation", true);
    fx.rotation = r.boolean("rotation", true);
    // File rule (code may fix a moving fiber's node): a fixed node starts at rest.
    if (fx.fiber >= 0 && static_cast<std::size_t>(fx.fiber) < s.fibers.size()) {
      const int n = s.fibers[static_cast<std::size_t>(fx.fiber)].nodes;
      if (fx.node >= -n && fx.node < n) check_fixed_at_rest(r, s, fx);
    }
    s.fixed.push_back(fx);
  });
  for_each_table(top, "loads", [&](TableReader& r, std::size_t) {
    r.allow({"fiber", "node", "force", "moment", "ramp_time"});
    r.reject_unknown();
    NodeLoad ld;
    ld.fiber = r.integer("fiber", 0);
    ld.node = r.integer("node", -1);
    ld.force = r.vec3("force", ld.force);
    ld.moment = r.vec3("moment", ld.moment);
    ld.ramp_time = r.number("ramp_time", 0.0);
    s.loads.push_back(ld);
  });
}

void read_contact_and_walls(const TableReader& top, Scene& s) {
  if (const toml::table* t = top.table("contact")) {
    TableReader r(*t, "contact", top.file());
    r.allow({"fiber_fiber", "normal_model", "tangential_model", "kappa", "alpha", "mu_ff",
             "mu_fw", "skin", "max_overlap_ratio", "history_across_joints", "tangential_unload_scaling",
             "element_shape", "local_compliance", "parallel_line_energy"});
    r.reject_unknown();
    auto& c = s.contact;
    c.fiber_fiber = r.boolean("fiber_fiber", true);
    const std::string nm = r.string("normal_model", "geometry-dependent");
    const auto nme = contact::enum_from_string<contact::NormalModel>(contact::normal_model_names, nm);
    r.require(nme.has_value(), "normal_model", "must be \"geometry-dependent\" or \"simplified\"");
    c.normal.model = *nme;
    const std::string tm = r.string("tangential_model", "mindlin");
    const auto tme =
        contact::enum_from_string<contact::TangentialModel>(contact::tangential_model_names, tm);
    r.require(tme.has_value(), "tangential_model", "must be \"mindlin\" or \"coulomb\"");
    c.tangential = *tme;
    c.normal.kappa = r.number("kappa", c.normal.kappa);
    c.normal.alpha = r.number("alpha", c.normal.alpha);
    c.mu_ff = r.number("mu_ff", c.mu_ff);
    c.mu_fw = r.number("mu_fw", c.mu_fw);
    c.skin = r.number("skin", 0.0);
    c.max_overlap_ratio = r.number("max_overlap_ratio", c.max_overlap_ratio);
    c.history_across_joints = r.boolean("history_across_joints", c.history_across_joints);
    c.tangential_unload_scaling = r.boolean("tangential_unload_scaling", c.tangential_unload_scaling);
    const std::string shape = r.string("element_shape", "straight");
    r.require(shape == "straight" || shape == "curved", "element_shape",
              "must be \"straight\" or \"curved\"");
    c.curved_elements = shape == "curved";
    c.local_compliance = r.boolean("local_compliance", c.local_compliance);
    c.parallel_line_energy = r.boolean("parallel_line_energy", c.parallel_line_energy);
  }
  for_each_table(top, "walls", [&](TableReader& r, std::size_t i) {
    r.allow({"name", "type", "point", "normal", "axis", "radius", "youngs", "poisson", "friction",
             "travel_axis", "motion", "cycles", "start_gap"});
    r.reject_unknown();
    Wall w;
    w.name = r.string("name", "wall" + std::to_string(i));
    const std::string type = r.string("type", "plane");
    r.require(type == "plane" || type == "cylinder", "type", "must be \"plane\" or \"cylinder\"");
    w.kind = type == "plane" ? Wall::Kind::plane : Wall::Kind::cylinder;
    w.point = r.vec3("point", w.point);
    if (w.kind == Wall::Kind::plane) {
      w.normal = r.vec3("normal", w.normal);
    } else {
      w.normal = r.vec3("axis", w.normal);
      w.radius = r.number_required("radius");
    }
    normalize_if_valid(w.normal);
    w.youngs = r.number("youngs", w.youngs);
    w.poisson = r.number("poisson", w.poisson);
    if (r.has("friction")) {
      w.friction = r.number("friction", 0.0);
    }
    if (r.has("start_gap")) {
      w.start_gap = r.number("start_gap", 0.0);
    }
    w.travel_axis = r.vec3("travel_axis", w.travel_axis);
    normalize_if_valid(w.travel_axis);
    for_each_table(r, "motion", [&](TableReader& m, std::size_t) {
      m.allow({"velocity", "duration", "until_position", "until_force"});
      m.reject_unknown();
      MotionSegment seg;
      seg.velocity = m.number("velocity", 0.0);
      seg.duration = m.number("duration", 0.0);
      if (m.has("until_position")) seg.until_position = m.number("until_position", 0.0);
      if (m.has("until_force")) {
        seg.until_force = m.number("until_force", 0.0);
      }
      // File rule (code may hold a wall with no limit): every segment ends.
      m.require(seg.duration > 0.0 || seg.until_position || seg.until_force, "duration",
                "a motion segment needs duration, until_position or until_force");
      w.motion.push_back(seg);
    });
    if (const toml::table* ct = r.table("cycles")) {
      TableReader c(*ct, r.key_path("cycles"), top.file());
      c.allow({"count", "speed", "lower", "upper", "force_limit", "unload_from", "hold"});
      c.reject_unknown();
      const int count = c.integer("count", 1);
      // Bounded before the cycles are expanded into motion segments.
      c.require(count >= 1 && count <= kMaxCycles, "count",
                "must lie in [1, " + std::to_string(kMaxCycles) + "] (" + std::to_string(count) +
                    " cycles would be " + std::to_string(3.0 * count * sizeof(MotionSegment) / 1e9) +
                    " GB of motion segments)");
      const double speed = c.number_required("speed");
      c.require(speed > 0.0 && std::isfinite(speed), "speed", "must be finite and > 0 (m/s)");
      // Without `upper` the wall returns to where it started (start_gap or point).
      const bool to_start = !c.has("upper");
      const double upper = to_start ? std::numeric_limits<double>::infinity() : c.number("upper", 0.0);
      c.require(to_start || std::isfinite(upper), "upper", "must be finite (m); leave it out to return to the start");
      w.cycles_return_to_start = to_start;
      std::vector<double> lowers = c.number_list("unload_from");
      if (lowers.empty()) lowers.assign(static_cast<std::size_t>(count), c.number_required("lower"));
      c.require(lowers.size() == static_cast<std::size_t>(count), "unload_from",
                "must list one position per cycle (count = " + std::to_string(count) + ")");
      for (double lo : lowers)
        c.require(std::isfinite(lo), c.has("unload_from") ? "unload_from" : "lower", "must be finite (m)");
      for (double lo : lowers) c.require(lo < upper, "unload_from", "each lower position must be below upper");
      const double flimit = c.number("force_limit", 0.0);
      c.require(std::isfinite(flimit) && flimit >= 0.0, "force_limit", "must be finite and >= 0 (N; 0: none)");
      const double hold = c.number("hold", 0.0);
      c.require(std::isfinite(hold) && hold >= 0.0, "hold", "must be finite and >= 0 (s)");
      for (double lo : lowers) {
        MotionSegment down;
        down.velocity = -speed;
        down.until_position = lo;
        if (flimit > 0.0) down.until_force = flimit;
        w.motion.push_back(down);
        if (hold > 0.0) w.motion.push_back(MotionSegment{0.0, hold, {}, {}});
        MotionSegment up;
        up.velocity = speed;
        up.until_position = upper;
        w.motion.push_back(up);
      }
    }
    r.require(w.motion.empty() || w.kind == Wall::Kind::plane, "motion",
              "only plane walls can move");
    s.walls.push_back(w);
  });
}

void read_packing(const TableReader& top, Scene& s) {
  const toml::table* t = top.table("packing");
  if (!t) return;
  TableReader r(*t, "packing", top.file());
  r.allow({"count", "batch", "material", "length", "radius", "nodes", "column_fraction",
           "max_tilt_deg", "gap", "bottom", "container_radius", "from", "from_scene", "seed",
           "resample"});
  r.reject_unknown();
  PackingSpec& p = s.packing;
  p.enabled = true;
  p.count = r.integer("count", p.count);
  r.require(p.count >= 1, "count", "must be >= 1");
  p.batch = r.integer("batch", p.batch);
  p.material = material_index(r, s);
  p.radius = r.number("radius", p.radius);
  p.length = r.number("length", p.length);
  p.nodes = r.integer("nodes", p.nodes);
  p.column_fraction = r.number("column_fraction", p.column_fraction);
  p.max_tilt_deg = r.number("max_tilt_deg", p.max_tilt_deg);
  p.gap = r.number("gap", p.gap);
  // Container from the walls unless given.
  for (const auto& w : s.walls) {
    if (w.kind == Wall::Kind::cylinder) p.container_radius = w.radius;
    if (w.kind == Wall::Kind::plane && w.normal.z() > 0.5) p.bottom = w.point.z();
  }
  p.bottom = r.number("bottom", p.bottom);
  p.container_radius = r.number("container_radius", p.container_radius);
  p.from = r.string("from", "");
  if (!r.has("from") && r.has("from_scene")) {  // an explicit from (even "") wins
    // The pour scene's checkpoint where `fiberdem run POUR` (no --out) writes
    // it from the same working directory: its default output folder.
    namespace fs = std::filesystem;
    fs::path pour(r.string("from_scene", ""));
    if (pour.is_relative()) pour = fs::path(top.file()).parent_path() / pour;
    pour = pour.lexically_normal();
    r.require(fs::is_regular_file(pour), "from_scene", "no such scene file (" + pour.string() + ")");
    const fs::path ck = fs::absolute(default_output_dir_of(pour) / "checkpoint.bin").lexically_normal();
    r.require(fs::exists(ck), "from_scene",
              "no checkpoint " + ck.string() + ": run `fiberdem run " + pour.string() +
                  "` first, from this working directory");
    p.from = ck.string();
  }
  p.resample = r.boolean("resample", false);
  r.require(!p.resample || !p.from.empty(), "resample",
            "resamples a packing checkpoint: needs packing.from or packing.from_scene");
  if (!p.from.empty()) {
    namespace fs = std::filesystem;
    fs::path f(p.from);
    if (f.is_relative()) f = fs::path(top.file()).parent_path() / f;
    p.from = f.lexically_normal().string();
    r.require(fs::exists(f), "from", "no such checkpoint file (run the packing scene first)");
    // The checkpoint's state replaces the fibers and starts them at rest.
    for (std::size_t i = 0; i < s.fibers.size(); ++i)
      r.require(
          !s.fibers[i].has_initial_motion(), "from",
          "fibers[" + std::to_string(i) +
              "] has an initial velocity, but a packing checkpoint starts every fiber at rest");
  }
}

void place_packing(const TableReader& top, Scene& s) {
  const toml::table* t = top.table("packing");
  if (!t) return;
  TableReader r(*t, "packing", top.file());
  const PackingSpec& p = s.packing;
  const std::int64_t seed = r.integer64("seed", static_cast<std::int64_t>(s.seed & INT64_MAX));
  r.require(seed >= 0, "seed", "must be >= 0");
  try {
    auto fibers = place_fibers(p, static_cast<std::uint64_t>(seed));
    s.fibers.insert(s.fibers.end(), fibers.begin(), fibers.end());
  } catch (const std::runtime_error& e) {
    r.fail("count", e.what());
  }
}

}  // namespace fiberdem::io
