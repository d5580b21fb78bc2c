// Scene::validate(): every rule a scene must satisfy, whoever built it (the
// TOML reader, calibration, verification, benchmarks). The rules are listed
// in docs/scene-format.md ("Validation"); the messages state them.
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <string>

#include "fiberdem/model/scene.hpp"

namespace fiberdem {
namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
// A derived count (steps), to 4 significant digits.
std::string approx(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 4);
  return std::string(buf, r.ptr);
}
std::string vec(const Eigen::Vector3d& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < 3; ++i) out.append(i ? ", " : "").append(num(v[i]));
  return out.append("]");
}
std::string gb(double bytes) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1e9);
  return buf;
}

// Collects the first broken rule; later checks are skipped once one failed.
class Rules {
 public:
  bool ok() const { return !issue_; }
  std::optional<SceneIssue> result() { return std::move(issue_); }
  void fail(const std::string& key, std::string value, const std::string& rule) {
    if (!issue_) issue_ = SceneIssue{key, std::move(value), rule};
  }
  // A finite number satisfying `in_range`.
  void number(const std::string& key, double v, bool in_range, const std::string& rule) {
    if (!ok()) return;
    if (!std::isfinite(v)) fail(key, num(v), "must be finite; " + rule);
    else if (!in_range) fail(key, num(v), rule);
  }
  void positive(const std::string& key, double v, const char* unit) {
    number(key, v, v > 0.0, std::string("must be > 0") + unit);
  }
  void non_negative(const std::string& key, double v, const char* unit) {
    number(key, v, v >= 0.0, std::string("must be >= 0") + unit);
  }
  void finite_vec(const std::string& key, const Eigen::Vector3d& v, const char* unit) {
    if (ok() && !v.allFinite()) fail(key, vec(v), std::string("every component must be finite") + unit);
  }
  void nonzero_vec(const std::string& key, const Eigen::Vector3d& v) {
    finite_vec(key, v, "");
    if (ok() && !(v.norm() > 0.0)) fail(key, vec(v), "must be a non-zero vector");
  }
  void integer(const std::string& key, std::int64_t v, std::int64_t lo, std::int64_t hi, const std::string& rule) {
    if (ok() && (v < lo || v > hi)) fail(key, std::to_string(v), rule);
  }
  // An interval in seconds turned into steps by the runner (llround(t / dt)).
  void interval(const std::string& key, double t, double dt) {
    non_negative(key, t, " (s)");
    if (ok() && dt > 0.0 && t / dt > kMaxSteps)
      fail(key, num(t),
           "is " + approx(t / dt) + " time steps of dt = " + num(dt) + " s; at most " + num(kMaxSteps) +
               " (use 0 for the end of the run only)");
  }

 private:
  std::optional<SceneIssue> issue_;
};

std::string at(const char* name, std::size_t i) { return std::string(name) + "[" + std::to_string(i) + "]"; }

void check_motion(Rules& r, const std::string& w, const Wall& wall) {
  for (std::size_t k = 0; k < wall.motion.size() && r.ok(); ++k) {
    const MotionSegment& m = wall.motion[k];
    const std::string p = w + ".motion[" + std::to_string(k) + "]";
    r.number(p + ".velocity", m.velocity, true, "(m/s)");
    r.non_negative(p + ".duration", m.duration, " (s)");
    // A cycle without `upper` goes back to its start: +inf is its "never".
    if (m.until_position && !(wall.cycles_return_to_start && std::isinf(*m.until_position) && *m.until_position > 0.0))
      r.number(p + ".until_position", *m.until_position, true, "(m)");
    if (m.until_force) r.positive(p + ".until_force", *m.until_force, " (N)");
    if (r.ok() && m.until_position && m.velocity == 0.0)
      r.fail(p + ".velocity", num(m.velocity), "must be non-zero with until_position");
  }
  if (r.ok() && !wall.motion.empty() && wall.kind != Wall::Kind::plane)
    r.fail(w + ".motion", "", "only plane walls can move");
}

}  // namespace

double memory_estimate_bytes(double nodes, double bonds) {
  // Per node 7 Vec3 + 4 doubles + id; per bond state, loads and parameters
  // (as `fiberdem check` prints), plus contact candidates.
  return nodes * (7 * 24 + 4 * 8 + 4) + bonds * (3 * 24 + 8 + 3 * 24 + 8) + bonds * 2.0 * 200.0;
}

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 64e9;
}

