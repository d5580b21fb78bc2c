#pragma once
// The sweep file (docs/sweep.md) read into a Spec: the base scene, the pour,
// the blocks of variants whose product is the set of cases, and the metrics.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fiberdem::app::sweep {

namespace fs = std::filesystem;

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

// A string as a TOML basic string ("..." with " and \\ escaped).
std::string toml_quote(const std::string& s);

// Reads and checks the sweep file's own keys; throws InputError (file:line).
Spec read_spec(const fs::path& file);

// Validate the scenes with each override of the sweep file, so that a bad
// key or value is reported at its line of the sweep file before anything runs.
void validate(const Spec& s);

}  // namespace fiberdem::app::sweep
