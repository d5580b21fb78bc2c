#pragma once
// Numeric CSV tables for calibration data: a header line naming the columns,
// numeric cells, '#' comment lines. Every error names the file and the line
// (user input tier: a status with a message, no exception).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace fiberdem::calibration {

struct Table {
  std::string path;
  std::vector<std::string> columns;
  int header_line = 0;                    // 1-based line number of the header
  std::vector<std::vector<double>> rows;  // rows[i][j]: row i, column j
  std::vector<int> row_lines;             // 1-based file line of each row
  // key=value pairs of the '#' comment lines before the header (the
  // generator's "true values: kappa=2.5 ... angle=45 deg", or "angle = 45"):
  // what a file says about itself, e.g. the axis angle of `calibrate kappa`.
  struct Meta {
    std::string key, value;
    int line = 0;
  };
  std::vector<Meta> meta;
  const Meta* find_meta(const std::string& key) const {
    for (const auto& m : meta)
      if (m.key == key) return &m;
    return nullptr;
  }

  std::optional<std::size_t> column_index(const std::string& name) const;
  // Values of one column (must exist: check with column_index first).
  std::vector<double> column(const std::string& name) const;
  std::string location(std::size_t row) const;  // "path:line"
};

struct TableResult {
  Table table;
  std::string error;  // empty on success; "path:line: what is wrong" otherwise
  bool ok() const { return error.empty(); }
};

// Reads a CSV file. Blank lines and lines whose first non-blank character is
// '#' are skipped (their key=value pairs kept in Table::meta); the first
// other line is the header. A UTF-8 byte order mark is skipped. Cells are trimmed;
// every data cell must be a finite number. `required` columns must be present.
TableResult read_table(const std::string& path, const std::vector<std::string>& required);

// Same, from text already in memory (`path` is used in messages only).
TableResult parse_table(const std::string& text, const std::string& path,
                        const std::vector<std::string>& required);

}  // namespace fiberdem::calibration
