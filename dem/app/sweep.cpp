// `fiberdem sweep SWEEP.toml`: parameter studies of one scene (docs/sweep.md).
#include "sweep.hpp"

#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fiberdem/io/output.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "io/toml_reader.hpp"

namespace fiberdem::app {

namespace fs = std::filesystem;
using io::TableReader;

namespace {

volatile std::sig_atomic_t g_sweep_stop = 0;
extern "C" void on_sweep_signal(int) { g_sweep_stop = 1; }

// ---------------------------------------------------------------- the file

// One scene override: `key=value` for `fiberdem run --set`, with where it
// came from in the sweep file (for error messages).
struct Override {
  std::string key;    // dotted scene key, as for --set
  std::string value;  // TOML text
  std::string label;  // value for names and the table (strings unquoted)
  std::string where;  // "<file>:<line>: <sweep key path>"
  std::string spec() const { return key + "=" + value; }
};

// One choice of a block (one explicit case, one row of a zip, one value of
// a grid key, ...): its overrides and the name part it contributes.
struct Variant {
  std::string name;
  std::string case_name;  // [[cases]] name (empty for other blocks)
  std::vector<Override> sets;
  std::vector<Override> pour_sets;  // [[cases]] pour_set: overrides of this case's pour
  int replicates = 0;               // [[cases]] replicates: only seeds 1..n (0: all)
  std::string knob;                 // [[cases]] knob: group label (fiberdem tradeoff)
};

struct Spec {
  fs::path file;
  std::string title;
  fs::path scene;
  std::optional<fs::path> pour;
  std::vector<Override> common;  // [set]: every case
  std::vector<Override> pour_sets;
  std::vector<std::vector<Variant>> blocks;  // cases = product of the blocks
  bool has_cases_block = false;
  int replicates = 1;
  int threads = 1;
  std::vector<double> phis = {0.25, 0.3, 0.35, 0.4};
  double window_lo = 0.25, window_hi = 0.4;
  double band = 0.0;  // > 0: values at phi are means over phi +- band
  std::string piston = "piston";
  std::vector<std::string> param_keys;  // varied keys, first-appearance order
};

struct Job {
  std::string name;
  fs::path dir;
  int replicate = 1;
  bool is_pour = false;
  int pour_index = -1;  // index of this case's pour job
  std::string case_name;
  std::string knob;
  fs::path scene;
  std::vector<Override> sets;  // in order; the sweep's own (seed, packing.from) last
  // Scheduling state.
  enum class State { pending, running, done, failed } state = State::pending;
  std::string note;
  pid_t pid = 0;
  std::chrono::steady_clock::time_point t0;
  std::vector<std::string> specs() const {
    std::vector<std::string> v;
    for (const auto& o : sets) v.push_back(o.spec());
    return v;
  }
};

std::string fmt_double(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float (not inf/nan)
  return s;
}

std::string toml_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

// A value node as TOML text (for --set) and as a label. Throws on tables.
bool to_toml_text(const toml::node& n, std::string& text, std::string& label) {
  if (n.is_string()) {
    label = *n.value<std::string>();
    text = toml_quote(label);
  } else if (n.is_integer()) {
    text = label = std::to_string(*n.value<std::int64_t>());
  } else if (n.is_floating_point()) {
    text = label = fmt_double(*n.value<double>());
  } else if (n.is_boolean()) {
    text = label = *n.value<bool>() ? "true" : "false";
  } else if (const auto* a = n.as_array()) {
    text = "[";
    label.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      std::string t, l;
      if (!to_toml_text(*a->get(i), t, l)) return false;
      text += (i ? ", " : "") + t;
      label += (i ? "," : "") + l;
    }
    text += "]";
  } else {
    return false;
  }
  return true;
}

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string where(const fs::path& file, const toml::node& n, const std::string& path) {
  std::ostringstream os;
  os << file.string();
  if (line_of(n) > 0) os << ":" << line_of(n);
  os << ": " << path;
  return os.str();
}

[[noreturn]] void fail_at(const fs::path& file, const toml::node& n, const std::string& path,
                          const std::string& rule) {
  throw InputError(where(file, n, path) + ": " + rule);
}

// Leaves of a table whose dotted keys (contact.mu_ff = ...) nest tables:
// (scene key path, node).
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table())
      flatten(*sub, key, out);
    else
      out.emplace_back(key, &v);
  }
}

// Keys the sweep sets itself.
void check_reserved(const fs::path& file, const toml::node& n, const std::string& path,
                    const std::string& key, bool pour) {
  if (key == "simulation.seed")
    fail_at(file, n, path, "set by the sweep (simulation.seed = replicate); use replicates");
  if (pour && key == "packing.from")
    fail_at(file, n, path, "set by the sweep (the replicate's pour checkpoint)");
}

Override make_override(const fs::path& file, const std::string& path, const std::string& key,
                       const toml::node& value) {
  Override o;
  o.key = key;
  o.where = where(file, value, path);
  if (!to_toml_text(value, o.value, o.label))
    fail_at(file, value, path, "must be a string, number, boolean or array of them");
  return o;
}

