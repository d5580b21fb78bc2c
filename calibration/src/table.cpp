#include "fiberdem/calibration/table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <system_error>

namespace fiberdem::calibration {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();  // trailing empty cell
  return cells;
}

std::optional<double> parse_number(const std::string& cell) {
  if (cell.empty()) return std::nullopt;
  const char* begin = cell.data();
  const char* end = begin + cell.size();
  if (*begin == '+') ++begin;  // from_chars does not accept a leading '+'
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + v[i];
  return out;
}

}  // namespace

std::optional<std::size_t> Table::column_index(const std::string& name) const {
  for (std::size_t j = 0; j < columns.size(); ++j) {
    if (columns[j] == name) return j;
  }
  return std::nullopt;
}

std::vector<double> Table::column(const std::string& name) const {
  const std::size_t j = column_index(name).value();
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[j]);
  return out;
}

std::string Table::location(std::size_t row) const {
  return path + ":" + std::to_string(row_lines.at(row));
}

TableResult parse_table(const std::string& text, const std::string& path,
                        const std::vector<std::string>& required) {
  TableResult res;
  Table& t = res.table;
  t.path = path;
  // A UTF-8 byte order mark (spreadsheet exports) is not part of the header.
  const bool bom = text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0;
  std::istringstream in(bom ? text.substr(3) : text);
  std::string raw;
  int line_no = 0;
  static const std::regex kv(R"(([A-Za-z_][A-Za-z0-9_]*)\s*=\s*([^\s,;]+))");
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (!line.empty() && line.front() == '#' && t.columns.empty()) {
      for (std::sregex_iterator it(line.begin(), line.end(), kv), end; it != end; ++it)
        t.meta.push_back({(*it)[1].str(), (*it)[2].str(), line_no});
      continue;
    }
    if (line.empty() || line.front() == '#') continue;
    const auto cells = split_cells(line);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (t.columns.empty()) {
      for (const auto& c : cells) {
        if (c.empty()) {
          res.error = where + "empty column name in header '" + line + "'";
          return res;
        }
      }
      t.columns = cells;
      t.header_line = line_no;
      continue;
    }
    if (cells.size() != t.columns.size()) {
      res.error = where + "expected " + std::to_string(t.columns.size()) + " cells (" +
                  join(t.columns) + "), found " + std::to_string(cells.size());
      return res;
    }
    std::vector<double> row;
    row.reserve(cells.size());
    for (std::size_t j = 0; j < cells.size(); ++j) {
      const auto v = parse_number(cells[j]);
      if (!v) {
        res.error =
            where + "column '" + t.columns[j] + "': '" + cells[j] + "' is not a finite number";
        return res;
      }
      row.push_back(*v);
    }
    t.rows.push_back(std::move(row));
    t.row_lines.push_back(line_no);
  }
  if (t.columns.empty()) {
    res.error = path + ":" + std::to_string(line_no) + ": no header line (expected columns " +
                join(required) + ")";
    return res;
  }
  for (const auto& name : required) {
    if (!t.column_index(name)) {
      res.error = path + ":" + std::to_string(t.header_line) + ": missing column '" + name +
                  "' (header has: " + join(t.columns) + "; required: " + join(required) + ")";
      return res;
    }
  }
  return res;
}

TableResult read_table(const std::string& path, const std::vector<std::string>& required) {
  std::ifstream in(path);
  if (!in) {
    TableResult res;
    res.table.path = path;
    res.error = path + ": cannot open file";
    return res;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  return parse_table(buf.str(), path, required);
}

}  // namespace fiberdem::calibration
