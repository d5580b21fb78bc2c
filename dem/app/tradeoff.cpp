// `fiberdem tradeoff`: the speed-accuracy study of a compression scene
// (docs/tradeoffs.md). A study file is a sweep file (docs/sweep.md) whose
// [[cases]] carry a `knob` label and one of them is the reference; this
// command runs the sweep, then compares every case with the reference run of
// the same replicate (same seed, same bed when the pour is shared):
//   - relative L2 difference over phi in [phi_lo, phi_hi] of the piston
//     pressure F_p / A on loading and on unloading, of sigma_rr on loading
//     and of the fiber-fiber static-contact fraction on loading;
//   - the replicate-to-replicate scatter of the reference (the same
//     difference between reference replicates: an error below it is noise);
//   - cost: wall and CPU time, steps, ns per element-step (summary.json);
//   - quasi-static indicators on loading: the inertial number
//     I = (v / h) d sqrt(rho / P) (v piston speed, h piston height, d fiber
//     diameter, rho fiber density, P = F_p / A) and the ratio of kinetic to
//     elastic (bond + contact) energy.
// Writes DIR/tradeoff.csv (one row per run) and DIR/tradeoff.md (one table
// per knob); scripts/plot_tradeoff.py draws the Pareto plot from the CSV.
#include "tradeoff.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "fiberdem/io/output.hpp"
#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/io/toml_reader.hpp"
#include "sweep.hpp"

namespace fiberdem::app {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------- [tradeoff]

struct StudyOptions {
  std::string reference = "reference";  // [[cases]] name of the reference
  double phi_lo = 0.25, phi_hi = 0.5;   // comparison window
  int points = 51;                      // grid points in the window
  double smooth = 0.01;                 // phi width of the moving mean (0: interpolate)
};

StudyOptions read_study_options(const fs::path& file) {
  StudyOptions o;
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error&) {
    return o;  // sweep_plan has reported syntax errors already
  }
  const toml::table* t = root["tradeoff"].as_table();
  if (!t) return o;
  io::TableReader r(*t, "tradeoff", file.string());
  r.allow({"reference", "phi", "points", "smooth"});
  r.reject_unknown();
  o.reference = r.string("reference", o.reference);
  if (r.has("phi")) {
    const auto w = r.number_list("phi");
    r.require(w.size() == 2 && w[0] > 0.0 && w[0] < w[1] && w[1] < 1.0, "phi",
              "must be [phi_min, phi_max] with 0 < phi_min < phi_max < 1");
    o.phi_lo = w[0];
    o.phi_hi = w[1];
  }
  o.points = r.integer("points", o.points);
  r.require(o.points >= 5, "points", "must be an integer >= 5 (grid points in the window)");
  o.smooth = r.number("smooth", o.smooth);
  r.require(o.smooth >= 0.0 && o.smooth < 0.2, "smooth",
            "must lie in [0, 0.2) (phi width of the moving mean; 0: interpolate)");
  return o;
}

// ---------------------------------------------------------------- one run

using Table = TimeSeries;

// Curves of one run on the comparison grid (NaN where the run has no data).
struct Curves {
  std::vector<double> p_load, p_unload, srr_load, static_load;
  double inertial_median = kNaN, ke_ratio_median = kNaN, ke_ratio_max = kNaN;
  double phi_max = kNaN;
};

// Linear interpolation of y at x = t along the rows [b, e) whose x moves
// monotonically towards t (the first crossing counts).
double cross(const std::vector<double>& x, const std::vector<double>& y, std::size_t b,
             std::size_t e, double t, bool increasing) {
  for (std::size_t i = b; i + 1 < e; ++i) {
    const double a = x[i], c = x[i + 1];
    const bool in = increasing ? (a <= t && t <= c && a < c) : (a >= t && t >= c && a > c);
    if (in) {
      const double w = (t - a) / (c - a);
      return (1 - w) * y[i] + w * y[i + 1];
    }
  }
  return kNaN;
}

// y at x = t on the rows [b, e): the mean over the rows with |x - t| <= w/2
// (the piston force of a dense bed flickers from row to row; the study
// compares curves, not flicker), else the interpolation.
double sample(const std::vector<double>& x, const std::vector<double>& y, std::size_t b,
              std::size_t e, double t, bool increasing, double w) {
  if (w > 0.0) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = b; i < e; ++i)
      if (std::abs(x[i] - t) <= 0.5 * w && std::isfinite(y[i])) {
        sum += y[i];
        ++n;
      }
    if (n > 0) return sum / n;
  }
  return cross(x, y, b, e, t, increasing);
}

