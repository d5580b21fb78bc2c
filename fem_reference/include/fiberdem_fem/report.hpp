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

std::string utc_timestamp();     // ISO 8601, e.g. 2026-12-14T03:10:00Z
std::string dealii_version();    // "9.4.1"
std::string format_double(double v);  // shortest round-trip representation

// Throws std::runtime_error when the file cannot be written (I/O tier).
void write_csv(const std::string& path, const CsvTable& table);
void write_text(const std::string& path, const std::string& text);

}  // namespace fiberdem::fem