namespace {

// The rules of Scene::validate(), a section of the scene file each, in the
// order they are checked (the first broken rule is the one reported).
void check_run_keys(Rules& r, const Scene& s) {
  // [simulation]
  r.positive("simulation.dt", s.dt, " (s)");
  r.non_negative("simulation.duration", s.duration, " (s)");
  if (r.ok() && s.duration / s.dt > kMaxSteps)
    r.fail("simulation.duration", num(s.duration),
           "is " + approx(s.duration / s.dt) + " time steps of dt = " + num(s.dt) + " s; at most " +
               num(kMaxSteps));
  r.finite_vec("simulation.gravity", s.gravity, " (m/s^2)");
  r.non_negative("simulation.global_damping", s.global_damping, " (1/s)");
  r.integer("simulation.threads", s.threads, 1, 1024, "must be >= 1 (and <= 1024)");
  // [stop]
  r.non_negative("stop.kinetic_energy_below", s.stop.kinetic_energy_below, " (J)");
  r.non_negative("stop.max_force_below", s.stop.max_force_below, " (N)");
  r.non_negative("stop.min_time", s.stop.min_time, " (s)");
  // 0 checks every step in code (the engine takes max(1, .)); files need >= 1.
  r.integer("stop.check_interval", s.stop.check_interval, 0, INT32_MAX, "must be >= 0 (steps)");
  // [output]
  r.interval("output.interval", s.output.interval, s.dt);
  r.interval("output.vtk_interval", s.output.vtk_interval, s.dt);
  r.interval("output.checkpoint_interval", s.output.checkpoint_interval, s.dt);
  r.interval("output.force_sample_interval", s.output.force_sample_interval, s.dt);
  r.number("output.force_sample_phi_min", s.output.force_sample_phi_min, true, "(solid fraction)");
  r.number("output.force_sample_phi_max", s.output.force_sample_phi_max,
           s.output.force_sample_phi_max > s.output.force_sample_phi_min,
           "must exceed force_sample_phi_min");
}

void check_materials(Rules& r, const Scene& s) {
  // [[materials]]
  for (std::size_t i = 0; i < s.materials.size() && r.ok(); ++i) {
    const Material& m = s.materials[i];
    const std::string p = at("materials", i);
    r.positive(p + ".density", m.density, " (kg/m^3)");
    r.positive(p + ".youngs", m.youngs, " (Pa)");
    r.positive(p + ".bond_youngs", m.bond_youngs, " (Pa)");
    r.number(p + ".poisson", m.poisson, m.poisson > -1.0 && m.poisson < 0.5, "must lie in (-1, 0.5)");
    r.non_negative(p + ".bond_damping", m.bond_damping, "");
    r.number(p + ".contact_damping", m.contact_damping, m.contact_damping >= 0.0 && m.contact_damping < 1.0,
             "must lie in [0, 1)");
    r.number(p + ".damping_length", m.damping_length, m.damping_length >= 0.0,
             "must be >= 0 (m; 0 = the paper's element-length damping)");
    r.number(p + ".shear_coefficient", m.shear_coefficient,
             m.shear_coefficient > 0.0 && m.shear_coefficient <= 2.0,
             "must lie in (0, 2] (kappa_s of Eq. 4; 1 = the paper's, 0.886 = a round section's)");
    for (std::size_t j = 0; j < i && r.ok(); ++j)
      if (s.materials[j].name == m.name)
        r.fail(p + ".name", "\"" + m.name + "\"", "duplicates an earlier material name");
  }
}

// Adds the fibers' nodes and bonds to the totals (the memory estimate).
void check_fibers(Rules& r, const Scene& s, double& nodes_total, double& bonds_total) {
  // [[fibers]]
  for (std::size_t i = 0; i < s.fibers.size() && r.ok(); ++i) {
    const FiberSpec& f = s.fibers[i];
    const std::string p = at("fibers", i);
    r.integer(p + ".material", f.material, 0, static_cast<std::int64_t>(s.materials.size()) - 1,
              "must index a material (0.." + std::to_string(s.materials.size() - 1) + ")");
    r.finite_vec(p + ".start", f.start, " (m)");
    r.nonzero_vec(p + ".direction", f.direction);
    r.positive(p + ".radius", f.radius, " (m)");
    r.number(p + ".length", f.length, f.length > 2.0 * f.radius, "must exceed the diameter 2 r (L is tip to tip, m)");
    r.integer(p + ".nodes", f.nodes, 2, INT32_MAX, "must be >= 2");
    nodes_total += f.nodes;
    bonds_total += f.nodes - 1;
    if (r.ok() && !f.positions.empty() && f.positions.size() != static_cast<std::size_t>(f.nodes))
      r.fail(p + ".positions", "", "must hold one position per node: " + std::to_string(f.nodes) + ", got " +
                                       std::to_string(f.positions.size()));
    for (std::size_t k = 0; k < f.positions.size() && r.ok(); ++k)
      r.finite_vec(p + ".positions[" + std::to_string(k) + "]", f.positions[k], " (m)");
    r.finite_vec(p + ".velocity", f.velocity, " (m/s)");
    r.finite_vec(p + ".angular_velocity", f.angular_velocity, " (rad/s)");
    const auto per_node = [&](const char* key, const std::vector<Eigen::Vector3d>& v, const char* unit) {
      if (!r.ok() || v.empty()) return;
      if (v.size() != static_cast<std::size_t>(f.nodes))
        r.fail(p + "." + key, "", "must have one [x, y, z] per node: " + std::to_string(f.nodes) +
                                      " (nodes), got " + std::to_string(v.size()));
      for (std::size_t k = 0; k < v.size() && r.ok(); ++k)
        if (!v[k].allFinite())
          r.fail(p + "." + key, "", "entry " + std::to_string(k) + " must be finite (" + unit + ")");
    };
    per_node("node_velocities", f.node_velocities, "m/s");
    per_node("node_angular_velocities", f.node_angular_velocities, "rad/s");
  }
}

void check_fixed_and_loads(Rules& r, const Scene& s) {
  // [[fixed]], [[loads]]
  const auto fiber_node = [&](const std::string& p, int fiber, int node) {
    r.integer(p + ".fiber", fiber, 0, static_cast<std::int64_t>(s.fibers.size()) - 1,
              s.fibers.empty()
                  ? std::string("must index a fiber, but the scene has none")
                  : "must index a fiber (0.." + std::to_string(s.fibers.size() - 1) + ")");
    if (!r.ok()) return;
    const int n = s.fibers[static_cast<std::size_t>(fiber)].nodes;
    r.integer(p + ".node", node, -n, n - 1,
              "must index a node of the fiber (0.." + std::to_string(n - 1) + ", or -1 for the last)");
  };
  for (std::size_t i = 0; i < s.fixed.size() && r.ok(); ++i) {
    const FixedNode& fx = s.fixed[i];
    const std::string p = at("fixed", i);
    fiber_node(p, fx.fiber, fx.node);
    if (!r.ok()) break;
  }
  for (std::size_t i = 0; i < s.loads.size() && r.ok(); ++i) {
    const NodeLoad& ld = s.loads[i];
    const std::string p = at("loads", i);
    fiber_node(p, ld.fiber, ld.node);
    r.finite_vec(p + ".force", ld.force, " (N)");
    r.finite_vec(p + ".moment", ld.moment, " (N m)");
    r.non_negative(p + ".ramp_time", ld.ramp_time, " (s)");
  }
}

void check_contact_and_walls(Rules& r, const Scene& s) {
  // [contact]
  r.positive("contact.kappa", s.contact.normal.kappa, "");
  r.positive("contact.alpha", s.contact.normal.alpha, "");
  r.non_negative("contact.mu_ff", s.contact.mu_ff, "");
  r.non_negative("contact.mu_fw", s.contact.mu_fw, "");
  r.non_negative("contact.skin", s.contact.skin, " (m)");
  r.positive("contact.max_overlap_ratio", s.contact.max_overlap_ratio, "");
  // [[walls]]
  for (std::size_t i = 0; i < s.walls.size() && r.ok(); ++i) {
    const Wall& w = s.walls[i];
    const std::string p = at("walls", i);
    r.finite_vec(p + ".point", w.point, " (m)");
    r.nonzero_vec(p + (w.kind == Wall::Kind::plane ? ".normal" : ".axis"), w.normal);
    if (w.kind == Wall::Kind::cylinder) r.positive(p + ".radius", w.radius, " (m)");
    r.positive(p + ".youngs", w.youngs, " (Pa)");
    r.number(p + ".poisson", w.poisson, w.poisson > -1.0 && w.poisson < 0.5, "must lie in (-1, 0.5)");
    if (w.friction) r.non_negative(p + ".friction", *w.friction, "");
    if (w.start_gap) r.non_negative(p + ".start_gap", *w.start_gap, " (m)");
    r.nonzero_vec(p + ".travel_axis", w.travel_axis);
    check_motion(r, p, w);
  }
}

void check_packing(Rules& r, const Scene& s, double& nodes_total, double& bonds_total) {
  // [packing]
  if (s.packing.enabled && r.ok()) {
    const PackingSpec& k = s.packing;
    r.integer("packing.count", k.count, 1, kMaxPackingCount,
              "must lie in [1, " + std::to_string(kMaxPackingCount) + "] (the placement is quadratic in count)");
    r.integer("packing.batch", k.batch, 1, INT32_MAX, "must be >= 1");
    r.integer("packing.material", k.material, 0, static_cast<std::int64_t>(s.materials.size()) - 1,
              "must index a material");
    r.positive("packing.radius", k.radius, " (m)");
    r.number("packing.length", k.length, k.length > 2.0 * k.radius, "must exceed the diameter 2 r (m)");
    r.integer("packing.nodes", k.nodes, 2, INT32_MAX, "must be >= 2");
    r.number("packing.column_fraction", k.column_fraction, k.column_fraction > 0.0 && k.column_fraction < 0.3,
             "must lie in (0, 0.3)");
    r.number("packing.max_tilt_deg", k.max_tilt_deg, k.max_tilt_deg >= 0.0 && k.max_tilt_deg <= 90.0,
             "must lie in [0, 90]");
    r.non_negative("packing.gap", k.gap, " (m)");
    r.number("packing.bottom", k.bottom, true, "(m)");
    r.number("packing.container_radius", k.container_radius, k.container_radius > k.radius,
             "must exceed the fiber radius (m)");
    if (r.ok() && !(k.length - 2.0 * k.radius < 2.0 * (k.container_radius - k.radius) || k.max_tilt_deg > 0.0))
      r.fail("packing.length", num(k.length), "horizontal fibers longer than the container diameter cannot be placed");
    // Fibers from a checkpoint are not placed here; counted once either way.
    nodes_total += static_cast<double>(k.count) * k.nodes;
    bonds_total += static_cast<double>(k.count) * (k.nodes - 1);
  }
}

void check_size(Rules& r, const Scene& s, double nodes_total, double bonds_total) {
  // Sizes: refused before anything is allocated.
  if (r.ok()) {
    const double need = memory_estimate_bytes(nodes_total, bonds_total), have = physical_memory_bytes();
    if (need > have) {
      const bool pack = s.packing.enabled &&
                        static_cast<double>(s.packing.count) * s.packing.nodes * 2.0 > nodes_total;
      std::string key = pack ? "packing.count" : "fibers";
      std::string value = pack ? std::to_string(s.packing.count) : "";
      if (!pack)
        for (std::size_t i = 0; i < s.fibers.size(); ++i)
          if (s.fibers[i].nodes * 2.0 > nodes_total) {
            key = at("fibers", i) + ".nodes";
            value = std::to_string(s.fibers[i].nodes);
          }
      r.fail(key, value,
             "the scene has " + num(nodes_total) + " nodes, an estimated " + gb(need) +
                 " of memory; this machine has " + gb(have));
    }
  }
}

}  // namespace

std::optional<SceneIssue> Scene::validate() const {
  Rules r;
  check_run_keys(r, *this);
  check_materials(r, *this);
  double nodes_total = 0.0, bonds_total = 0.0;
  check_fibers(r, *this, nodes_total, bonds_total);
  check_fixed_and_loads(r, *this);
  check_contact_and_walls(r, *this);
  check_packing(r, *this, nodes_total, bonds_total);
  check_size(r, *this, nodes_total, bonds_total);
  return r.result();
}

}  // namespace fiberdem