std::vector<Override> read_set_table(const fs::path& file, const TableReader& r, const char* key,
                                     const std::string& path, bool pour_reserved) {
  std::vector<Override> out;
  const toml::table* t = r.table(key);
  if (!t) return out;
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  flatten(*t, "", leaves);
  for (const auto& [k, n] : leaves) {
    check_reserved(file, *n, path + "." + k, k, pour_reserved);
    out.push_back(make_override(file, path + "." + k, k, *n));
  }
  return out;
}

// "mu_ff" for contact.mu_ff, "nodes" for fibers.0.nodes.
std::string short_key(const std::string& key) {
  std::vector<std::string> segs;
  std::istringstream is(key);
  for (std::string s; std::getline(is, s, '.');) segs.push_back(s);
  for (auto it = segs.rbegin(); it != segs.rend(); ++it)
    if (!it->empty() && !std::all_of(it->begin(), it->end(), ::isdigit)) return *it;
  return key;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s)
    o += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return o;
}

Spec read_spec(const fs::path& file) {
  Spec s;
  s.file = file;
  if (!fs::exists(file)) throw InputError(file.string() + ": cannot open sweep file");
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << file.string() << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw InputError(os.str());
  }
  const std::string fname = file.string();
  TableReader top(root, "", fname);
  top.allow({"title", "description", "scene", "threads", "replicates", "set", "pour", "cases",
             "grid", "zip", "one_at_a_time", "metrics", "tradeoff"});
  top.reject_unknown();
  s.title = top.string("title", file.stem().string());
  const fs::path base = file.parent_path();
  if (!top.has("scene")) throw InputError(fname + ": scene: is required (the base scene file)");
  s.scene = (base / top.string("scene", "")).lexically_normal();
  top.require(fs::exists(s.scene), "scene", "no such scene file (relative to the sweep file)");
  s.threads = top.integer("threads", 1);
  top.require(s.threads >= 1, "threads", "must be an integer >= 1 (threads per case)");
  s.replicates = top.integer("replicates", 1);
  top.require(s.replicates >= 1, "replicates", "must be an integer >= 1");

  if (const toml::table* p = top.table("pour")) {
    TableReader r(*p, "pour", fname);
    r.allow({"scene", "set"});
    r.reject_unknown();
    if (!r.has("scene")) throw InputError(r.location(nullptr) + ": pour.scene: is required");
    s.pour = (base / r.string("scene", "")).lexically_normal();
    r.require(fs::exists(*s.pour), "scene", "no such scene file (relative to the sweep file)");
    s.pour_sets = read_set_table(file, r, "set", "pour.set", false);
    for (const auto& o : s.pour_sets)
      if (o.key == "simulation.seed")
        throw InputError(o.where + ": set by the sweep (simulation.seed = replicate)");
  }
  const bool pour = s.pour.has_value();
  s.common = read_set_table(file, top, "set", "set", pour);

  std::map<std::string, std::string> owner;  // varied key -> where first varied
  const auto note_key = [&](const Override& o, const std::string& block) {
    auto it = owner.find(o.key);
    if (it != owner.end() && it->second != block)
      throw InputError(o.where + ": also varied in " + it->second +
                       " (a key may vary in one block only)");
    if (it == owner.end()) {
      owner[o.key] = block;
      s.param_keys.push_back(o.key);
    }
  };

  // [[cases]]: explicit cases, each with a name and a set table.
  if (const toml::array* a = top.array("cases")) {
    std::vector<Variant> block;
    std::set<std::string> names;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string path = "cases[" + std::to_string(i) + "]";
      const toml::table* t = a->get(i)->as_table();
      if (!t) fail_at(file, *a->get(i), path, "must be a table ([[cases]])");
      TableReader r(*t, path, fname);
      r.allow({"name", "set", "pour_set", "replicates", "knob"});
      r.reject_unknown();
      Variant v;
      v.sets = read_set_table(file, r, "set", path + ".set", pour);
      if (r.has("pour_set")) {
        r.require(pour, "pour_set", "needs a [pour] table (the overrides of this case's pour)");
        v.pour_sets = read_set_table(file, r, "pour_set", path + ".pour_set", false);
        for (const auto& o : v.pour_sets)
          if (o.key == "simulation.seed")
            throw InputError(o.where + ": set by the sweep (simulation.seed = replicate)");
      }
      v.replicates = r.integer("replicates", 0);
      r.require(v.replicates >= 0 && v.replicates <= s.replicates, "replicates",
                "must be an integer in [1, replicates] (this case runs seeds 1..n only)");
      v.knob = r.string("knob", "");
      for (const auto& o : v.sets) note_key(o, "[[cases]]");
      std::string name = r.string("name", "");
      if (name.empty()) {
        for (const auto& o : v.sets)
          name += (name.empty() ? "" : "_") + short_key(o.key) + "-" + o.label;
        if (name.empty()) name = "base";
      }
      r.require(sanitize(name) == name, "name",
                "only letters, digits, '.', '-' and '_' (a folder name)");
      r.require(names.insert(name).second, "name", "two cases have this name");
      v.name = v.case_name = name;
      block.push_back(v);
    }
    if (!block.empty()) {
      s.blocks.push_back(block);
      s.has_cases_block = true;
    }
  }

  // [zip]: lists of equal length; case i takes the i-th value of each.
  if (const toml::table* z = top.table("zip")) {
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    flatten(*z, "", leaves);
    std::size_t len = 0;
    std::vector<Variant> block;
    for (const auto& [k, n] : leaves) {
      const std::string path = "zip." + k;
      check_reserved(file, *n, path, k, pour);
      const toml::array* a = n->as_array();
      if (!a || a->empty())
        fail_at(file, *n, path, "must be a non-empty array of values (one per case)");
      if (block.empty()) {
        len = a->size();
        block.resize(len);
      } else if (a->size() != len) {
        fail_at(file, *n, path,
                "has " + std::to_string(a->size()) + " values, the first zip list " +
                    std::to_string(len) + " (zip lists must have equal lengths)");
      }
      for (std::size_t i = 0; i < len; ++i) {
        Override o = make_override(file, path + "[" + std::to_string(i) + "]", k, *a->get(i));
        note_key(o, "[zip]");
        block[i].name +=
            (block[i].name.empty() ? "" : "_") + short_key(k) + "-" + sanitize(o.label);
        block[i].sets.push_back(o);
      }
    }
    if (!block.empty()) s.blocks.push_back(block);
  }

  // [grid]: every combination of the lists (one block per key).
  if (const toml::table* g = top.table("grid")) {
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    flatten(*g, "", leaves);
    for (const auto& [k, n] : leaves) {
      const std::string path = "grid." + k;
      check_reserved(file, *n, path, k, pour);
      const toml::array* a = n->as_array();
      if (!a || a->empty()) fail_at(file, *n, path, "must be a non-empty array of values");
      std::vector<Variant> block;
      for (std::size_t i = 0; i < a->size(); ++i) {
        Override o = make_override(file, path + "[" + std::to_string(i) + "]", k, *a->get(i));
        note_key(o, "[grid]");
        block.push_back({short_key(k) + "-" + sanitize(o.label), "", {o}, {}, 0, ""});
      }
      s.blocks.push_back(block);
    }
  }

  // [one_at_a_time]: each list varied alone, the other keys at the scene's values.
  if (const toml::table* g = top.table("one_at_a_time")) {
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    flatten(*g, "", leaves);
    std::vector<Variant> block;
    for (const auto& [k, n] : leaves) {
      const std::string path = "one_at_a_time." + k;
      check_reserved(file, *n, path, k, pour);
      const toml::array* a = n->as_array();
      if (!a || a->empty()) fail_at(file, *n, path, "must be a non-empty array of values");
      for (std::size_t i = 0; i < a->size(); ++i) {
        Override o = make_override(file, path + "[" + std::to_string(i) + "]", k, *a->get(i));
        note_key(o, "[one_at_a_time]");
        block.push_back({short_key(k) + "-" + sanitize(o.label), "", {o}, {}, 0, ""});
      }
    }
    if (!block.empty()) s.blocks.push_back(block);
  }

  if (const toml::table* m = top.table("metrics")) {
    TableReader r(*m, "metrics", fname);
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
  return s;
}

