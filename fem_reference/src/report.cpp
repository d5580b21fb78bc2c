#include "fiberdem_fem/report.hpp"

#include <deal.II/base/config.h>

#include <charconv>
#include <chrono>
#include <ctime>
#include <fstream>

namespace fiberdem::fem {

std::string utc_timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string dealii_version() { return DEAL_II_PACKAGE_VERSION; }

std::string format_double(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string broken_rule(const std::string& key, double value, const std::string& rule) {
  return key + " = " + format_double(value) + ": " + rule;
}

std::string format_doubles(const std::vector<double>& values) {
  std::string text;
  for (const double v : values) {
    if (!text.empty()) text.push_back(' ');
    text.append(format_double(v));
  }
  return text;
}

void add_run_comments(CsvTable& t, const ParameterList& params, const ContactRunInfo& run) {
  for (const auto& [k, v] : params) t.comments.push_back(k + " = " + v);
  t.comments.push_back("refinement = " + std::to_string(run.refinement));
  t.comments.push_back("mesh = " + run.mesh + ", " + std::to_string(run.n_cells) + " cells, " +
                       std::to_string(run.n_dofs) + " DoFs, smallest cell " +
                       format_double(run.min_cell_size) + " m");
  t.comments.push_back("date = " + utc_timestamp());
  t.comments.push_back("deal.II = " + dealii_version());
  t.comments.push_back("wall_time = " + format_double(run.wall_time_s) + " s");
}

void open_summary_json(std::ostream& s, const std::string& program, const RunInfo& run) {
  s << "{\n  \"program\": \"" << program
    << "\",\n  \"success\": " << (run.success ? "true" : "false") << ",\n  \"message\": \""
    << run.message << "\"";
}

void summary_json_mesh(std::ostream& s, const RunInfo& run) {
  s << ",\n  \"refinement\": " << run.refinement << ",\n  \"cells\": " << run.n_cells
    << ",\n  \"dofs\": " << run.n_dofs;
}

void summary_json_phases(std::ostream& s, const PhasedRunInfo& run) {
  s << ",\n  \"min_cell_size_m\": " << format_double(run.min_cell_size)
    << ",\n  \"wall_time_s\": " << format_double(run.wall_time_s)
    << ",\n  \"setup_time_s\": " << format_double(run.setup_time_s)
    << ",\n  \"compliance_time_s\": " << format_double(run.compliance_time_s)
    << ",\n  \"contact_time_s\": " << format_double(run.contact_time_s)
    << ",\n  \"contact_candidates\": " << run.n_candidates;
}

void open_summary_json_points(std::ostream& s) {
  s << ",\n  \"deal_ii\": \"" << dealii_version() << "\",\n  \"points\": [";
}

void close_summary_json(std::ostream& s) { s << "\n  ]\n}\n"; }

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot open " + path + " for writing");
  out << text;
  if (!out) throw std::runtime_error("error while writing " + path);
}

void write_csv(const std::string& path, const CsvTable& table) {
  std::string text;
  for (const auto& c : table.comments) text += "# " + c + "\n";
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    if (i) text += ',';
    text += table.header[i];
  }
  text += "\n";
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) text += ',';
      text += format_double(row[i]);
    }
    text += "\n";
  }
  write_text(path, text);
}

}  // namespace fiberdem::fem
