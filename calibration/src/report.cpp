#include "fiberdem/calibration/report.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "fiberdem/resources.hpp"

namespace fiberdem::calibration {
namespace {

// %.<precision>g, or %.<precision>f with fixed = true.
std::string fmt(double v, int precision, bool fixed = false) {
  char buf[96];
  if (fixed) {
    std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  } else {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  }
  return buf;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string curve_label(const ForceCurve& c) {
  if (c.law == CurveLaw::hemisphere_hemisphere) return "hemisphere-hemisphere (Eq. 16)";
  if (c.angle_rad == 0.5 * pi) return "crossed cylinders (Eq. 19)";
  return "skewed cylinders " + fmt(c.angle_rad * 180.0 / pi, 4) + " deg (Eq. 21)";
}

// Calls the plot script; warns and returns when python or the script is missing.
void run_plot(const std::string& kind, const std::string& dir, const std::string& title,
              std::ostream& warn) {
  const std::string python = FIBERDEM_PYTHON;
  const std::string script = (find_resources().calibration_scripts() / "plot_fit.py").string();
  if (python.empty() || access(python.c_str(), X_OK) != 0) {
    warn << "warning: python3 (" << (python.empty() ? "not found at configure time" : python)
         << ") is not available: fit.png skipped\n";
    return;
  }
  if (access(script.c_str(), R_OK) != 0) {
    warn << "warning: " << script << " not found: fit.png skipped\n";
    return;
  }
  const std::string cmd = shell_quote(python) + " " + shell_quote(script) + " --kind " + kind +
                          " --dir " + shell_quote(dir) + " --title " + shell_quote(title);
  if (std::system(cmd.c_str()) != 0) {
    warn << "warning: the plot script failed (is matplotlib installed?): fit.png skipped\n";
  }
}

// The Ceres summary, the data file and the command line of result.json.
void add_run_info(nlohmann::json& j, const std::string& brief, int iterations, double solve_time_s,
                  const std::string* data, const std::string& command) {
  j["ceres"] = {{"brief", brief}, {"iterations", iterations}, {"solve_time_s", solve_time_s}};
  if (data) j["data"] = *data;
  j["command"] = command;
}

// A fitted parameter in result.json: NAME, NAME_std, NAME_ci95 (Student t),
// and the sample behind it: n_points, dof = n_points - n_parameters, the t
// quantile. (nlohmann::json objects are key-sorted: the order of the calls
// does not change the file.)
void add_estimate(nlohmann::json& j, const std::string& name, double value, double std_error,
                  const std::array<double, 2>& ci95, int n_points, int n_parameters,
                  double t_quantile) {
  j[name] = value;
  j[name + "_std"] = std_error;
  j[name + "_ci95"] = {ci95[0], ci95[1]};
  j["n_points"] = n_points;
  j["dof"] = n_points - n_parameters;
  j["t_quantile_975"] = t_quantile;
}

// "<name> = v +- std (<n> <what>)", the title of fit.png.
std::string plot_title(const std::string& name, double v, double std_error, int n,
                       const std::string& what) {
  return name + " = " + fmt(v, 4) + " +- " + fmt(std_error, 2) + " (" + std::to_string(n) + " " +
         what + ")";
}

// "  95% interval = [lo, hi] (Student t, <dof> dof" (the caller ends the line).
void print_interval(std::ostream& out, const std::array<double, 2>& ci, int dof) {
  out << "  95% interval = [" << fmt(ci[0], 6) << ", " << fmt(ci[1], 6) << "] (Student t, " << dof
      << " dof";
}

// "  <name> = v +- std (std error)".
void print_estimate(std::ostream& out, const char* name, double v, double std_error) {
  out << "  " << name << " = " << fmt(v, 6) << " +- " << fmt(std_error, 3) << " (std error)\n";
}

}  // namespace

void print_kappa_result(std::ostream& out, const std::vector<ForceCurve>& curves,
                        const KappaFitOptions& o, const KappaFitResult& r) {
  out << "kappa fit: " << r.n_points << " points in " << curves.size() << " curve(s), "
      << r.n_parameters << " parameter(s), loss " << to_string(o.loss) << '\n';
  for (const auto& c : curves)
    out << "  " << c.source << ": " << curve_label(c) << ", " << c.size() << " points\n";
  print_estimate(out, "kappa       ", r.kappa, r.kappa_std);
  print_interval(out, r.kappa_ci95, r.n_points - r.n_parameters);
  out << ", t = " << fmt(r.t_quantile, 4, true) << ")\n";
  if (r.correlation) {
    out << "  E_c          = " << fmt(r.youngs, 6) << " +- " << fmt(r.youngs_std, 3)
        << " Pa, corr(kappa, E_c) = " << fmt(*r.correlation, 4, true) << '\n';
  }
  out << "  residual RMS = " << fmt(r.rms_residual_n, 4) << " N";
  if (r.weighted)
    out << ", reduced chi^2 = " << fmt(r.reduced_chi2, 3, true) << " (sigma from force_std_N)";
  else
    out << ", s = " << fmt(r.residual_sigma, 4) << " N (covariance scaled by s^2)";
  out << '\n';
  if (o.loss != LossKind::none) out << "  robust loss scale = " << fmt(r.loss_scale, 4) << '\n';
  out << "  Ceres: " << r.ceres_brief << ", " << r.iterations << " iterations, "
      << fmt(r.solve_time_s, 3) << " s\n";
}

void print_damping_result(std::ostream& out, const RestitutionData& d, const DampingFitOptions& o,
                          const DampingFitResult& r) {
  out << "beta_c fit: " << r.n_points << " impacts from " << d.source
      << " (hemisphere-hemisphere, Eqs. 16 + 27, velocity Verlet dt = " << fmt(o.model.dt, 3)
      << " s, m* = " << fmt(o.model.effective_mass(), 4) << " kg)\n";
  print_estimate(out, "beta_c      ", r.beta_c, r.beta_std);
  print_interval(out, r.beta_ci95, r.n_points - 1);
  out << ")\n";
  out << "  residual RMS = " << fmt(r.rms_residual, 4);
  if (r.weighted) out << ", reduced chi^2 = " << fmt(r.reduced_chi2, 3, true);
  out << '\n';
  out << "  Ceres: " << r.ceres_brief << ", " << r.forward_simulations << " forward simulations ("
      << (o.method == DiffMethod::ridders ? "Ridders" : "central") << " differences), "
      << fmt(r.solve_time_s, 3) << " s\n";
}

void print_bond_damping_result(std::ostream& out, const DecayData& d,
                               const BondDampingFitOptions& o, const BondDampingFitResult& r) {
  out << "beta_b fit: " << r.n_points << " tip displacements from " << d.source
      << " (cantilever ring-down, Eqs. 3-10, " << o.model.nodes << " nodes, dt = " << fmt(r.dt, 3)
      << " s)\n";
  print_estimate(out, "beta_b      ", r.beta_b, r.beta_std);
  print_interval(out, r.beta_ci95, r.n_points - 2);
  out << ")\n";
  out << "  v0 (tip)     = " << fmt(r.tip_speed, 6) << " +- " << fmt(r.tip_speed_std, 3)
      << " m/s, corr(beta_b, v0) = " << fmt(r.correlation, 4, true) << '\n';
  out << "  residual RMS = " << fmt(r.rms_residual_m, 4) << " m\n";
  out << "  Ceres: " << r.ceres_brief << ", " << r.forward_simulations << " forward simulations, "
      << fmt(r.solve_time_s, 3) << " s\n";
}

namespace {
nlohmann::json kappa_json(const std::vector<ForceCurve>& curves, const KappaFitOptions& o,
                          const KappaFitResult& r, const std::string& command) {
  nlohmann::json j;
  add_estimate(j, "kappa", r.kappa, r.kappa_std, r.kappa_ci95, r.n_points, r.n_parameters,
               r.t_quantile);
  j["rms_residual_N"] = r.rms_residual_n;
  j["n_parameters"] = r.n_parameters;
  j["weighted"] = r.weighted;
  j["covariance_scaled_by_s2"] = r.covariance_scaled;
  j["residual_sigma"] = r.residual_sigma;
  j["reduced_chi2"] = r.reduced_chi2;
  j["loss"] = std::string(to_string(o.loss));
  j["loss_scale"] = r.loss_scale;
  j["fit_modulus"] = o.fit_modulus;
  j["youngs_Pa"] = r.youngs;
  j["youngs_std_Pa"] = r.youngs_std;
  j["correlation_kappa_youngs"] =
      r.correlation ? nlohmann::json(*r.correlation) : nlohmann::json(nullptr);
  j["radius_m"] = o.material.radius;
  j["poisson"] = o.material.poisson;
  j["alpha"] = o.material.alpha;
  for (const auto& c : curves) {
    nlohmann::json cj = {{"file", c.source}, {"law", curve_label(c)}, {"n_points", c.size()}};
    if (c.law == CurveLaw::skewed_cylinders) cj["angle_deg"] = c.angle_rad * 180.0 / pi;
    if (c.contact_length) cj["contact_length_m"] = *c.contact_length;
    j["curves"].push_back(cj);
  }
  add_run_info(j, r.ceres_brief, r.iterations, r.solve_time_s, nullptr, command);
  return j;
}
}  // namespace

std::string kappa_result_json(const std::vector<ForceCurve>& curves, const KappaFitOptions& o,
                              const KappaFitResult& r, const std::string& command) {
  return kappa_json(curves, o, r, command).dump(2);
}

FitFiles kappa_fit_files(const std::vector<ForceCurve>& curves, const KappaFitOptions& o,
                         const KappaFitResult& r, const std::string& command) {
  std::ostringstream fit, model;
  fit << "curve,overlap_m,force_N,force_std_N,fit_N,residual_N\n";
  std::size_t k = 0;
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const auto& c = curves[ci];
    for (std::size_t i = 0; i < c.size(); ++i, ++k) {
      fit << ci << ',' << fmt(c.overlap_m[i], 10) << ',' << fmt(c.force_n[i], 10) << ','
            << fmt(c.weighted() ? c.force_std_n[i] : 0.0, 6) << ',' << fmt(r.fitted_n[k], 10) << ','
            << fmt(r.residual_n[k], 6) << '\n';
    }
  }
  model << "curve,label,overlap_m,fit_N\n";
  constexpr int dense_points = 200;
  const double q = r.youngs / o.material.youngs;
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const auto& c = curves[ci];
    double dmax = 0.0;
    for (double d : c.overlap_m) dmax = std::max(dmax, d);
    for (int i = 0; i <= dense_points; ++i) {
      const double d = dmax * i / dense_points;
      model << ci << ",\"" << curve_label(c) << "\"," << fmt(d, 10) << ','
              << fmt(model_force(c, o.material, r.kappa, q, d), 10) << '\n';
    }
  }
  return {kappa_json(curves, o, r, command).dump(2) + '\n', fit.str(), model.str(), "kappa",
          plot_title("kappa", r.kappa, r.kappa_std, r.n_points, "points")};
}

