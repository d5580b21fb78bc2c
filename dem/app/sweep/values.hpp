#pragma once
// The value helpers of the sweep-file reader (sweep/spec.cpp, sweep/blocks.cpp):
// TOML values as --set text and labels, error locations, set tables.
#include <string>
#include <utility>
#include <vector>

#include "fiberdem/io/toml_reader.hpp"
#include "sweep/spec.hpp"

namespace fiberdem::app::sweep {

// "<file>:<line>: <path>".
std::string where(const fs::path& file, const toml::node& n, const std::string& path);
// Throws InputError("<file>:<line>: <path>: <rule>").
[[noreturn]] void fail_at(const fs::path& file, const toml::node& n, const std::string& path,
                          const std::string& rule);
// Leaves of a table whose dotted keys (contact.mu_ff = ...) nest tables:
// (scene key path, node).
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out);
// Keys the sweep sets itself (the seed; with a pour, packing.from).
void check_reserved(const fs::path& file, const toml::node& n, const std::string& path,
                    const std::string& key, bool pour);
Override make_override(const fs::path& file, const std::string& path, const std::string& key,
                       const toml::node& value);
// The overrides of the set table `key` of r (none when absent).
std::vector<Override> read_set_table(const fs::path& file, const io::TableReader& r,
                                     const char* key, const std::string& path, bool pour_reserved);
// "mu_ff" for contact.mu_ff, "nodes" for fibers.0.nodes.
std::string short_key(const std::string& key);
// s with every character but letters, digits, '.' and '-' replaced by '_'.
std::string sanitize(const std::string& s);
// pour.set and [[cases]] pour_set may not set the seed.
void check_pour_sets(const std::vector<Override>& sets);

}  // namespace fiberdem::app::sweep