// Does the base scene have a [packing] table for the pour's bed?
bool scene_has_packing(const fs::path& scene) {
  try {
    const toml::table t = toml::parse_file(scene.string());
    return t.contains("packing");
  } catch (const toml::parse_error&) {
    return true;  // load_scene reports the syntax error
  }
}

// Validate the scenes with each override of the sweep file, so that a bad
// key or value is reported at its line of the sweep file before anything runs.
void validate(const Spec& s) {
  std::vector<std::string> base;
  for (const auto& o : s.common) base.push_back(o.spec());
  if (s.pour) {
    if (!scene_has_packing(s.scene))
      throw InputError(s.file.string() + ": scene: " + s.scene.string() +
                       " has no [packing] table to start from the pour's bed");
    // packing.from must name an existing file to validate; the pour does not
    // exist yet, so any existing file stands in (nothing is loaded here).
    base.push_back("packing.from=" + toml_quote(fs::absolute(s.file).string()));
    std::vector<std::string> ps;
    for (const auto& o : s.pour_sets) ps.push_back(o.spec());
    for (const auto& o : s.pour_sets) {
      try {
        (void)load_scene(*s.pour, {o.spec()});
      } catch (const InputError& e) {
        throw InputError(o.where + ": " + e.what());
      }
    }
    try {
      (void)load_scene(*s.pour, ps);
    } catch (const InputError& e) {
      throw InputError(s.file.string() + ": pour.scene: " + e.what());
    }
  }
  const auto check = [&](const std::vector<std::string>& sets, const std::string& where) {
    try {
      (void)load_scene(s.scene, sets);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  };
  // Each override alone first (its own line in the message), then together.
  std::vector<std::string> placeholder(base.begin() + static_cast<long>(s.common.size()),
                                       base.end());
  for (const auto& o : s.common) {
    std::vector<std::string> one = {o.spec()};
    one.insert(one.end(), placeholder.begin(), placeholder.end());
    check(one, o.where);
  }
  check(base, s.file.string() + ": scene with [set]");
  for (const auto& block : s.blocks)
    for (const auto& v : block) {
      if (v.pour_sets.empty()) continue;
      std::vector<std::string> ps;
      for (const auto& o : s.pour_sets) ps.push_back(o.spec());
      for (const auto& o : v.pour_sets) ps.push_back(o.spec());
      try {
        (void)load_scene(*s.pour, ps);
      } catch (const InputError& e) {
        throw InputError(v.pour_sets.front().where + ": pour.scene: " + e.what());
      }
    }
  // A variant's overrides together (keys that constrain each other, e.g. a
  // piston's lower and upper positions, may only be valid together); when
  // they fail, the first override that fails alone names the line.
  for (const auto& block : s.blocks)
    for (const auto& v : block) {
      if (v.sets.empty()) continue;
      std::vector<std::string> all = base;
      for (const auto& o : v.sets) all.push_back(o.spec());
      try {
        (void)load_scene(s.scene, all);
        continue;
      } catch (const InputError&) {
      }
      for (const auto& o : v.sets) {
        std::vector<std::string> sets = base;
        sets.push_back(o.spec());
        check(sets, o.where);
      }
      check(all, v.sets.front().where);
    }
}

// ---------------------------------------------------------------- the cases

std::vector<Job> make_jobs(const Spec& s, const fs::path& dir) {
  std::vector<Job> jobs;
  // Pours, one per replicate and distinct set of pour overrides (a case's
  // pour_set gives it a pour of its own: pour/<case>_rep<k>).
  std::map<std::pair<std::string, int>, int> pour_jobs;
  const auto pour_for = [&](const std::vector<const Variant*>& c, int k) {
    std::vector<Override> sets = s.pour_sets;
    std::string key, name;
    for (const Variant* v : c) {
      if (v->pour_sets.empty()) continue;
      name += (name.empty() ? "" : "_") + v->name;
      for (const auto& o : v->pour_sets) {
        sets.push_back(o);
        key += o.spec() + "\n";
      }
    }
    const auto it = pour_jobs.find({key, k});
    if (it != pour_jobs.end()) return it->second;
    Job j;
    const std::string folder = (name.empty() ? "" : name + "_") + "rep" + std::to_string(k);
    j.name = "pour/" + folder;
    j.dir = dir / "pour" / folder;
    j.replicate = k;
    j.is_pour = true;
    j.scene = *s.pour;
    j.sets = sets;
    j.sets.push_back({"simulation.seed", std::to_string(k), std::to_string(k), "sweep"});
    const int idx = static_cast<int>(jobs.size());
    pour_jobs[{key, k}] = idx;
    jobs.push_back(j);
    return idx;
  };
  if (s.pour)
    for (int k = 1; k <= s.replicates; ++k) (void)pour_for({}, k);
  // Cartesian product of the blocks (the first block varies slowest).
  std::vector<std::vector<const Variant*>> combos = {{}};
  for (const auto& block : s.blocks) {
    std::vector<std::vector<const Variant*>> next;
    for (const auto& c : combos)
      for (const auto& v : block) {
        auto n = c;
        n.push_back(&v);
        next.push_back(n);
      }
    combos = next;
  }
  std::set<std::string> names;
  for (int k = 1; k <= s.replicates; ++k) {
    for (const auto& c : combos) {
      bool wanted = true;
      for (const Variant* v : c)
        if (v->replicates > 0 && k > v->replicates) wanted = false;
      if (!wanted) continue;
      Job j;
      std::string name;
      j.sets = s.common;
      for (const Variant* v : c) {
        name += (name.empty() ? "" : "_") + v->name;
        if (!v->case_name.empty()) j.case_name = v->case_name;
        if (!v->knob.empty()) j.knob = v->knob;
        j.sets.insert(j.sets.end(), v->sets.begin(), v->sets.end());
      }
      if (name.empty()) name = "base";
      j.name = name + "_rep" + std::to_string(k);
      if (!names.insert(j.name).second)
        throw InputError(s.file.string() + ": two cases get the folder name '" + j.name +
                         "' (give the [[cases]] distinct names)");
      j.dir = dir / "cases" / j.name;
      j.replicate = k;
      j.scene = s.scene;
      j.sets.push_back({"simulation.seed", std::to_string(k), std::to_string(k), "sweep"});
      if (s.pour) {
        j.pour_index = pour_for(c, k);
        const fs::path ck =
            fs::absolute(jobs[static_cast<std::size_t>(j.pour_index)].dir / "checkpoint.bin");
        j.sets.push_back(
            {"packing.from", toml_quote(ck.lexically_normal().string()), ck.string(), "sweep"});
      }
      jobs.push_back(j);
    }
  }
  return jobs;
}

struct DirState {
  enum Kind { fresh, finished, failed, resumable, conflict } kind = fresh;
  std::string status, message;
};

DirState inspect(const Job& j) {
  DirState d;
  const fs::path run = j.dir / "run.json", sum = j.dir / "summary.json",
                 ck = j.dir / "checkpoint.bin";
  if (!fs::exists(run)) return d;  // never started (or refused before writing anything)
  try {
    std::ifstream in(run);
    const auto r = nlohmann::json::parse(in);
    const auto ov = r.at("overrides").get<std::vector<std::string>>();
    const fs::path scene = r.at("scene").get<std::string>();
    if (ov != j.specs() ||
        fs::path(scene).lexically_normal() != fs::absolute(j.scene).lexically_normal()) {
      d.kind = DirState::conflict;
      d.message = "the folder holds a run of other settings (run.json); delete it to run this case";
      return d;
    }
  } catch (const std::exception& e) {
    d.kind = DirState::conflict;
    d.message = std::string("unreadable run.json: ") + e.what();
    return d;
  }
  if (fs::exists(sum)) {
    try {
      std::ifstream in(sum);
      const auto js = nlohmann::json::parse(in);
      d.status = js.value("status", "");
      d.message = js.value("message", "");
    } catch (const std::exception&) {
      d.status.clear();
    }
  }
  if (d.status == "SUCCESS")
    d.kind = DirState::finished;
  else if (d.status == "FAILURE")
    d.kind = DirState::failed;
  else
    d.kind = fs::exists(ck) ? DirState::resumable : DirState::fresh;
  return d;
}

std::string self_exe() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find this executable (/proc/self/exe)");
  return std::string(buf, static_cast<std::size_t>(n));
}