struct SceneFacts {
  double area = kNaN;      // piston area pi R^2 (container radius)
  double diameter = kNaN;  // fiber diameter 2r
  double density = kNaN;   // fiber density
};

SceneFacts scene_facts(const SweepCase& c) {
  SceneFacts f;
  const Scene sc = load_scene(c.scene, c.sets);
  for (const auto& w : sc.walls)
    if (w.kind == Wall::Kind::cylinder) f.area = kPi * w.radius * w.radius;
  if (!sc.fibers.empty()) {
    f.diameter = 2.0 * sc.fibers.front().radius;
    f.density = sc.materials.at(static_cast<std::size_t>(sc.fibers.front().material)).density;
  }
  return f;
}

Curves curves_of(const Table& ts, const std::vector<double>& grid, const std::string& piston,
                 const SceneFacts& f, double lo, double hi, double w) {
  Curves cv;
  const std::size_t n = grid.size();
  cv.p_load.assign(n, kNaN);
  cv.p_unload.assign(n, kNaN);
  cv.srr_load.assign(n, kNaN);
  cv.static_load.assign(n, kNaN);
  const int ip = ts.col(piston + "_position_m"), iF = ts.col(piston + "_force_N"),
            iphi = ts.col("solid_fraction"), isrr = ts.col("wall_sigma_rr_Pa"),
            ist = ts.col("ff_static_fraction"), it = ts.col("time_s"),
            ike = ts.col("kinetic_energy_J"), ib = ts.col("bond_energy_J"),
            ic = ts.col("contact_energy_J");
  if (ts.rows.size() < 2 || ip < 0 || iF < 0 || iphi < 0) return cv;
  const auto column = [&](int c) {
    std::vector<double> v;
    for (const auto& r : ts.rows) v.push_back(c >= 0 ? r[static_cast<std::size_t>(c)] : kNaN);
    return v;
  };
  const auto pos = column(ip), force = column(iF), phi = column(iphi), srr = column(isrr),
             st = column(ist), t = column(it), ke = column(ike), eb = column(ib), ec = column(ic);
  std::vector<double> pressure(force.size());
  for (std::size_t i = 0; i < force.size(); ++i) pressure[i] = force[i] / f.area;
  // Loading: up to the lowest piston position; unloading: after it.
  const std::size_t turn =
      static_cast<std::size_t>(std::min_element(pos.begin(), pos.end()) - pos.begin());
  cv.phi_max = phi[turn];
  const double lowest =
      *std::min_element(phi.begin() + static_cast<std::ptrdiff_t>(turn), phi.end());
  for (std::size_t k = 0; k < n; ++k) {
    // A grid point beyond the branch's reach stays undefined.
    const bool on_load = grid[k] <= phi[turn];
    if (on_load) {
      cv.p_load[k] = sample(phi, pressure, 0, turn + 1, grid[k], true, w);
      cv.srr_load[k] = sample(phi, srr, 0, turn + 1, grid[k], true, w);
      cv.static_load[k] = sample(phi, st, 0, turn + 1, grid[k], true, w);
    }
    if (on_load && grid[k] >= lowest)
      cv.p_unload[k] = sample(phi, pressure, turn, phi.size(), grid[k], false, w);
  }
  // Quasi-static indicators over the loading rows in the window.
  std::vector<double> inertial, ratio;
  for (std::size_t i = 1; i <= turn; ++i) {
    if (!(phi[i] >= lo && phi[i] <= hi)) continue;
    const double dt = t[i] - t[i - 1];
    const double v = dt > 0.0 ? std::abs(pos[i] - pos[i - 1]) / dt : kNaN;
    const double P = pressure[i];
    if (std::isfinite(v) && P > 0.0 && pos[i] > 0.0)
      inertial.push_back(v / pos[i] * f.diameter * std::sqrt(f.density / P));
    const double el = eb[i] + ec[i];
    if (el > 0.0 && std::isfinite(ke[i])) ratio.push_back(ke[i] / el);
  }
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return kNaN;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  cv.inertial_median = median(inertial);
  cv.ke_ratio_median = median(ratio);
  if (!ratio.empty()) cv.ke_ratio_max = *std::max_element(ratio.begin(), ratio.end());
  return cv;
}

// Relative L2 difference of a against b over the grid points where both are
// defined; NaN with fewer than 5 common points.
double rel_l2(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0.0, den = 0.0;
  int m = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) continue;
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += b[i] * b[i];
    ++m;
  }
  if (m < 5 || den <= 0.0) return kNaN;
  return std::sqrt(num / den);
}

