// The blocks of a sweep file: [[cases]], [zip], [grid], [one_at_a_time].
#include "sweep/blocks.hpp"

#include <map>
#include <set>
#include <string>
#include <vector>

#include "fiberdem/io/scene_io.hpp"
#include "sweep/values.hpp"

namespace fiberdem::app::sweep {

using io::TableReader;

namespace {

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
    for (const auto& o : v.sets) {
      if (!name.empty()) name += "_";
      name += short_key(o.key) + "-" + o.label;
    }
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

}  // namespace

void read_blocks(const TableReader& top, Spec& s) {
  KeyOwners owners(s);
  read_cases(top, s, owners);
  read_zip(top, s, owners);
  read_lists(top, "grid", true, s, owners);
  read_lists(top, "one_at_a_time", false, s, owners);
}

}  // namespace fiberdem::app::sweep
