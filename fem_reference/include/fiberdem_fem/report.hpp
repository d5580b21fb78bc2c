#pragma once
// Plain (deal.II-free) output helpers shared by the FEM reference programs:
// the commented CSV format of data/reference/fem/ and summary.json.
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fiberdem::fem {

// Bad user input (.prm entries, command line): main() prints what() and exits 2.
struct ParameterError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "<key> = <value>: <rule>", what a parameter struct's validate() returns
// for an entry that breaks a rule.
std::string broken_rule(const std::string& key, double value, const std::string& rule);

// "name = value unit" lines written as the CSV's '#' preamble.
using ParameterList = std::vector<std::pair<std::string, std::string>>;

struct CsvTable {
  std::vector<std::string> comments;  // without the leading "# "
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

std::string utc_timestamp();          // ISO 8601, e.g. 2026-12-14T03:10:00Z
std::string dealii_version();         // "9.4.1"
std::string format_double(double v);  // shortest round-trip representation
// The values' format_double, separated by single spaces.
std::string format_doubles(const std::vector<double>& values);

// What every program's result says about its run: the outcome, the mesh and
// the wall time.
struct RunInfo {
  bool success = false;
  std::string message;
  unsigned refinement = 0;
  unsigned n_cells = 0;
  std::uint64_t n_dofs = 0;
  std::string mesh;  // human-readable description
  double wall_time_s = 0.0;

  // Ends the run: its outcome, the message and the wall time.
  void finish(bool ok, std::string why, double wall_time) {
    success = ok;
    message = std::move(why);
    wall_time_s = wall_time;
  }
};

// The result of a run refused before it starts (a parameter's validate() message).
template <class Result>
Result refused_run(std::string message) {
  Result r;
  r.message = std::move(message);
  return r;
}

// The contact programs add the smallest cell and the candidate contact nodes.
struct ContactRunInfo : RunInfo {
  double min_cell_size = 0.0;  // m, near the contact point(s)
  unsigned n_candidates = 0;
};

// The programs that solve contact on a compliance matrix also time the phases:
// mesh + assembly + factorization, the compliance G (one back-substitution per
// candidate), the contact solves (+ finite-body checks).
struct PhasedRunInfo : ContactRunInfo {
  double setup_time_s = 0.0, compliance_time_s = 0.0, contact_time_s = 0.0;
};

// The preamble lines the contact programs' CSVs share after their title: the
// parameters, the refinement, the mesh, the date, deal.II and the wall time.
void add_run_comments(CsvTable& t, const ParameterList& params, const ContactRunInfo& run);

// summary.json of a program, up to its own entries: '{', "program",
// "success" and "message" (the caller goes on with ",\n  \"key\": ...").
void open_summary_json(std::ostream& s, const std::string& program, const RunInfo& run);
// ,"refinement", "cells", "dofs".
void summary_json_mesh(std::ostream& s, const RunInfo& run);
// ,"min_cell_size_m", the wall time, the three phases' times, "contact_candidates".
void summary_json_phases(std::ostream& s, const PhasedRunInfo& run);
// ,"deal_ii" and the opening of "points"; close_summary_json ends the list and the object.
void open_summary_json_points(std::ostream& s);
void close_summary_json(std::ostream& s);

// Throws std::runtime_error when the file cannot be written (I/O tier).
void write_csv(const std::string& path, const CsvTable& table);
void write_text(const std::string& path, const std::string& text);

}  // namespace fiberdem::fem