constexpr std::size_t kMetrics = 4;
const char* const kMetricNames[kMetrics] = {"F_p/A loading", "F_p/A unloading", "sigma_rr loading",
                                            "static fraction loading"};

std::array<double, kMetrics> errors(const Curves& a, const Curves& b) {
  return {rel_l2(a.p_load, b.p_load), rel_l2(a.p_unload, b.p_unload),
          rel_l2(a.srr_load, b.srr_load), rel_l2(a.static_load, b.static_load)};
}

// Mean of a / b over the grid points where both are defined and b > 0: the
// sign of an error (1.2 = the case's curve 20 % above the reference).
double mean_ratio(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  int m = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i]) && b[i] > 0.0) {
      sum += a[i] / b[i];
      ++m;
    }
  return m >= 5 ? sum / m : kNaN;
}

struct Run {
  const SweepCase* c = nullptr;
  double ratio_load = kNaN;  // mean ratio of F_p/A on loading to the reference's
  std::string status = "NOT_RUN";
  double wall = kNaN, cpu = kNaN, steps = kNaN, ns = kNaN, cpu_ns = kNaN;
  bool ok = false;
  Curves cv;
  std::array<double, kMetrics> err{kNaN, kNaN, kNaN, kNaN};
};

// x with `prec` significant digits; prec < 0: fixed with -prec - 1 decimals.
std::string num(double x, int prec = 4) {
  if (!std::isfinite(x)) return "";
  char b[64];
  if (prec >= 0)
    std::snprintf(b, sizeof b, "%.*g", prec, x);
  else
    std::snprintf(b, sizeof b, "%.*f", -prec - 1, x);
  return b;
}

std::string pct(double x) {
  if (!std::isfinite(x)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, x < 0.001 ? "%.2g %%" : "%.2f %%", 100.0 * x);
  return b;
}

std::string setting_of(const SweepCase& c) {
  std::string s;
  for (const auto& [k, v] : c.labels) s += (s.empty() ? "" : ", ") + k + " = " + v;
  return s.empty() ? "(reference)" : s;
}

// The reference's replicate-to-replicate scatter of each metric.
struct Scatter {
  std::array<double, kMetrics> mean{}, max{};
  std::array<int, kMetrics> n{};
};

// "yes" when every finite error is within the reference's mean scatter,
// "no" when one is not, "" when nothing compares.
std::string within(const std::array<double, kMetrics>& e, const Scatter& sc) {
  bool any = false;
  for (std::size_t m = 0; m < kMetrics; ++m) {
    if (!std::isfinite(e[m]) || !std::isfinite(sc.mean[m])) continue;
    any = true;
    if (e[m] > sc.mean[m]) return std::string("no");
  }
  return std::string(any ? "yes" : "");
}

// Every case of the plan: its summary.json and, when it succeeded, its curves.
std::vector<Run> load_runs(const SweepPlan& plan, const std::vector<double>& grid,
                           const StudyOptions& so) {
  std::vector<Run> runs;
  for (const auto& c : plan.cases) {
    Run r;
    r.c = &c;
    const fs::path d(c.dir);
    if (fs::exists(d / "summary.json")) {
      try {
        std::ifstream in(d / "summary.json");
        const auto js = nlohmann::json::parse(in);
        r.status = js.value("status", "UNKNOWN");
        // Wall-clock and CPU figures live in summary.json's "timing" section.
        const nlohmann::json tm = js.contains("timing") ? js["timing"] : nlohmann::json::object();
        r.wall = tm.value("wall_time_s", kNaN);
        r.cpu = tm.value("cpu_time_s", kNaN);
        r.steps = js.value("steps", kNaN);
        r.ns = tm.value("ns_per_element_step", kNaN);
        r.cpu_ns = tm.value("cpu_ns_per_element_step", kNaN);
      } catch (const std::exception&) {
        r.status = "UNREADABLE";
      }
    }
    r.ok = r.status == "SUCCESS";
    if (r.ok)
      r.cv = curves_of(read_timeseries((d / "timeseries.csv").string()), grid, plan.piston,
                       scene_facts(c), so.phi_lo, so.phi_hi, so.smooth);
    runs.push_back(std::move(r));
  }
  return runs;
}

// Each run's errors against the reference run of its replicate; returns the
// reference runs by replicate.
std::map<int, const Run*> compare_with_reference(std::vector<Run>& runs, const StudyOptions& so) {
  // The reference run of each replicate.
  std::map<int, const Run*> ref;
  for (const auto& r : runs)
    if (r.ok && r.c->case_name == so.reference) ref[r.c->replicate] = &r;
  for (auto& r : runs)
    if (r.ok && r.c->case_name != so.reference) {
      const auto it = ref.find(r.c->replicate);
      if (it != ref.end()) {
        r.err = errors(r.cv, it->second->cv);
        r.ratio_load = mean_ratio(r.cv.p_load, it->second->cv.p_load);
      }
    }
  return ref;
}