namespace {
nlohmann::json damping_json(const RestitutionData& d, const DampingFitOptions& o,
                            const DampingFitResult& r, const std::string& command) {
  nlohmann::json j;
  add_estimate(j, "beta_c", r.beta_c, r.beta_std, r.beta_ci95, r.n_points, 1, r.t_quantile);
  j["rms_residual"] = r.rms_residual;
  j["weighted"] = r.weighted;
  j["reduced_chi2"] = r.reduced_chi2;
  j["forward_simulations"] = r.forward_simulations;
  j["differentiation"] = o.method == DiffMethod::ridders ? "ridders" : "central";
  const auto& m = o.model;
  j["model"] = {{"radius_m", m.radius},
                {"length_m", m.length},
                {"density_kg_m3", m.density},
                {"nodes", m.nodes},
                {"youngs_Pa", m.youngs},
                {"poisson", m.poisson},
                {"dt_s", m.dt},
                {"element_mass_kg", m.element_mass()},
                {"effective_mass_kg", m.effective_mass()}};
  add_run_info(j, r.ceres_brief, r.iterations, r.solve_time_s, &d.source, command);
  return j;
}
}  // namespace

std::string damping_result_json(const RestitutionData& d, const DampingFitOptions& o,
                                const DampingFitResult& r, const std::string& command) {
  return damping_json(d, o, r, command).dump(2);
}

