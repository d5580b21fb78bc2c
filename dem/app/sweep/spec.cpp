// Reading a sweep file (docs/sweep.md) into a Spec.
#include "sweep/spec.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "fiberdem/io/scene_io.hpp"
#include "io/toml_reader.hpp"

namespace fiberdem::app::sweep {

using io::TableReader;

namespace {

std::string fmt_double(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float (not inf/nan)
  return s;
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

// pour.set and [[cases]] pour_set may not set the seed.
void check_pour_sets(const std::vector<Override>& sets) {
  for (const auto& o : sets)
    if (o.key == "simulation.seed")
      throw InputError(o.where + ": set by the sweep (simulation.seed = replicate)");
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

// The varied keys: each varies in one block only; Spec::param_keys lists
// them in the order they first appear.
class KeyOwners {
 public:
  explicit KeyOwners(Spec& s) : s_(s) {}
  void note(const Override& o, const std::string& block) {
    auto it = owner_.find(o.key);
    if (it != owner_.end() && it->second != block)
      throw InputError(o.where + ": also varied in " + it->second +
                       " (a key may vary in one block only)");
    if (it == owner_.end()) {
      owner_[o.key] = block;
      s_.param_keys.push_back(o.key);
    }
  }

 private:
  Spec& s_;
  std::map<std::string, std::string> owner_;  // varied key -> where first varied
};

// One [[cases]] entry.
Variant read_case(const toml::array& a, std::size_t i, Spec& s, KeyOwners& owners,
                  std::set<std::string>& names) {
  const fs::path& file = s.file;
  const bool pour = s.pour.has_value();
  const std::string path = "cases[" + std::to_string(i) + "]";
  const toml::table* t = a.get(i)->as_table();
  if (!t) fail_at(file, *a.get(i), path, "must be a table ([[cases]])");
  TableReader r(*t, path, file.string());
  r.allow({"name", "set", "pour_set", "replicates", "knob"});
  r.reject_unknown();
  Variant v;
  v.sets = read_set_table(file, r, "set", path + ".set", pour);
  if (r.has("pour_set")) {
    r.require(pour, "pour_set", "needs a [pour] table (the overrides of this case's pour)");
    v.pour_sets = read_set_table(file, r, "pour_set", path + ".pour_set", false);
    check_pour_sets(v.pour_sets);
  }
  v.replicates = r.integer("replicates", 0);
  r.require(v.replicates >= 0 && v.replicates <= s.replicates, "replicates",
            "must be an integer in [1, replicates] (this case runs seeds 1..n only)");
  v.knob = r.string("knob", "");
  for (const auto& o : v.sets) owners.note(o, "[[cases]]");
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
  return v;
}

// [[cases]]: explicit cases, each with a name and a set table.
void read_cases(const TableReader& top, Spec& s, KeyOwners& owners) {
  const toml::array* a = top.array("cases");
  if (!a) return;
  std::vector<Variant> block;
  std::set<std::string> names;
  for (std::size_t i = 0; i < a->size(); ++i) block.push_back(read_case(*a, i, s, owners, names));
  if (!block.empty()) {
    s.blocks.push_back(block);
    s.has_cases_block = true;
  }
}

// A list of a [zip], [grid] or [one_at_a_time] table: its leaves (key,
// node) after the reserved-key check, each a non-empty array.
const toml::array& value_list(const Spec& s, const std::string& path, const std::string& key,
                              const toml::node& n, const char* rule) {
  check_reserved(s.file, n, path, key, s.pour.has_value());
  const toml::array* a = n.as_array();
  if (!a || a->empty()) fail_at(s.file, n, path, rule);
  return *a;
}

// The i-th value of the list at path, as the override of key.
Override list_value(const Spec& s, const std::string& path, const std::string& key,
                    const toml::array& a, std::size_t i) {
  return make_override(s.file, path + "[" + std::to_string(i) + "]", key, *a.get(i));
}

// [zip]: lists of equal length; case i takes the i-th value of each.
void read_zip(const TableReader& top, Spec& s, KeyOwners& owners) {
  const toml::table* z = top.table("zip");
  if (!z) return;
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  flatten(*z, "", leaves);
  std::size_t len = 0;
  std::vector<Variant> block;
  for (const auto& [k, n] : leaves) {
    const std::string path = "zip." + k;
    const toml::array& a =
        value_list(s, path, k, *n, "must be a non-empty array of values (one per case)");
    if (block.empty()) {
      len = a.size();
      block.resize(len);
    } else if (a.size() != len) {
      fail_at(s.file, *n, path,
              "has " + std::to_string(a.size()) + " values, the first zip list " +
                  std::to_string(len) + " (zip lists must have equal lengths)");
    }
    for (std::size_t i = 0; i < len; ++i) {
      Override o = list_value(s, path, k, a, i);
      owners.note(o, "[zip]");
      if (!block[i].name.empty()) block[i].name += "_";
      block[i].name += short_key(k) + "-" + sanitize(o.label);
      block[i].sets.push_back(o);
    }
  }
  if (!block.empty()) s.blocks.push_back(block);
}

// [grid] (every combination of the lists: one block per key) and
// [one_at_a_time] (each list varied alone: one block for all keys).
void read_lists(const TableReader& top, const std::string& table, bool block_per_key, Spec& s,
                KeyOwners& owners) {
  const toml::table* g = top.table(table.c_str());
  if (!g) return;
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  flatten(*g, "", leaves);
  std::vector<Variant> block;
  for (const auto& [k, n] : leaves) {
    const std::string path = table + "." + k;
    const toml::array& a = value_list(s, path, k, *n, "must be a non-empty array of values");
    for (std::size_t i = 0; i < a.size(); ++i) {
      Override o = list_value(s, path, k, a, i);
      owners.note(o, "[" + table + "]");
      block.push_back({short_key(k) + "-" + sanitize(o.label), "", {o}, {}, 0, ""});
    }
    if (block_per_key) {
      s.blocks.push_back(block);
      block.clear();
    }
  }
  if (!block.empty()) s.blocks.push_back(block);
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
  KeyOwners owners(s);
  read_cases(top, s, owners);
  read_zip(top, s, owners);
  read_lists(top, "grid", true, s, owners);
  read_lists(top, "one_at_a_time", false, s, owners);
  read_metrics(top, s);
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

}  // namespace fiberdem::app::sweep