// Scatter: every pair of reference replicates (each way: both as base).
Scatter reference_scatter(const std::map<int, const Run*>& ref) {
  Scatter sc;
  for (const auto& [ka, a] : ref)
    for (const auto& [kb, b] : ref) {
      if (ka == kb) continue;
      const auto e = errors(a->cv, b->cv);
      for (std::size_t m = 0; m < kMetrics; ++m)
        if (std::isfinite(e[m])) {
          sc.mean[m] += e[m];
          sc.max[m] = std::max(sc.max[m], e[m]);
          ++sc.n[m];
        }
    }
  for (std::size_t m = 0; m < kMetrics; ++m) sc.mean[m] = sc.n[m] ? sc.mean[m] / sc.n[m] : kNaN;
  if (!sc.n[0])
    for (std::size_t m = 0; m < kMetrics; ++m) sc.max[m] = kNaN;
  return sc;
}

// tradeoff.csv: one row per run, then the scatter rows.
std::string tradeoff_csv(const std::vector<Run>& runs, const StudyOptions& so, const Scatter& sc) {
  std::ostringstream csv;
  csv << "knob,case,replicate,setting,status,wall_time_s,cpu_time_s,steps,ns_per_element_step,"
         "cpu_ns_per_element_step,phi_max,err_pressure_loading,err_pressure_unloading,"
         "err_sigma_rr_loading,err_static_fraction_loading,within_scatter,inertial_number_median,"
         "ke_over_elastic_median,ke_over_elastic_max,pressure_ratio_loading\n";
  for (const auto& r : runs) {
    const bool is_ref = r.c->case_name == so.reference;
    csv << csv_field(is_ref ? "reference" : r.c->knob) << "," << csv_field(r.c->case_name) << ","
        << r.c->replicate << "," << csv_field(setting_of(*r.c)) << "," << r.status << ","
        << num(r.wall, 6) << "," << num(r.cpu, 6) << "," << num(r.steps, -1) << "," << num(r.ns, 6)
        << "," << num(r.cpu_ns, 6) << "," << num(r.cv.phi_max) << ",";
    for (std::size_t m = 0; m < kMetrics; ++m) csv << num(r.err[m], 6) << ",";
    csv << (is_ref ? "" : within(r.err, sc)) << "," << num(r.cv.inertial_median, 4) << ","
        << num(r.cv.ke_ratio_median, 4) << "," << num(r.cv.ke_ratio_max, 4) << ","
        << num(r.ratio_load, 4) << "\n";
  }
  // The reference's replicate scatter as two rows of the same columns.
  for (int which = 0; which < 2; ++which) {
    const auto& v = which == 0 ? sc.mean : sc.max;
    csv << (which == 0 ? "scatter_mean" : "scatter_max") << ",,,\"" << sc.n[0]
        << " ordered pairs of reference replicates\",,,,,,,,";
    for (std::size_t m = 0; m < kMetrics; ++m) csv << num(v[m], 6) << ",";
    csv << ",,,,\n";
  }
  return csv.str();
}

