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

// One list of entries per program serves the declaration and the parsing:
// entries(v, p) calls v.section(name) before the entries of each section and
// v.entry(key, p.member, doc) for each entry; v is a PrmDeclarer (declares
// each entry with the value in p as its default) or a PrmReader (reads each
// entry into p). close() leaves the last section.
class PrmDeclarer {
 public:
  explicit PrmDeclarer(dealii::ParameterHandler& prm) : prm_(prm) {}
  void section(const std::string& name) {
    close();
    prm_.enter_subsection(name);
    open_ = true;
  }
  void close() {
    if (open_) prm_.leave_subsection();
    open_ = false;
  }
  void entry(const std::string& key, double& v, const std::string& doc) {
    prm_.declare_entry(key, format_double(v), dealii::Patterns::Double(), doc);
  }
  void entry(const std::string& key, unsigned& v, const std::string& doc) {
    prm_.declare_entry(key, std::to_string(v), dealii::Patterns::Integer(), doc);
  }
  void entry(const std::string& key, bool& v, const std::string& doc) {
    prm_.declare_entry(key, v ? "true" : "false", dealii::Patterns::Bool(), doc);
  }
  // A comma-separated list of numbers.
  void entry(const std::string& key, std::vector<double>& v, const std::string& doc) {
    std::string text;
    for (const double x : v) text += (text.empty() ? "" : ", ") + format_double(x);
    prm_.declare_entry(key, text, dealii::Patterns::List(dealii::Patterns::Double()), doc);
  }
  // One of the '|'-separated choices.
  void entry(const std::string& key, std::string& v, const std::string& choices,
             const std::string& doc) {
    prm_.declare_entry(key, v, dealii::Patterns::Selection(choices), doc);
  }

 private:
  dealii::ParameterHandler& prm_;
  bool open_ = false;
};

class PrmReader {
 public:
  explicit PrmReader(dealii::ParameterHandler& prm) : prm_(prm) {}
  void section(const std::string& name) {
    close();
    section_ = name;
    prm_.enter_subsection(name);
  }
  void close() {
    if (!section_.empty()) prm_.leave_subsection();
    section_.clear();
  }
  void entry(const std::string& key, double& v, const std::string&) { v = prm_.get_double(key); }
  void entry(const std::string& key, unsigned& v, const std::string&) {
    v = get_unsigned(prm_, section_, key);
  }
  void entry(const std::string& key, bool& v, const std::string&) { v = prm_.get_bool(key); }
  void entry(const std::string& key, std::vector<double>& v, const std::string&) {
    v = get_double_list(prm_, key);
  }
  void entry(const std::string& key, std::string& v, const std::string&, const std::string&) {
    v = prm_.get(key);
  }

 private:
  dealii::ParameterHandler& prm_;
  std::string section_;
};

// The Material section every program has: E and nu.
template <class V>
void material_section(V& v, double& youngs_modulus, double& poisson_ratio,
                      const std::string& nu_doc = "nu [-], in (-1, 0.5)") {
  v.section("Material");
  v.entry("Young's modulus", youngs_modulus, "E [Pa]");
  v.entry("Poisson's ratio", poisson_ratio, nu_doc);
}

// A program's parameters from `file` (entries: see PrmDeclarer); the
// parameter struct's validate() names a broken entry (then ParameterError
// with the file name).
template <class P, class Entries>
P read_parameters(const std::string& file, Entries entries) {
  dealii::ParameterHandler prm;
  P defaults;
  PrmDeclarer declarer(prm);
  entries(declarer, defaults);
  declarer.close();
  parse_prm_file(prm, file);
  P p;
  PrmReader reader(prm);
  entries(reader, p);
  reader.close();
  if (const auto msg = p.validate(); !msg.empty()) throw ParameterError(file + ": " + msg);
  return p;
}

// The documented defaults of a program (what --print-prm shows).
template <class P, class Entries>
std::string default_parameters_text(Entries entries) {
  dealii::ParameterHandler prm;
  P defaults;
  PrmDeclarer declarer(prm);
  entries(declarer, defaults);
  declarer.close();
  std::ostringstream s;
  prm.print_parameters(s, dealii::ParameterHandler::PRM);
  return s.str();
}

}  // namespace fiberdem::fem
