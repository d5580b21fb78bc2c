#include "fiberdem/calibration/cli.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "fiberdem/calibration/report.hpp"
#include "fiberdem/calibration/table.hpp"
#include "fiberdem/calibration/synthetic.hpp"

namespace fiberdem::calibration {
namespace {

constexpr int exit_ok = 0;
constexpr int exit_fit_failed = 1;
constexpr int exit_bad_input = 2;

std::string command_line(const std::vector<std::string>& args) {
  std::string s = "fiberdem calibrate";
  for (const auto& a : args) s += " " + a;
  return s;
}

double rad(double deg_value) { return deg_value * pi / 180.0; }

// "calibrate <what>: <message>" on stderr; returns the exit code.
int report_error(const char* what, const std::string& message, int code) {
  std::cerr << "calibrate " << what << ": " << message << '\n';
  return code;
}

// The end of a synth command: "wrote <out> (<n> SYNTHETIC points)".
int report_synthetic(const std::string& out, std::size_t n) {
  std::cout << "wrote " << out << " (" << n << " SYNTHETIC points)\n";
  return exit_ok;
}

struct KappaArgs {
  std::vector<std::string> data;
  std::vector<std::string> data_sphere;
  std::vector<double> angle_deg{90.0};
  CLI::Option* angle_opt = nullptr;
  double contact_length = 0.0;
  CLI::Option* contact_length_opt = nullptr;
  double max_overlap = 0.0;
  CLI::Option* max_overlap_opt = nullptr;
  ContactMaterial material;
  std::string loss = "none";
  double loss_scale = 0.0;
  CLI::Option* loss_scale_opt = nullptr;
  bool fit_modulus = false;
  std::string out = "calibration-kappa";
  bool no_plot = false;
};

struct DampingArgs {
  std::string data;
  ImpactModel model;
  std::string diff = "central";
  std::string out = "calibration-damping";
  bool no_plot = false;
};

void add_material(CLI::App* app, ContactMaterial& m, bool required) {
  app->add_option("--radius", m.radius, "fiber radius r [m]")->required(required);
  app->add_option("--youngs", m.youngs, "Young's modulus E_c [Pa]")->required(required);
  app->add_option("--poisson", m.poisson, "Poisson's ratio nu [-]")->required(required);
  app->add_option("--alpha", m.alpha, "Hertz ellipticity correction alpha (Eq. 19)")
      ->capture_default_str();
}

void add_impact_model(CLI::App* app, ImpactModel& m) {
  app->add_option("--radius", m.radius, "fiber radius r [m]")->capture_default_str();
  app->add_option("--length", m.length, "fiber length L, tip to tip [m]")->capture_default_str();
  app->add_option("--density", m.density, "density rho [kg/m^3]")->capture_default_str();
  app->add_option("--nodes", m.nodes, "nodes per fiber N_n (N_n - 1 elements)")
      ->capture_default_str();
  app->add_option("--youngs", m.youngs, "Young's modulus E_c [Pa]")->capture_default_str();
  app->add_option("--poisson", m.poisson, "Poisson's ratio nu [-]")->capture_default_str();
  app->add_option("--dt", m.dt, "time step of the simulator [s]")->capture_default_str();
}

// Loads one curve of `calibrate kappa` (cut at --max-overlap) into curves;
// false (with the message on stderr) on bad input.
bool add_curve(const KappaArgs& a, const std::string& file, CurveLaw law, double angle_rad,
               std::optional<double> lc, std::size_t min_points, std::vector<ForceCurve>& curves) {
  auto c = load_force_curve(file, law, angle_rad, lc, min_points);
  if (!c.ok()) {
    std::cerr << "calibrate kappa: " << c.error << '\n';
    return false;
  }
  if (a.max_overlap_opt->count()) {
    c.curve = truncate_curve(c.curve, a.max_overlap);
    if (auto m = validate_curve(c.curve, min_points); !m.empty()) {
      std::cerr << "calibrate kappa: after --max-overlap " << a.max_overlap << ": " << m << '\n';
      return false;
    }
  }
  curves.push_back(std::move(c.curve));
  return true;
}

// A fit that did not succeed: refused (bad input, exit 2) or failed (exit 1).
int report_fit_failure(const char* what, bool bad_input, const std::string& message) {
  return report_error(what, (bad_input ? "refused: " : "fit failed: ") + message,
                      bad_input ? exit_bad_input : exit_fit_failed);
}

// The end of a fit command: the files written (or the I/O error).
int write_outputs(const char* what, const FitFiles& files, const std::string& out, bool no_plot) {
  std::string error;
  if (!write_fit_files(out, files, !no_plot, std::cerr, error))
    return report_error(what, error, exit_fit_failed);
  std::cout << "wrote " << out << "/result.json, fit.csv, model.csv" << (no_plot ? "" : ", fit.png")
            << '\n';
  return exit_ok;
}

int run_kappa(const KappaArgs& a, const std::vector<std::string>& args) {
  const auto loss = loss_from_string(a.loss);
  if (!loss) {
    std::cerr << "calibrate kappa: --loss " << a.loss << ": must be huber, cauchy or none\n";
    return exit_bad_input;
  }
  if (a.angle_deg.size() != 1 && a.angle_deg.size() != a.data.size()) {
    std::cerr << "calibrate kappa: give one --angle for all --data files or one per file ("
              << a.data.size() << " files, " << a.angle_deg.size() << " angles)\n";
    return exit_bad_input;
  }
  KappaFitOptions o;
  o.material = a.material;
  o.loss = *loss;
  if (a.loss_scale_opt->count()) o.loss_scale = a.loss_scale;
  o.fit_modulus = a.fit_modulus;
  if (auto m = o.validate(); !m.empty()) return report_error("kappa", m, exit_bad_input);
  const std::size_t min_points = o.fit_modulus ? 3 : 2;  // more points than parameters
  std::optional<double> lc;
  if (a.contact_length_opt->count()) lc = a.contact_length;
  std::vector<ForceCurve> curves;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    double ang = a.angle_deg[a.angle_deg.size() == 1 ? 0 : i];
    // The file's own header (angle=45 of the generator, or a user's
    // "# angle = 45") is used; a different --angle is a conflict.
    const auto t = read_table(a.data[i], {});
    if (const Table::Meta* m = t.table.find_meta("angle")) {
      double file_angle = 0.0;
      const auto [ptr, ec] = std::from_chars(m->value.data(), m->value.data() + m->value.size(), file_angle);
      if (ec != std::errc() || ptr != m->value.data() + m->value.size() || !std::isfinite(file_angle)) {
        std::cerr << "calibrate kappa: " << a.data[i] << ":" << m->line << ": angle = " << m->value
                  << ": not a number (the header's axis angle, deg)\n";
        return exit_bad_input;
      }
      if (a.angle_opt && a.angle_opt->count() && std::abs(file_angle - ang) > 1e-9 * std::max(1.0, file_angle)) {
        std::cerr << "calibrate kappa: " << a.data[i] << ":" << m->line << ": angle = " << m->value
                  << " (the file's header) conflicts with --angle " << ang
                  << "; drop --angle or fix the header\n";
        return exit_bad_input;
      }
      ang = file_angle;
    }
    if (!add_curve(a, a.data[i], CurveLaw::skewed_cylinders, rad(ang), lc, min_points, curves))
      return exit_bad_input;
  }
  for (const auto& f : a.data_sphere)
    if (!add_curve(a, f, CurveLaw::hemisphere_hemisphere, 0.0, std::nullopt, min_points, curves))
      return exit_bad_input;
  const auto r = fit_kappa(curves, o);
  if (!r.success) return report_fit_failure("kappa", r.bad_input, r.message);
  print_kappa_result(std::cout, curves, o, r);
  return write_outputs("kappa", kappa_fit_files(curves, o, r, command_line(args)), a.out,
                       a.no_plot);
}

int run_damping(const DampingArgs& a, const std::vector<std::string>& args) {
  DampingFitOptions o;
  o.model = a.model;
  if (a.diff == "ridders") {
    o.method = DiffMethod::ridders;
  } else if (a.diff != "central") {
    std::cerr << "calibrate damping: --diff " << a.diff << ": must be central or ridders\n";
    return exit_bad_input;
  }
  if (auto m = o.validate(); !m.empty()) return report_error("damping", m, exit_bad_input);
  const auto d = load_restitution_data(a.data, 2);
  if (!d.ok()) return report_error("damping", d.error, exit_bad_input);
  const auto r = fit_beta_c(d.data, o);
  if (!r.success) return report_fit_failure("damping", r.bad_input, r.message);
  print_damping_result(std::cout, d.data, o, r);
  return write_outputs("damping", damping_fit_files(d.data, o, r, command_line(args)), a.out,
                       a.no_plot);
}

struct BondArgs {
  std::string data;
  BondDampingFitOptions options;
  std::string out = "calibration-bond-damping";
  bool no_plot = false;
};

void add_decay_model(CLI::App* app, CantileverDecayModel& m) {
  app->add_option("--radius", m.radius, "fiber radius r [m]")->capture_default_str();
  app->add_option("--length", m.length, "fiber length L, tip to tip [m]")->capture_default_str();
  app->add_option("--density", m.density, "density rho [kg/m^3]")->capture_default_str();
  app->add_option("--nodes", m.nodes, "nodes per fiber N_n")->capture_default_str();
  app->add_option("--youngs", m.youngs, "bond Young's modulus E_b [Pa]")->capture_default_str();
  app->add_option("--poisson", m.poisson, "Poisson's ratio nu [-]")->capture_default_str();
  app->add_option("--dt", m.dt, "time step [s] (0: half the critical estimate)")
      ->capture_default_str();
}

int run_bond_damping(const BondArgs& a, const std::vector<std::string>& args) {
  if (auto m = a.options.validate(); !m.empty())
    return report_error("bond-damping", m, exit_bad_input);
  const auto d = load_decay_data(a.data, 3);
  if (!d.ok()) return report_error("bond-damping", d.error, exit_bad_input);
  const auto r = fit_beta_b(d.data, a.options);
  if (!r.success) return report_fit_failure("bond-damping", r.bad_input, r.message);
  print_bond_damping_result(std::cout, d.data, a.options, r);
  return write_outputs("bond-damping",
                       bond_damping_fit_files(d.data, a.options, r, command_line(args)), a.out,
                       a.no_plot);
}

std::vector<std::string> synthetic_header(const std::string& what, const std::string& truth,
                                          const std::vector<std::string>& args) {
  return {"SYNTHETIC data (not a measurement): " + what, "true values: " + truth,
          "made by: " + command_line(args)};
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

struct KappaSynthArgs {
  KappaSynthOptions o;
  std::string out;
  double angle = 90.0;
  double lc = 0.0;
  CLI::Option* lc_opt = nullptr;
  bool no_std = false;
  bool sphere = false;
};

struct DampingSynthArgs {
  DampingSynthOptions o;
  std::string out;
  bool no_std = false;
};

struct RingDownSynthArgs {
  RingDownSynthOptions o;
  std::string out;
};

CLI::App* add_kappa_command(CLI::App& app, KappaArgs& ka) {
  auto* kappa = app.add_subcommand("kappa", "fit kappa (Eqs. 19/21) to force-overlap curves");
  kappa->add_option("--data", ka.data, "CSV overlap_m,force_N[,force_std_N]; repeatable")
      ->required();
  kappa->add_option("--data-sphere", ka.data_sphere,
                    "CSV of a hemisphere-hemisphere curve (Eq. 16, no kappa); repeatable");
  ka.angle_opt = kappa
      ->add_option("--angle", ka.angle_deg,
                   "acute angle between the cylinder axes [deg], one or one per --data "
                   "(default: the file's header 'angle=', else 90)")
      ->capture_default_str();
  ka.contact_length_opt = kappa->add_option("--contact-length", ka.contact_length,
                                            "contact length L_c [m] (needed below 18 deg)");
  ka.max_overlap_opt = kappa->add_option("--max-overlap", ka.max_overlap,
                                         "use only points with overlap <= this [m]");
  add_material(kappa, ka.material, true);
  kappa->add_option("--loss", ka.loss, "robust loss: huber, cauchy or none")->capture_default_str();
  ka.loss_scale_opt = kappa->add_option("--loss-scale", ka.loss_scale,
                                        "robust loss scale (default: from the MAD of residuals)");
  kappa->add_flag("--fit-modulus", ka.fit_modulus,
                  "fit E_c too (needs a --data-sphere curve: kappa E_c is a product)");
  kappa->add_option("--out", ka.out, "output directory")->capture_default_str();
  kappa->add_flag("--no-plot", ka.no_plot, "skip fit.png");
  return kappa;
}

CLI::App* add_damping_command(CLI::App& app, DampingArgs& da) {
  auto* damping = app.add_subcommand("damping", "fit beta_c (Eq. 27) to restitution data");
  damping->add_option("--data", da.data, "CSV impact_speed_m_s,restitution[,restitution_std]")
      ->required();
  add_impact_model(damping, da.model);
  damping->add_option("--diff", da.diff, "numeric derivative: central or ridders")
      ->capture_default_str();
  damping->add_option("--out", da.out, "output directory")->capture_default_str();
  damping->add_flag("--no-plot", da.no_plot, "skip fit.png");
  return damping;
}

CLI::App* add_bond_command(CLI::App& app, BondArgs& ba) {
  auto* bond = app.add_subcommand("bond-damping",
                                  "fit beta_b (Eqs. 7-10) to a cantilever ring-down (simulator)");
  bond->add_option("--data", ba.data, "CSV time_s,tip_displacement_m (t = 0 at a zero crossing)")
      ->required();
  add_decay_model(bond, ba.options.model);
  bond->add_option("--beta-initial", ba.options.beta_initial, "starting beta_b")
      ->capture_default_str();
  bond->add_option("--out", ba.out, "output directory")->capture_default_str();
  bond->add_flag("--no-plot", ba.no_plot, "skip fit.png");
  return bond;
}

CLI::App* add_synth_kappa(CLI::App* synth, KappaSynthArgs& a) {
  auto* sk = synth->add_subcommand("kappa", "force-overlap curve of Eq. 19/21 (or Eq. 16)");
  sk->add_option("--kappa", a.o.kappa, "true kappa")->capture_default_str();
  add_material(sk, a.o.material, true);
  sk->add_option("--angle", a.angle, "axis angle [deg]")->capture_default_str();
  a.lc_opt = sk->add_option("--contact-length", a.lc, "L_c [m]");
  sk->add_option("--max-overlap", a.o.max_overlap, "largest overlap [m]")->capture_default_str();
  sk->add_option("--points", a.o.points, "number of points")->capture_default_str();
  sk->add_option("--noise", a.o.noise, "relative force noise (std / force)")->capture_default_str();
  sk->add_option("--noise-floor", a.o.noise_floor, "absolute force noise [N]")
      ->capture_default_str();
  sk->add_option("--seed", a.o.seed, "random seed")->capture_default_str();
  sk->add_option("--outliers", a.o.outlier_fraction, "fraction of outliers")->capture_default_str();
  sk->add_option("--outlier-factor", a.o.outlier_factor, "outlier force multiplier")
      ->capture_default_str();
  sk->add_flag("--no-std", a.no_std, "omit the force_std_N column");
  sk->add_flag("--sphere", a.sphere, "hemisphere-hemisphere law (Eq. 16) instead");
  sk->add_option("--out", a.out, "output CSV")->required();
  return sk;
}

CLI::App* add_synth_damping(CLI::App* synth, DampingSynthArgs& a) {
  auto* sd = synth->add_subcommand("damping", "restitution of end-to-end impacts");
  sd->add_option("--beta", a.o.beta_c, "true beta_c")->capture_default_str();
  add_impact_model(sd, a.o.model);
  sd->add_option("--speed-min", a.o.speed_min, "smallest impact speed [m/s]")
      ->capture_default_str();
  sd->add_option("--speed-max", a.o.speed_max, "largest impact speed [m/s]")->capture_default_str();
  sd->add_option("--points", a.o.points, "number of speeds")->capture_default_str();
  sd->add_option("--noise", a.o.noise, "absolute restitution noise (std)")->capture_default_str();
  sd->add_option("--seed", a.o.seed, "random seed")->capture_default_str();
  sd->add_flag("--no-std", a.no_std, "omit the restitution_std column");
  sd->add_option("--out", a.out, "output CSV")->required();
  return sd;
}

CLI::App* add_synth_bond(CLI::App* synth, RingDownSynthArgs& a) {
  auto* sb = synth->add_subcommand("bond-damping", "cantilever ring-down from the simulator");
  sb->add_option("--beta", a.o.beta_b, "true beta_b")->capture_default_str();
  add_decay_model(sb, a.o.model);
  sb->add_option("--tip-speed", a.o.tip_speed, "initial tip speed v0 [m/s]")->capture_default_str();
  sb->add_option("--periods", a.o.periods, "record length [first-mode periods]")
      ->capture_default_str();
  sb->add_option("--points", a.o.points, "number of samples")->capture_default_str();
  sb->add_option("--noise", a.o.noise, "absolute displacement noise [m]")->capture_default_str();
  sb->add_option("--seed", a.o.seed, "random seed")->capture_default_str();
  sb->add_option("--out", a.out, "output CSV")->required();
  return sb;
}

int run_synth_kappa(KappaSynthArgs& a, const std::vector<std::string>& args) {
  a.o.angle_rad = rad(a.angle);
  if (a.lc_opt->count()) a.o.contact_length = a.lc;
  a.o.write_std = !a.no_std;
  if (a.sphere) a.o.law = CurveLaw::hemisphere_hemisphere;
  if (auto m = a.o.validate(); !m.empty()) return report_error("synth kappa", m, exit_bad_input);
  const auto c = synth_force_curve(a.o);
  const std::string law = a.sphere          ? "hemisphere-hemisphere, Eq. 16"
                          : a.angle == 90.0 ? "crossed cylinders, Eq. 19"
                                            : "skewed cylinders, Eq. 21";
  std::string truth =
      (a.sphere ? std::string("(Eq. 16 has no kappa)") : "kappa=" + fmt(a.o.kappa)) +
      " E_c=" + fmt(a.o.material.youngs * a.o.modulus_factor) +
      " Pa nu=" + fmt(a.o.material.poisson) + " r=" + fmt(a.o.material.radius) +
      " m alpha=" + fmt(a.o.material.alpha) + (a.sphere ? "" : " angle=" + fmt(a.angle) + " deg") +
      " noise=" + fmt(a.o.noise) + " noise_floor=" + fmt(a.o.noise_floor) +
      " N outliers=" + fmt(a.o.outlier_fraction) + " seed=" + std::to_string(a.o.seed);
  if (a.o.contact_length) truth += " L_c=" + fmt(*a.o.contact_length) + " m";
  std::string error;
  if (!write_force_curve_csv(a.out, c, synthetic_header(law, truth, args), error))
    return report_error("synth kappa", error, exit_fit_failed);
  return report_synthetic(a.out, c.size());
}

int run_synth_damping(DampingSynthArgs& a, const std::vector<std::string>& args) {
  a.o.write_std = !a.no_std;
  if (auto m = a.o.validate(); !m.empty()) return report_error("synth damping", m, exit_bad_input);
  const auto s = synth_restitution(a.o);
  if (!s.error.empty()) return report_error("synth damping", s.error, exit_fit_failed);
  const auto& m = a.o.model;
  const std::string truth = "beta_c=" + fmt(a.o.beta_c) + " r=" + fmt(m.radius) +
                            " m L=" + fmt(m.length) + " m rho=" + fmt(m.density) +
                            " kg/m^3 nodes=" + std::to_string(m.nodes) + " E_c=" + fmt(m.youngs) +
                            " Pa nu=" + fmt(m.poisson) + " dt=" + fmt(m.dt) +
                            " s noise=" + fmt(a.o.noise) + " seed=" + std::to_string(a.o.seed);
  std::string error;
  if (!write_restitution_csv(a.out, s.data,
                             synthetic_header("end-to-end impacts, Eqs. 16 + 27", truth, args),
                             error))
    return report_error("synth damping", error, exit_fit_failed);
  return report_synthetic(a.out, s.data.size());
}

int run_synth_bond(const RingDownSynthArgs& a, const std::vector<std::string>& args) {
  if (auto m = a.o.validate(); !m.empty()) return report_error("synth bond-damping", m, exit_bad_input);
  const auto s = synth_ring_down(a.o);
  if (!s.error.empty()) return report_error("synth bond-damping", s.error, exit_fit_failed);
  const auto& m = a.o.model;
  const std::string truth = "beta_b=" + fmt(a.o.beta_b) + " v0=" + fmt(a.o.tip_speed) +
                            " m/s r=" + fmt(m.radius) + " m L=" + fmt(m.length) +
                            " m rho=" + fmt(m.density) + " nodes=" + std::to_string(m.nodes) +
                            " E_b=" + fmt(m.youngs) + " nu=" + fmt(m.poisson) +
                            " dt=" + (m.dt > 0.0 ? fmt(m.dt) : std::string("auto")) +
                            " noise=" + fmt(a.o.noise) + " m seed=" + std::to_string(a.o.seed);
  std::string error;
  if (!write_decay_csv(a.out, s.data,
                       synthetic_header("cantilever ring-down, fiberdem simulator", truth, args),
                       error))
    return report_error("synth bond-damping", error, exit_fit_failed);
  return report_synthetic(a.out, s.data.size());
}

}  // namespace

int calibrate_main(const std::vector<std::string>& args) {
  CLI::App app{"Fit contact-model parameters to force-overlap and restitution data (Ceres)",
               "fiberdem calibrate"};
  app.require_subcommand(1);
  KappaArgs ka;
  auto* kappa = add_kappa_command(app, ka);
  DampingArgs da;
  auto* damping = add_damping_command(app, da);
  BondArgs ba;
  auto* bond = add_bond_command(app, ba);
  auto* synth = app.add_subcommand("synth", "write SYNTHETIC data from known parameters");
  synth->require_subcommand(1);
  KappaSynthArgs ksa;
  auto* sk = add_synth_kappa(synth, ksa);
  DampingSynthArgs dsa;
  auto* sd = add_synth_damping(synth, dsa);
  RingDownSynthArgs rsa;
  auto* sb = add_synth_bond(synth, rsa);

  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? exit_ok : exit_bad_input;
  }

  try {
    if (kappa->parsed()) return run_kappa(ka, args);
    if (damping->parsed()) return run_damping(da, args);
    if (bond->parsed()) return run_bond_damping(ba, args);
    if (sb->parsed()) return run_synth_bond(rsa, args);
    if (sk->parsed()) return run_synth_kappa(ksa, args);
    if (sd->parsed()) return run_synth_damping(dsa, args);
  } catch (const std::exception& e) {  // I/O tier
    std::cerr << "calibrate: " << e.what() << '\n';
    return exit_fit_failed;
  }
  return exit_bad_input;
}

}  // namespace fiberdem::calibration