// tradeoff.md: the reference table, then one table per knob.
std::string tradeoff_md(const TradeoffOptions& opt, const std::string& out, const SweepPlan& plan,
                        const StudyOptions& so, const std::vector<Run>& runs, const Scatter& sc) {
  std::ostringstream md;
  md << "# Speed-accuracy study: " << plan.title << "\n\n"
     << "Written by `fiberdem tradeoff " << opt.file << "` (folder `" << out << "`). Errors: "
     << "relative L2 difference against the reference run of the same replicate over solid "
        "fraction "
     << num(so.phi_lo) << "-" << num(so.phi_hi) << " (" << so.points
     << " points; F_p/A = piston pressure; each curve is the moving mean over a solid-fraction "
        "width of "
     << num(so.smooth)
     << "). Scatter: the same difference between reference "
        "replicates (mean of "
     << sc.n[0]
     << " ordered pairs). Cost: wall and CPU time of the run (one thread). "
        "F_p/A ratio: mean ratio of the loading "
        "curve to the reference's (the sign of the error). I: median inertial number "
        "on loading; KE/E: median (max) ratio of kinetic to elastic energy on "
        "loading.\n\n";
  md << "## Reference\n\n| replicate | status | wall s | CPU s | steps | ns/element-step (CPU) | "
        "phi max | I | KE/E |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs)
    if (r.c->case_name == so.reference)
      md << "| " << r.c->replicate << " | " << r.status << " | " << num(r.wall, 3) << " | "
         << num(r.cpu, 3) << " | " << num(r.steps, -1) << " | " << num(r.ns, -1) << " ("
         << num(r.cpu_ns, -1) << ") | " << num(r.cv.phi_max, -4) << " | "
         << num(r.cv.inertial_median, 2) << " | " << num(r.cv.ke_ratio_median, 2) << " ("
         << num(r.cv.ke_ratio_max, 2) << ") |\n";
  md << "\nReplicate scatter (mean / max):";
  for (std::size_t m = 0; m < kMetrics; ++m)
    md << (m ? ";" : "") << " " << kMetricNames[m] << " " << pct(sc.mean[m]) << " / "
       << pct(sc.max[m]);
  md << ".\n";
  std::vector<std::string> knobs;
  for (const auto& r : runs)
    if (r.c->case_name != so.reference &&
        std::find(knobs.begin(), knobs.end(), r.c->knob) == knobs.end())
      knobs.push_back(r.c->knob);
  for (const auto& k : knobs) {
    md << "\n## " << (k.empty() ? "other cases" : k) << "\n\n"
       << "| setting | rep | status | wall s | CPU s | steps | ns/element-step (CPU) | "
          "F_p/A load | F_p/A unload | sigma_rr | static fraction | within scatter? | F_p/A ratio "
          "| I | "
          "KE/E |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : runs) {
      if (r.c->case_name == so.reference || r.c->knob != k) continue;
      md << "| " << setting_of(*r.c) << " | " << r.c->replicate << " | " << r.status << " | "
         << num(r.wall, 3) << " | " << num(r.cpu, 3) << " | " << num(r.steps, -1) << " | "
         << num(r.ns, -1) << " (" << num(r.cpu_ns, -1) << ") | ";
      for (std::size_t m = 0; m < kMetrics; ++m) md << pct(r.err[m]) << " | ";
      md << within(r.err, sc) << " | " << num(r.ratio_load, 3) << " | "
         << num(r.cv.inertial_median, 2) << " | " << num(r.cv.ke_ratio_median, 2) << " ("
         << num(r.cv.ke_ratio_max, 2) << ") |\n";
    }
  }
  return md.str();
}

}  // namespace

int cmd_tradeoff(const TradeoffOptions& opt) {
  const fs::path file(opt.file);
  const std::string out =
      opt.out.empty() ? (fs::path("out") / "tradeoff" / file.stem()).string() : opt.out;
  const StudyOptions so = read_study_options(file);
  const SweepPlan plan = sweep_plan(opt.file, out);
  bool have_ref = false;
  for (const auto& c : plan.cases) have_ref = have_ref || c.case_name == so.reference;
  if (!have_ref)
    throw InputError(opt.file + ": tradeoff.reference: no [[cases]] entry is named '" +
                     so.reference + "' (the reference run)");
  int sweep_rc = 0;
  if (!opt.analyze_only) {
    SweepOptions sw;
    sw.file = opt.file;
    sw.out = out;
    sw.jobs = opt.jobs;
    sweep_rc = cmd_sweep(sw);
    if (sweep_rc == 2) return 2;
    if (is_sweep_worker()) return sweep_rc;  // under mpirun rank 0 tabulates
  }

  std::vector<double> grid;
  for (int i = 0; i < so.points; ++i)
    grid.push_back(so.phi_lo + (so.phi_hi - so.phi_lo) * i / (so.points - 1));
  std::vector<Run> runs = load_runs(plan, grid, so);
  const Scatter sc = reference_scatter(compare_with_reference(runs, so));
  const std::string csv = tradeoff_csv(runs, so, sc);
  fs::create_directories(out);
  write_file_atomic(fs::path(out) / "tradeoff.csv", csv);
  write_file_atomic(fs::path(out) / "tradeoff.md", tradeoff_md(opt, out, plan, so, runs, sc));
  std::printf("tradeoff: %s, %s\n", (fs::path(out) / "tradeoff.csv").string().c_str(),
              (fs::path(out) / "tradeoff.md").string().c_str());
  int missing = 0;
  for (const auto& r : runs) missing += r.ok ? 0 : 1;
  if (missing) std::printf("tradeoff: %d run(s) did not finish with SUCCESS\n", missing);
  return (sweep_rc != 0 || missing) ? 1 : 0;
}

}  // namespace fiberdem::app