FitFiles damping_fit_files(const RestitutionData& d, const DampingFitOptions& o,
                           const DampingFitResult& r, const std::string& command) {
  std::ostringstream fit, model;
  fit << "curve,impact_speed_m_s,restitution,restitution_std,fit,residual\n";
  double vmax = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    vmax = std::max(vmax, d.impact_speed_m_s[i]);
    fit << "0," << fmt(d.impact_speed_m_s[i], 10) << ',' << fmt(d.restitution[i], 10) << ','
          << fmt(d.weighted() ? d.restitution_std[i] : 0.0, 6) << ',' << fmt(r.fitted[i], 10) << ','
          << fmt(r.residual[i], 6) << '\n';
  }
  model << "curve,label,impact_speed_m_s,fit\n";
  constexpr int dense_points = 60;
  for (int i = 1; i <= dense_points; ++i) {
    const double v = vmax * i / dense_points;
    const auto sim = simulate_impact(o.model, r.beta_c, v);
    if (sim.ok)
      model << "0,\"Eqs. 16 + 27\"," << fmt(v, 10) << ',' << fmt(sim.restitution, 10) << '\n';
  }
  return {damping_json(d, o, r, command).dump(2) + '\n', fit.str(), model.str(), "damping",
          plot_title("beta_c", r.beta_c, r.beta_std, r.n_points, "impacts")};
}

