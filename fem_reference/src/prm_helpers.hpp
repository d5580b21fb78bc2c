#pragma once
// ParameterHandler glue shared by the programs: deal.II's exceptions for bad
// files become ParameterError (exit code 2) with the file name in front.
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <sstream>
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

// A program's parameters from `file`: declare(prm) declares every entry,
// parse(prm) reads them into the program's parameter struct, whose
// validate() names a broken entry (then ParameterError with the file name).
template <class Declare, class Parse>
auto read_parameters(const std::string& file, Declare declare, Parse parse) {
  dealii::ParameterHandler prm;
  declare(prm);
  parse_prm_file(prm, file);
  auto p = parse(prm);
  if (const auto msg = p.validate(); !msg.empty()) throw ParameterError(file + ": " + msg);
  return p;
}

// The documented defaults of a program (what --print-prm shows).
template <class Declare>
std::string default_parameters_text(Declare declare) {
  dealii::ParameterHandler prm;
  declare(prm);
  std::ostringstream s;
  prm.print_parameters(s, dealii::ParameterHandler::PRM);
  return s.str();
}

}  // namespace fiberdem::fem