pid_t launch(const std::string& exe, const std::vector<std::string>& args, const fs::path& log) {
  fs::create_directories(log.parent_path());
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // A child outliving a killed sweep would race with the next sweep's
    // resume of its folder: stop it (it checkpoints) when the sweep dies.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    std::vector<char*> argv;
    std::vector<std::string> a = args;
    a.insert(a.begin(), exe);
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    std::perror("execv");
    _exit(127);
  }
  return pid;
}

// ---------------------------------------------------------------- the table

using Series = TimeSeries;
Series read_series(const fs::path& f) { return read_timeseries(f.string()); }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Metrics {
  double phi_start = kNaN, phi_max = kNaN, fp_max = kNaN;
  std::vector<double> fp_at, srr_at;
  double ratio_mean = kNaN, static_mean = kNaN;
};

// First loading: the rows up to the lowest piston position before the piston
// first moves up (more than 1 um above its lowest position so far).
Metrics compute_metrics(const Spec& s, const Series& ts) {
  Metrics m;
  m.fp_at.assign(s.phis.size(), kNaN);
  m.srr_at.assign(s.phis.size(), kNaN);
  const int ip = ts.col(s.piston + "_position_m"), iF = ts.col(s.piston + "_force_N"),
            iphi = ts.col("solid_fraction"), isrr = ts.col("wall_sigma_rr_Pa"),
            irat = ts.col("wall_stress_ratio"), ist = ts.col("ff_static_fraction");
  if (ts.rows.empty()) return m;
  if (iF >= 0)
    for (const auto& r : ts.rows)
      if (std::isfinite(r[static_cast<std::size_t>(iF)]))
        m.fp_max = std::isfinite(m.fp_max) ? std::max(m.fp_max, r[static_cast<std::size_t>(iF)])
                                           : r[static_cast<std::size_t>(iF)];
  if (ip < 0 || iphi < 0) return m;
  const auto at = [](const std::vector<double>& r, int c) {
    return r[static_cast<std::size_t>(c)];
  };
  std::size_t end = 0;
  double pmin = at(ts.rows[0], ip);
  for (std::size_t i = 0; i < ts.rows.size(); ++i) {
    const double p = at(ts.rows[i], ip);
    if (p <= pmin) {
      pmin = p;
      end = i;
    } else if (p > pmin + 1e-6) {
      break;
    }
  }
  m.phi_start = at(ts.rows[0], iphi);
  for (std::size_t i = 0; i <= end; ++i) {
    const double phi = at(ts.rows[i], iphi);
    if (std::isfinite(phi)) m.phi_max = std::isfinite(m.phi_max) ? std::max(m.phi_max, phi) : phi;
  }
  // Mean of column c over the first-loading rows with phi in [lo, hi].
  const auto mean_over = [&](int c, double lo, double hi) {
    if (c < 0) return kNaN;
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i <= end; ++i) {
      const double phi = at(ts.rows[i], iphi), v = at(ts.rows[i], c);
      if (phi >= lo && phi <= hi && std::isfinite(v)) {
        sum += v;
        ++n;
      }
    }
    return n ? sum / n : kNaN;
  };
  for (std::size_t k = 0; k < s.phis.size(); ++k) {
    const double target = s.phis[k];
    if (s.band > 0.0) {
      // Reached on the first loading at all?
      if (!(m.phi_max >= target)) continue;
      m.fp_at[k] = mean_over(iF, target - s.band, target + s.band);
      m.srr_at[k] = mean_over(isrr, target - s.band, target + s.band);
      continue;
    }
    // Linear interpolation at the first crossing.
    for (std::size_t i = 0; i < end; ++i) {
      const double a = at(ts.rows[i], iphi), b = at(ts.rows[i + 1], iphi);
      if (a < target && target <= b) {
        const double w = (target - a) / (b - a);
        if (iF >= 0) m.fp_at[k] = (1 - w) * at(ts.rows[i], iF) + w * at(ts.rows[i + 1], iF);
        if (isrr >= 0) m.srr_at[k] = (1 - w) * at(ts.rows[i], isrr) + w * at(ts.rows[i + 1], isrr);
        break;
      }
    }
  }
  m.ratio_mean = mean_over(irat, s.window_lo, s.window_hi);
  m.static_mean = mean_over(ist, s.window_lo, s.window_hi);
  return m;
}