FitFiles bond_damping_fit_files(const DecayData& d, const BondDampingFitOptions& o,
                                const BondDampingFitResult& r, const std::string& command) {
  nlohmann::json j;
  add_estimate(j, "beta_b", r.beta_b, r.beta_std, r.beta_ci95, r.n_points, 2, r.t_quantile);
  j["tip_speed_m_s"] = r.tip_speed;
  j["tip_speed_std_m_s"] = r.tip_speed_std;
  j["correlation_beta_b_tip_speed"] = r.correlation;
  j["rms_residual_m"] = r.rms_residual_m;
  j["forward_simulations"] = r.forward_simulations;
  const auto& m = o.model;
  j["model"] = {{"radius_m", m.radius}, {"length_m", m.length},  {"density_kg_m3", m.density},
                {"nodes", m.nodes},     {"youngs_Pa", m.youngs}, {"poisson", m.poisson},
                {"dt_s", r.dt}};
  add_run_info(j, r.ceres_brief, r.iterations, r.solve_time_s, &d.source, command);
  std::ostringstream fit, model;
  fit << "curve,time_s,tip_displacement_m,std,fit,residual\n";
  for (std::size_t i = 0; i < d.size(); ++i) {
    fit << "0," << fmt(d.time_s[i], 10) << ',' << fmt(d.tip_displacement_m[i], 10) << ",0,"
          << fmt(r.fitted_m[i], 10) << ',' << fmt(r.residual_m[i], 6) << '\n';
  }
  model << "curve,label,time_s,fit\n";
  for (std::size_t i = 0; i < d.size(); ++i) {
    model << "0,\"Eqs. 3-10 ring-down\"," << fmt(d.time_s[i], 10) << ',' << fmt(r.fitted_m[i], 10)
            << '\n';
  }
  return {j.dump(2) + '\n', fit.str(), model.str(), "bond-damping",
          plot_title("beta_b", r.beta_b, r.beta_std, r.n_points, "points")};
}

bool write_fit_files(const std::string& dir, const FitFiles& f, bool plot, std::ostream& warn,
                     std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = dir + ": cannot create directory: " + ec.message();
    return false;
  }
  const std::pair<const char*, const std::string&> files[] = {
      {"result.json", f.result_json}, {"fit.csv", f.fit_csv}, {"model.csv", f.model_csv}};
  std::ofstream out[3];
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string path = dir + "/" + files[i].first;
    out[i].open(path);
    if (!out[i]) {
      error = path + ": cannot open for writing";
      return false;
    }
    out[i] << files[i].second;
  }
  if (!out[0] || !out[1] || !out[2]) {
    error = dir + ": write failed";
    return false;
  }
  for (auto& o : out) o.close();
  if (plot) run_plot(f.plot_kind, dir, f.plot_title, warn);
  return true;
}

}  // namespace fiberdem::calibration
