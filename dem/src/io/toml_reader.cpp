#include "fiberdem/io/toml_reader.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

namespace fiberdem::io {

std::string TableReader::location(const char* key) const {
  const toml::node* n = key ? node(key) : nullptr;
  const auto& src = n ? n->source() : t_.source();
  std::ostringstream os;
  os << file_;
  if (src.begin.line > 0) os << ":" << src.begin.line;
  return os.str();
}

void TableReader::fail(const char* key, const std::string& rule) const {
  std::ostringstream os;
  os << location(key) << ": " << key_path(key);
  if (const toml::node* n = node(key); n && (n->is_value())) {
    os << " = ";
    n->visit([&os](auto&& v) {
      if constexpr (toml::is_string<decltype(v)>)
        os << '"' << v.get() << '"';
      else if constexpr (toml::is_value<decltype(v)>)
        os << v.get();
    });
  }
  os << ": " << rule;
  throw InputError(os.str());
}

void TableReader::require(bool ok, const char* key, const std::string& rule) const {
  if (!ok) fail(key, rule);
}

void TableReader::type_error(const char* key, const char* expected) const {
  fail(key, std::string("must be ") + expected);
}

double TableReader::number(const char* key, double def) const {
  const toml::node* n = node(key);
  if (!n) return def;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) return *v;
  type_error(key, "a number");
}

double TableReader::number_required(const char* key) const {
  if (!node(key)) {
    std::ostringstream os;
    os << location(nullptr) << ": " << key_path(key) << ": is required";
    throw InputError(os.str());
  }
  return number(key, 0.0);
}

std::int64_t TableReader::integer64(const char* key, std::int64_t def) const {
  const toml::node* n = node(key);
  if (!n) return def;
  if (n->is_integer()) return *n->value<std::int64_t>();
  type_error(key, "an integer");
}

int TableReader::integer(const char* key, int def) const {
  const std::int64_t v = integer64(key, def);
  require(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max(), key,
          "is out of range: an integer in [" + std::to_string(std::numeric_limits<int>::min()) + ", " +
              std::to_string(std::numeric_limits<int>::max()) + "]");
  return static_cast<int>(v);
}

bool TableReader::boolean(const char* key, bool def) const {
  const toml::node* n = node(key);
  if (!n) return def;
  if (n->is_boolean()) return *n->value<bool>();
  type_error(key, "true or false");
}

std::string TableReader::string(const char* key, const std::string& def) const {
  const toml::node* n = node(key);
  if (!n) return def;
  if (n->is_string()) return *n->value<std::string>();
  type_error(key, "a string");
}

Eigen::Vector3d TableReader::vec3(const char* key, const Eigen::Vector3d& def) const {
  const toml::node* n = node(key);
  if (!n) return def;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) type_error(key, "an array of 3 numbers [x, y, z]");
  Eigen::Vector3d out;
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& e = (*a)[i];
    if (!(e.is_floating_point() || e.is_integer())) type_error(key, "an array of 3 numbers [x, y, z]");
    out[static_cast<Eigen::Index>(i)] = *e.value<double>();
  }
  return out;
}

std::vector<int> TableReader::int_list(const char* key) const {
  std::vector<int> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) type_error(key, "an array of integers");
  for (const auto& e : *a) {
    if (!e.is_integer()) type_error(key, "an array of integers");
    const std::int64_t v = *e.value<std::int64_t>();
    require(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max(), key,
            "holds an integer out of range (at most " + std::to_string(std::numeric_limits<int>::max()) + ")");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<double> TableReader::number_list(const char* key) const {
  std::vector<double> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) type_error(key, "an array of numbers");
  for (const auto& e : *a) {
    if (!(e.is_floating_point() || e.is_integer())) type_error(key, "an array of numbers");
    out.push_back(*e.value<double>());
  }
  return out;
}

std::vector<Eigen::Vector3d> TableReader::vec3_list(const char* key) const {
  std::vector<Eigen::Vector3d> out;
  const toml::node* n = node(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  constexpr const char* expected = "an array of [x, y, z] arrays of 3 numbers, one per node";
  if (!a) type_error(key, expected);
  for (const auto& e : *a) {
    const toml::array* v = e.as_array();
    if (!v || v->size() != 3) type_error(key, expected);
    Eigen::Vector3d x;
    for (std::size_t i = 0; i < 3; ++i) {
      const toml::node& c = (*v)[i];
      if (!(c.is_floating_point() || c.is_integer())) type_error(key, expected);
      x[static_cast<Eigen::Index>(i)] = *c.value<double>();
    }
    out.push_back(x);
  }
  return out;
}

const toml::table* TableReader::table(const char* key) const {
  const toml::node* n = node(key);
  if (!n) return nullptr;
  if (!n->is_table()) type_error(key, "a table");
  return n->as_table();
}

const toml::array* TableReader::array(const char* key) const {
  const toml::node* n = node(key);
  if (!n) return nullptr;
  if (!n->is_array()) type_error(key, "an array");
  return n->as_array();
}

void TableReader::reject_unknown() const {
  for (const auto& [k, v] : t_) {
    const std::string key(k.str());
    if (std::find(allowed_.begin(), allowed_.end(), key) != allowed_.end()) continue;
    std::ostringstream os;
    const auto& src = v.source();
    os << file_;
    if (src.begin.line > 0) os << ":" << src.begin.line;
    os << ": " << key_path(key.c_str()) << ": unknown key";
    const std::string near = nearest_key(key, allowed_);
    if (!near.empty()) os << " (did you mean '" << near << "'?)";
    throw InputError(os.str());
  }
}

}  // namespace fiberdem::io