std::string csv_num(double x) {
  if (!std::isfinite(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.8g", x);
  return buf;
}

std::string phi_label(double p) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, p);
  return std::string(buf, r.ptr);
}

void write_table(const Spec& s, const std::vector<Job>& jobs, const fs::path& dir) {
  std::ostringstream os;
  std::vector<std::string> head = {"case", "replicate"};
  if (s.has_cases_block) head.push_back("cases_name");
  for (const auto& k : s.param_keys) head.push_back(k);
  head.insert(head.end(), {"status", "message", "wall_time_s", "simulated_time_s"});
  if (s.pour) head.insert(head.end(), {"bed_height_m", "bed_solid_fraction"});
  head.insert(head.end(), {"phi_start", "phi_max_loading", "max_piston_force_N"});
  for (double p : s.phis) head.push_back("piston_force_N_at_phi_" + phi_label(p));
  for (double p : s.phis) head.push_back("sigma_rr_Pa_at_phi_" + phi_label(p));
  const std::string win = phi_label(s.window_lo) + "_" + phi_label(s.window_hi);
  head.push_back("mean_stress_ratio_phi_" + win);
  head.push_back("mean_ff_static_fraction_phi_" + win);
  for (std::size_t i = 0; i < head.size(); ++i) os << (i ? "," : "") << csv_field(head[i]);
  os << "\n";
  for (const auto& j : jobs) {
    if (j.is_pour) continue;
    std::vector<std::string> row = {j.name, std::to_string(j.replicate)};
    if (s.has_cases_block) row.push_back(j.case_name);
    for (const auto& k : s.param_keys) {
      std::string v;
      for (const auto& o : j.sets)
        if (o.key == k) v = o.label;
      row.push_back(v);
    }
    std::string status = "NOT_RUN", message;
    double wall = kNaN, simt = kNaN;
    if (fs::exists(j.dir / "summary.json")) {
      try {
        std::ifstream in(j.dir / "summary.json");
        const auto js = nlohmann::json::parse(in);
        status = js.value("status", "UNKNOWN");
        message = js.value("message", "");
        wall = js.value("wall_time_s", kNaN);
        simt = js.value("simulated_time_s", kNaN);
      } catch (const std::exception&) {
        status = "UNREADABLE";
      }
    } else if (j.state == Job::State::failed) {
      status = "FAILURE";
      message = j.note;
    }
    row.insert(row.end(), {status, message, csv_num(wall), csv_num(simt)});
    if (s.pour) {
      double h = kNaN, phi = kNaN;
      const fs::path ps = jobs[static_cast<std::size_t>(j.pour_index)].dir / "summary.json";
      if (fs::exists(ps)) {
        try {
          std::ifstream in(ps);
          const auto js = nlohmann::json::parse(in);
          if (js.contains("bed")) {
            h = js["bed"].value("height_m", kNaN);
            phi = js["bed"].value("solid_fraction", kNaN);
          }
        } catch (const std::exception&) {
        }
      }
      row.push_back(csv_num(h));
      row.push_back(csv_num(phi));
    }
    const Metrics m = compute_metrics(s, read_series(j.dir / "timeseries.csv"));
    row.insert(row.end(), {csv_num(m.phi_start), csv_num(m.phi_max), csv_num(m.fp_max)});
    for (double v : m.fp_at) row.push_back(csv_num(v));
    for (double v : m.srr_at) row.push_back(csv_num(v));
    row.push_back(csv_num(m.ratio_mean));
    row.push_back(csv_num(m.static_mean));
    for (std::size_t i = 0; i < row.size(); ++i) os << (i ? "," : "") << csv_field(row[i]);
    os << "\n";
  }
  write_file_atomic(dir / "sweep.csv", os.str());
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status));
  return "ended";
}

