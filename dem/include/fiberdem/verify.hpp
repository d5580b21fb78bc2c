#pragma once
// Built-in verification cases (`fiberdem verify`). Each area contributes a
// list of cases; a case runs and returns rows (one per metric), each row
// carrying its independent reference and tolerance. Exit code of
// `fiberdem verify` is 1 when any row fails.
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace fiberdem::verify {

struct Row {
  std::string case_name;
  std::string metric;
  double value = 0.0;
  double reference = 0.0;
  double tolerance = 0.0;  // absolute, or relative when `relative` is set
  bool relative = false;
  bool pass = false;
};

struct Context {
  std::filesystem::path out_dir;   // a case may write CSV / PNG here
  std::filesystem::path data_dir;  // the repository's data/ folder
  int threads = 1;
};

struct Case {
  std::string name;         // e.g. "cantilever"
  std::string description;  // one line
  std::function<std::vector<Row>(const Context&)> run;
};

// |value - reference| <= tolerance * |reference|
inline Row relative_row(std::string c, std::string m, double value, double reference,
                        double tolerance) {
  const bool ok = std::isfinite(value) && std::abs(value - reference) <= tolerance * std::abs(reference);
  return {std::move(c), std::move(m), value, reference, tolerance, true, ok};
}
// |value - reference| <= tolerance
inline Row absolute_row(std::string c, std::string m, double value, double reference,
                        double tolerance) {
  const bool ok = std::isfinite(value) && std::abs(value - reference) <= tolerance;
  return {std::move(c), std::move(m), value, reference, tolerance, false, ok};
}

// Case lists contributed by each area (defined in that area's sources).
std::vector<Case> model_cases();    // dem/src/verify/: cantilever, bonds
std::vector<Case> contact_cases();  // dem/src/verify/contact_cases.cpp: Section 3 cases
std::vector<Case> fem_cases();      // dem/src/verify/fem_cases.cpp: DEM vs shipped FEM CSVs
std::vector<Case> multi_contact_cases();  // dem/src/verify/multi_contact_cases.cpp: three-rod test

}  // namespace fiberdem::verify
