// Reading a sweep file (docs/sweep.md) into a Spec: the top-level keys,
// [pour] and [metrics] here, the blocks of cases in sweep/blocks.cpp.
#include "sweep/spec.hpp"

#include <sstream>

#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/io/toml_reader.hpp"
#include "sweep/blocks.hpp"
#include "sweep/values.hpp"

namespace fiberdem::app::sweep {

using io::TableReader;

namespace {

// The sweep file parsed, or an InputError naming the line of a syntax error.
toml::table parse_sweep_file(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file.string() + ": cannot open sweep file");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << file.string() << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw InputError(os.str());
  }
}

// [pour]: the scene that makes each replicate's bed, and its overrides.
void read_pour(const TableReader& top, Spec& s) {
  const toml::table* p = top.table("pour");
  if (!p) return;
  TableReader r(*p, "pour", s.file.string());
  r.allow({"scene", "set"});
  r.reject_unknown();
  if (!r.has("scene")) throw InputError(r.location(nullptr) + ": pour.scene: is required");
  s.pour = (s.file.parent_path() / r.string("scene", "")).lexically_normal();
  r.require(fs::exists(*s.pour), "scene", "no such scene file (relative to the sweep file)");
  s.pour_sets = read_set_table(s.file, r, "set", "pour.set", false);
  check_pour_sets(s.pour_sets);
}

// [metrics]: the solid fractions, window and band of the table's metrics.
void read_metrics(const TableReader& top, Spec& s) {
  const toml::table* m = top.table("metrics");
  if (!m) return;
  TableReader r(*m, "metrics", s.file.string());
  r.allow({"phi", "window", "band", "piston"});
  r.reject_unknown();
  if (r.has("phi")) {
    s.phis = r.number_list("phi");
    for (double p : s.phis)
      r.require(p > 0.0 && p < 1.0, "phi", "solid fractions must lie in (0, 1)");
  }
  if (r.has("window")) {
    const auto w = r.number_list("window");
    r.require(w.size() == 2 && w[0] < w[1], "window",
              "must be [phi_min, phi_max] with phi_min < phi_max");
    s.window_lo = w[0];
    s.window_hi = w[1];
  }
  s.band = r.number("band", 0.0);
  r.require(s.band >= 0.0 && s.band < 0.5, "band", "must lie in [0, 0.5)");
  s.piston = r.string("piston", s.piston);
  r.require(!s.piston.empty(), "piston", "must name the piston wall");
}

}  // namespace

Spec read_spec(const fs::path& file) {
  Spec s;
  s.file = file;
  const toml::table root = parse_sweep_file(file);
  const std::string fname = file.string();
  TableReader top(root, "", fname);
  top.allow({"title", "description", "scene", "threads", "replicates", "set", "pour", "cases",
             "grid", "zip", "one_at_a_time", "metrics", "tradeoff"});
  top.reject_unknown();
  s.title = top.string("title", file.stem().string());
  if (!top.has("scene")) throw InputError(fname + ": scene: is required (the base scene file)");
  s.scene = (file.parent_path() / top.string("scene", "")).lexically_normal();
  top.require(fs::exists(s.scene), "scene", "no such scene file (relative to the sweep file)");
  s.threads = top.integer("threads", 1);
  top.require(s.threads >= 1, "threads", "must be an integer >= 1 (threads per case)");
  s.replicates = top.integer("replicates", 1);
  top.require(s.replicates >= 1, "replicates", "must be an integer >= 1");
  read_pour(top, s);
  s.common = read_set_table(file, top, "set", "set", s.pour.has_value());
  read_blocks(top, s);
  read_metrics(top, s);
  return s;
}

}  // namespace fiberdem::app::sweep