std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("error:", 0) == 0) last = line;
  return last;
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

TimeSeries read_timeseries(const std::string& file) {
  TimeSeries s;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return s;
  std::istringstream h(line);
  for (std::string c; std::getline(h, c, ',');) s.cols.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::istringstream is(line);
    for (std::string c; std::getline(is, c, ',');) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      r.push_back(end != c.c_str() ? v : std::numeric_limits<double>::quiet_NaN());
    }
    if (r.size() == s.cols.size()) s.rows.push_back(std::move(r));
  }
  return s;
}

int TimeSeries::col(const std::string& c) const {
  auto it = std::find(cols.begin(), cols.end(), c);
  return it == cols.end() ? -1 : static_cast<int>(it - cols.begin());
}

SweepPlan sweep_plan(const std::string& file, const std::string& out) {
  const Spec s = read_spec(fs::path(file));
  validate(s);
  SweepPlan plan;
  plan.title = s.title;
  plan.piston = s.piston;
  plan.dir = out.empty() ? (fs::path("out") / "sweeps" / s.file.stem()).string() : out;
  for (const Job& j : make_jobs(s, fs::path(plan.dir))) {
    if (j.is_pour) continue;
    SweepCase c;
    c.name = j.name;
    c.case_name = j.case_name;
    c.knob = j.knob;
    c.replicate = j.replicate;
    c.dir = j.dir.string();
    c.scene = j.scene.string();
    c.sets = j.specs();
    for (const auto& o : j.sets)
      if (o.key != "simulation.seed" && o.key != "packing.from") c.labels.push_back({o.key, o.label});
    plan.cases.push_back(c);
  }
  return plan;
}

