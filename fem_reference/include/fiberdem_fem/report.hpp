#pragma once
// Plain (deal.II-free) output helpers shared by the FEM reference programs:
// the commented CSV format of data/reference/fem/ and summary.json.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fiberdem::fem {

// Bad user input (.prm entries, command line): main() prints what() and exits 2.
struct ParameterError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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

// The preamble lines the contact programs' CSVs share after their title: the
// parameters, the refinement, the mesh (Result: refinement, mesh, n_cells,
// n_dofs, min_cell_size, wall_time_s), the date, deal.II and the wall time.
template <class Result>
void add_run_comments(CsvTable& t, const ParameterList& params, const Result& result) {
  for (const auto& [k, v] : params) t.comments.push_back(k + " = " + v);
  t.comments.push_back("refinement = " + std::to_string(result.refinement));
  t.comments.push_back("mesh = " + result.mesh + ", " + std::to_string(result.n_cells) +
                       " cells, " + std::to_string(result.n_dofs) + " DoFs, smallest cell " +
                       format_double(result.min_cell_size) + " m");
  t.comments.push_back("date = " + utc_timestamp());
  t.comments.push_back("deal.II = " + dealii_version());
  t.comments.push_back("wall_time = " + format_double(result.wall_time_s) + " s");
}

// Throws std::runtime_error when the file cannot be written (I/O tier).
void write_csv(const std::string& path, const CsvTable& table);
void write_text(const std::string& path, const std::string& text);

}  // namespace fiberdem::fem
