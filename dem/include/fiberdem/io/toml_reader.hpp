#pragma once
// Small helper over toml++ that reads typed values from one table, records
// which keys were consumed, and reports every error as InputError with
// file:line, the full key path and the broken rule.
#include <toml++/toml.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "fiberdem/io/scene_io.hpp"

namespace fiberdem::io {

class TableReader {
 public:
  TableReader(const toml::table& t, std::string path, std::string file)
      : t_(t), path_(std::move(path)), file_(std::move(file)) {}

  // Declare the keys this table may hold (used for unknown-key messages).
  void allow(std::initializer_list<const char*> keys) {
    for (auto k : keys) allowed_.emplace_back(k);
  }

  bool has(const char* key) const { return t_.contains(key); }
  double number(const char* key, double def) const;
  double number_required(const char* key) const;
  // An integer that fits an int (refused, never wrapped, otherwise).
  int integer(const char* key, int def) const;
  std::int64_t integer64(const char* key, std::int64_t def) const;
  bool boolean(const char* key, bool def) const;
  std::string string(const char* key, const std::string& def) const;
  Eigen::Vector3d vec3(const char* key, const Eigen::Vector3d& def) const;
  std::vector<int> int_list(const char* key) const;
  std::vector<double> number_list(const char* key) const;
  // An array of [x, y, z] arrays (empty when the key is absent).
  std::vector<Eigen::Vector3d> vec3_list(const char* key) const;
  const toml::table* table(const char* key) const;
  const toml::array* array(const char* key) const;

  // Value checks: throw with "<file>:<line>: <path>.<key> = <value>: <rule>".
  void require(bool ok, const char* key, const std::string& rule) const;
  [[noreturn]] void fail(const char* key, const std::string& rule) const;
  // Throw for any key not declared with allow(), suggesting the nearest.
  void reject_unknown() const;

  std::string key_path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }
  std::string location(const char* key) const;

 private:
  const toml::node* node(const char* key) const { return t_.get(key); }
  [[noreturn]] void type_error(const char* key, const char* expected) const;
  const toml::table& t_;
  std::string path_;
  std::string file_;
  std::vector<std::string> allowed_;
};

}  // namespace fiberdem::io