int cmd_sweep(const SweepOptions& opt) {
  const Spec s = read_spec(fs::path(opt.file));
  validate(s);
  const fs::path dir =
      opt.out.empty() ? fs::path("out") / "sweeps" / s.file.stem() : fs::path(opt.out);
  std::vector<Job> jobs = make_jobs(s, dir);
  if (opt.jobs < 0) throw InputError("--jobs must be >= 1");
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int njobs = opt.jobs > 0 ? opt.jobs : std::max(1, hw / s.threads);
  const std::size_t ncases = static_cast<std::size_t>(
      std::count_if(jobs.begin(), jobs.end(), [](const Job& j) { return !j.is_pour; }));
  bool uneven = false;  // some [[cases]] run fewer replicates
  for (const auto& block : s.blocks)
    for (const auto& v : block) uneven = uneven || (v.replicates > 0 && v.replicates < s.replicates);
  const std::string count =
      uneven ? std::to_string(ncases) + " case runs (up to " + std::to_string(s.replicates) + " replicates)"
             : std::to_string(ncases / static_cast<std::size_t>(s.replicates)) + " cases x " +
                   std::to_string(s.replicates) + " replicate" + (s.replicates == 1 ? "" : "s");
  std::printf("sweep %s: %s%s, %d at a time, %d thread%s each, in %s\n", s.title.c_str(),
              count.c_str(), s.pour ? " (each replicate from its own pour)" : "", njobs, s.threads,
              s.threads == 1 ? "" : "s", dir.string().c_str());

  if (opt.table_only) {
    for (auto& j : jobs) {
      const DirState d = inspect(j);
      if (d.kind == DirState::conflict)
        std::printf("[conflict] %s: %s\n", j.name.c_str(), d.message.c_str());
    }
    if (!fs::exists(dir)) throw InputError(dir.string() + ": no such sweep folder");
    write_table(s, jobs, dir);
    std::printf("table: %s\n", (dir / "sweep.csv").string().c_str());
    return 0;
  }

  const std::string exe = self_exe();
  const auto args_of = [&](const Job& j, const DirState& d) {
    std::vector<std::string> a = {"run"};
    if (d.kind == DirState::resumable) {
      a.insert(a.end(), {"--resume", j.dir.string()});
    } else {
      a.insert(a.end(), {fs::absolute(j.scene).lexically_normal().string(), "--out", j.dir.string(),
                         "--force"});
      for (const auto& sp : j.specs()) a.insert(a.end(), {"--set", sp});
    }
    a.insert(a.end(), {"--threads", std::to_string(s.threads), "--quiet"});
    return a;
  };

  // What each job needs.
  std::vector<DirState> states;
  for (auto& j : jobs) {
    DirState d = inspect(j);
    if (d.kind == DirState::failed && opt.retry_failed) d.kind = DirState::fresh;
    states.push_back(d);
  }
  if (opt.dry_run) {
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      const auto& j = jobs[i];
      const auto& d = states[i];
      const char* what = d.kind == DirState::finished ? "skip (finished)"
                         : d.kind == DirState::failed
                             ? "skip (failed before; --retry-failed reruns)"
                         : d.kind == DirState::resumable ? "resume"
                         : d.kind == DirState::conflict  ? "conflict (other settings in the folder)"
                                                         : "run";
      std::printf("%-40s %s\n  fiberdem", j.name.c_str(), what);
      for (const auto& a : args_of(j, d)) std::printf(" %s", a.c_str());
      std::printf("\n");
    }
    return 0;
  }

  fs::create_directories(dir / "logs");
  // One sweep per folder at a time (the lock ends with the process).
  const int lock_fd = ::open((dir / "sweep.lock").c_str(), O_WRONLY | O_CREAT, 0644);
  if (lock_fd < 0 || flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
    throw InputError(dir.string() + ": another fiberdem sweep is running in this folder");
  struct sigaction sa {};
  sa.sa_handler = on_sweep_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  int skipped = 0, ran = 0, failed = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    auto& j = jobs[i];
    const auto& d = states[i];
    if (d.kind == DirState::finished) {
      j.state = Job::State::done;
      ++skipped;
      std::printf("[skip] %s: finished\n", j.name.c_str());
    } else if (d.kind == DirState::failed || d.kind == DirState::conflict) {
      j.state = Job::State::failed;
      j.note = d.kind == DirState::failed ? "failed in an earlier sweep: " + d.message : d.message;
      std::printf("[FAILED] %s: %s\n", j.name.c_str(), j.note.c_str());
    }
  }
  std::fflush(stdout);
  const auto log_of = [&](const Job& j) {
    std::string n = j.name;
    std::replace(n.begin(), n.end(), '/', '_');
    return dir / "logs" / (n + ".log");
  };
  int running = 0;
  bool stopping = false;
  for (;;) {
    // Cases whose pour failed cannot run.
    for (auto& j : jobs)
      if (j.state == Job::State::pending && j.pour_index >= 0 &&
          jobs[static_cast<std::size_t>(j.pour_index)].state == Job::State::failed) {
        j.state = Job::State::failed;
        const Job& pj = jobs[static_cast<std::size_t>(j.pour_index)];
        j.note = "not run: its pour (" + pj.name + ") " + (pj.note.empty() ? "failed" : pj.note);
        std::printf("[FAILED] %s: %s\n", j.name.c_str(), j.note.c_str());
      }
    if (g_sweep_stop && !stopping) {
      stopping = true;
      std::printf("sweep: interrupted; stopping the running cases (they keep a checkpoint)\n");
      for (auto& j : jobs)
        if (j.state == Job::State::running) kill(j.pid, SIGTERM);
    }
    for (std::size_t i = 0; i < jobs.size() && running < njobs && !stopping; ++i) {
      auto& j = jobs[i];
      if (j.state != Job::State::pending) continue;
      if (j.pour_index >= 0 &&
          jobs[static_cast<std::size_t>(j.pour_index)].state != Job::State::done)
        continue;
      const DirState d = inspect(j);  // the pour may have finished meanwhile: fresh state
      if (d.kind == DirState::finished) {  // finished meanwhile (another process): keep it
        j.state = Job::State::done;
        ++skipped;
        std::printf("[skip] %s: finished\n", j.name.c_str());
        continue;
      }
      if (d.kind == DirState::conflict) {
        j.state = Job::State::failed;
        j.note = d.message;
        std::printf("[FAILED] %s: %s\n", j.name.c_str(), d.message.c_str());
        continue;
      }
      const bool resume = d.kind == DirState::resumable;
      std::printf("[%s] %s\n", resume ? "resume" : "run", j.name.c_str());
      std::fflush(stdout);
      j.pid = launch(exe, args_of(j, d), log_of(j));
      j.t0 = std::chrono::steady_clock::now();
      j.state = Job::State::running;
      ++running;
      ++ran;
    }
    if (running == 0) break;
    // Poll (a signal between the stop check and a blocking wait would
    // otherwise go unnoticed until a case ends).
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    for (auto& j : jobs) {
      if (j.state != Job::State::running || j.pid != pid) continue;
      --running;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - j.t0).count();
      const DirState d = inspect(j);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && d.kind == DirState::finished) {
        j.state = Job::State::done;
        std::printf("[done] %s: %s (%.1f s)\n", j.name.c_str(), d.status.c_str(), wall);
      } else if (d.status == "INTERRUPTED") {
        j.state = Job::State::failed;
        j.note = "interrupted (resumable)";
        std::printf("[interrupted] %s: checkpoint kept; run the sweep again to resume\n",
                    j.name.c_str());
      } else {
        j.state = Job::State::failed;
        std::string why = d.message.empty() ? last_error_line(log_of(j)) : d.message;
        j.note = describe_exit(status) + (why.empty() ? "" : ": " + why);
        ++failed;
        std::printf("[FAILED] %s: %s (log: %s)\n", j.name.c_str(), j.note.c_str(),
                    log_of(j).string().c_str());
      }
      std::fflush(stdout);
    }
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);

  write_table(s, jobs, dir);
  int ok = 0, bad = 0;
  std::string bad_names;
  for (const auto& j : jobs) {
    if (j.state == Job::State::done) {
      ++ok;
    } else {
      ++bad;
      bad_names += " " + j.name;
    }
  }
  std::printf(
      "sweep: %d of %zu jobs finished (%d skipped as finished, %d run now, %d failed now)%s%s\n",
      ok, jobs.size(), skipped, ran, failed, bad ? "; not finished:" : "", bad_names.c_str());
  std::printf("table: %s\n", (dir / "sweep.csv").string().c_str());
  return bad || stopping ? 1 : 0;
}

}  // namespace fiberdem::app
