// DIR/sweep.csv (docs/sweep.md, "The table").
#include "sweep/table.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fiberdem/io/output.hpp"
#include "sweep/metrics.hpp"

namespace fiberdem::app {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

namespace sweep {

namespace {

std::string csv_num(double x) {
  if (!std::isfinite(x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.8g", x);
  return buf;
}

std::string phi_label(double p) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, p);
  return std::string(buf, r.ptr);
}

}  // namespace

void write_table(const Spec& s, const std::vector<Job>& jobs, const fs::path& dir) {
  std::ostringstream os;
  std::vector<std::string> head = {"case", "replicate"};
  if (s.has_cases_block) head.push_back("cases_name");
  for (const auto& k : s.param_keys) head.push_back(k);
  head.insert(head.end(), {"status", "message", "wall_time_s", "simulated_time_s"});
  if (s.pour) head.insert(head.end(), {"bed_height_m", "bed_solid_fraction"});
  head.insert(head.end(), {"phi_start", "phi_max_loading", "max_piston_force_N"});
  for (double p : s.phis) head.push_back("piston_force_N_at_phi_" + phi_label(p));
  for (double p : s.phis) head.push_back("sigma_rr_Pa_at_phi_" + phi_label(p));
  const std::string win = phi_label(s.window_lo) + "_" + phi_label(s.window_hi);
  head.push_back("mean_stress_ratio_phi_" + win);
  head.push_back("mean_ff_static_fraction_phi_" + win);
  for (std::size_t i = 0; i < head.size(); ++i) os << (i ? "," : "") << csv_field(head[i]);
  os << "\n";
  for (const auto& j : jobs) {
    if (j.is_pour) continue;
    std::vector<std::string> row = {j.name, std::to_string(j.replicate)};
    if (s.has_cases_block) row.push_back(j.case_name);
    for (const auto& k : s.param_keys) {
      std::string v;
      for (const auto& o : j.sets)
        if (o.key == k) v = o.label;
      row.push_back(v);
    }
    std::string status = "NOT_RUN", message;
    double wall = kNaN, simt = kNaN;
    if (fs::exists(j.dir / "summary.json")) {
      try {
        std::ifstream in(j.dir / "summary.json");
        const auto js = nlohmann::json::parse(in);
        status = js.value("status", "UNKNOWN");
        message = js.value("message", "");
        // Wall-clock figures live in summary.json's "timing" section.
        wall = js.contains("timing") ? js["timing"].value("wall_time_s", kNaN) : kNaN;
        simt = js.value("simulated_time_s", kNaN);
      } catch (const std::exception&) {
        status = "UNREADABLE";
      }
    } else if (j.state == Job::State::failed) {
      status = "FAILURE";
      message = j.note;
    }
    row.insert(row.end(), {status, message, csv_num(wall), csv_num(simt)});
    if (s.pour) {
      double h = kNaN, phi = kNaN;
      const fs::path ps = jobs[static_cast<std::size_t>(j.pour_index)].dir / "summary.json";
      if (fs::exists(ps)) {
        try {
          std::ifstream in(ps);
          const auto js = nlohmann::json::parse(in);
          if (js.contains("bed")) {
            h = js["bed"].value("height_m", kNaN);
            phi = js["bed"].value("solid_fraction", kNaN);
          }
        } catch (const std::exception&) {
        }
      }
      row.push_back(csv_num(h));
      row.push_back(csv_num(phi));
    }
    const Metrics m = compute_metrics(s, read_timeseries((j.dir / "timeseries.csv").string()));
    row.insert(row.end(), {csv_num(m.phi_start), csv_num(m.phi_max), csv_num(m.fp_max)});
    for (double v : m.fp_at) row.push_back(csv_num(v));
    for (double v : m.srr_at) row.push_back(csv_num(v));
    row.push_back(csv_num(m.ratio_mean));
    row.push_back(csv_num(m.static_mean));
    for (std::size_t i = 0; i < row.size(); ++i) os << (i ? "," : "") << csv_field(row[i]);
    os << "\n";
  }
  write_file_atomic(dir / "sweep.csv", os.str());
}

}  // namespace sweep
}  // namespace fiberdem::app
