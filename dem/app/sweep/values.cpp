// The value helpers of the sweep-file reader.
#include "sweep/values.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <sstream>

#include "fiberdem/io/scene_io.hpp"

namespace fiberdem::app::sweep {

std::string toml_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

namespace {

std::string fmt_double(double x) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float (not inf/nan)
  return s;
}

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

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
    text.assign(1, '[');
    label.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      std::string t, l;
      if (!to_toml_text(*a->get(i), t, l)) return false;
      if (i) {
        text += ", ";
        label += ",";
      }
      text += t;
      label += l;
    }
    text += ']';
  } else {
    return false;
  }
  return true;
}

}  // namespace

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

std::vector<Override> read_set_table(const fs::path& file, const io::TableReader& r,
                                     const char* key, const std::string& path, bool pour_reserved) {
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

// pour.set and [[cases]] pour_set may not set the seed.
void check_pour_sets(const std::vector<Override>& sets) {
  for (const auto& o : sets)
    if (o.key == "simulation.seed")
      throw InputError(o.where + ": set by the sweep (simulation.seed = replicate)");
}

}  // namespace fiberdem::app::sweep
