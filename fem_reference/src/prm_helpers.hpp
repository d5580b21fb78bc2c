#pragma once
// ParameterHandler glue shared by the programs: deal.II's exceptions for bad
// files become ParameterError (exit code 2) with the file name in front.
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <string>
#include <vector>

#include "fiberdem_fem/report.hpp"

namespace fiberdem::fem {

inline void parse_prm_file(dealii::ParameterHandler& prm, const std::string& file) {
  try {
    // skip_undefined = false: an unknown entry or section is an error.
    prm.parse_input(file, "", false, false);
  } catch (const std::exception& e) {
    std::string what = e.what();
    // deal.II's message carries a banner; keep its "Additional information" part.
    const auto pos = what.find("Additional information:");
    if (pos != std::string::npos) what = what.substr(pos + 23);
    while (!what.empty() && (what.front() == ' ' || what.front() == '\n')) what.erase(0, 1);
    const auto end = what.find("\n\nStacktrace");
    if (end != std::string::npos) what = what.substr(0, end);
    throw ParameterError("invalid parameter file " + file + ": " + what);
  }
}

// Patterns::Integer() would accept negatives; refuse them here with the key.
inline unsigned get_unsigned(dealii::ParameterHandler& prm, const std::string& section,
                             const std::string& key) {
  const long v = prm.get_integer(key);
  if (v < 0 || v > 1000000)
    throw ParameterError(section + "/" + key + " = " + std::to_string(v) +
                         ": must be a non-negative integer <= 1e6");
  return static_cast<unsigned>(v);
}

inline std::vector<double> get_double_list(dealii::ParameterHandler& prm, const std::string& key) {
  std::vector<double> out;
  for (const auto& s : dealii::Utilities::split_string_list(prm.get(key)))
    out.push_back(dealii::Utilities::string_to_double(s));
  return out;
}

}  // namespace fiberdem::fem
