// Engine-level contact verification cases (`fiberdem verify`, paper
// Section 3). Each case builds a small scene in code, runs the full engine
// (geometry, laws, distribution onto nodes, integrator, walls) and compares
// an observable with a reference computed independently here: a
// one-degree-of-freedom contact ODE integrated by fine RK4 (collisions), the
// paper's closed-form laws Eqs. 18, 19, 21 retyped from the paper
// (squeezes), Newton's law on an incline, and the Coulomb limit of the
// impulse ratio (oblique impacts).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "engine/contact_engine.hpp"
#include "fiberdem/simulation.hpp"
#include "fiberdem/verify.hpp"

namespace fiberdem::verify {
namespace {

using Eigen::Vector3d;
constexpr double pi = std::numbers::pi;

// Fibers of the cases: r = 1.2 mm, L = 10 mm, one element (rigid enough to
// compare with a point-mass model when bond_youngs is raised).
constexpr double radius = 1.2e-3;
constexpr double short_length = 0.01;

Material case_material(double beta_c, double bond_stiffening) {
  Material m;
  m.name = "cord";
  m.contact_damping = beta_c;
  m.bond_youngs = bond_stiffening * m.youngs;
  return m;
}

FiberSpec fiber(const Vector3d& tip, const Vector3d& dir, double length, int nodes) {
  FiberSpec f;
  f.start = tip;
  f.direction = dir.normalized();
  f.length = length;
  f.radius = radius;
  f.nodes = nodes;
  return f;
}

Wall plane(const std::string& name, const Vector3d& point, const Vector3d& normal) {
  Wall w;
  w.name = name;
  w.point = point;
  w.normal = normal.normalized();
  w.travel_axis = Vector3d::UnitZ();
  return w;
}

ContactEngine& engine(Simulation& s) { return *s.contacts(); }

Vector3d fiber_velocity(const Simulation& s, std::size_t f) {
  const auto& r = s.fibers()[f];
  Vector3d p = Vector3d::Zero();
  double m = 0.0;
  for (std::uint32_t k = 0; k < r.nodes; ++k) {
    p += s.nodes().mass[r.first_node + k] * s.nodes().v[r.first_node + k];
    m += s.nodes().mass[r.first_node + k];
  }
  return p / m;
}
Vector3d fiber_center(const Simulation& s, std::size_t f) {
  const auto& r = s.fibers()[f];
  Vector3d c = Vector3d::Zero();
  for (std::uint32_t k = 0; k < r.nodes; ++k) c += s.nodes().x[r.first_node + k];
  return c / r.nodes;
}
double fiber_mass(const Simulation& s, std::size_t f) {
  const auto& r = s.fibers()[f];
  double m = 0.0;
  for (std::uint32_t k = 0; k < r.nodes; ++k) m += s.nodes().mass[r.first_node + k];
  return m;
}

// --- one-degree-of-freedom reference ------------------------------------
// m x'' = -F(x, x') for the overlap x of a delta^1.5 law F_e = k x^1.5 with
// the Eq. 27 damping c beta sqrt(2 m K), K = 1.5 k x^0.5, c = sqrt(5/6), and
// F >= 0. Starts at x = 0 with x' = v0 > 0; ends when x returns to 0.
struct Impact1dof {
  double duration = 0.0, restitution = 0.0;
};
Impact1dof impact_1dof(double k, double m, double beta, double v0) {
  const double c = std::sqrt(5.0 / 6.0);
  const auto accel = [&](double x, double v) {
    if (x <= 0.0) return 0.0;
    const double kn = 1.5 * k * std::sqrt(x);
    const double f = std::max(0.0, k * x * std::sqrt(x) + c * beta * std::sqrt(2.0 * m * kn) * v);
    return -f / m;
  };
  // Hertz time scale: the undamped duration is 3.2187 (m / k)^(2/5) v0^(-1/5).
  const double t_scale = std::pow(m / k, 0.4) * std::pow(v0, -0.2);
  const double h = t_scale * 1e-5;
  double x = 0.0, v = v0, t = 0.0;
  for (int n = 0; n < 100000000; ++n) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (n > 10 && xn <= 0.0) {
      // Linear interpolation of the crossing inside the last step.
      const double frac = x / (x - xn);
      return {t + frac * h, -(v + frac * (vn - v)) / v0};
    }
    x = xn;
    v = vn;
    t += h;
  }
  return {t, 0.0};
}

// Runs the engine through one collision; `count` contacts, `rel` the
// approach velocity along the line of impact.
struct EngineImpact {
  double duration = 0.0, v_in = 0.0, v_out = 0.0;
};
template <class Contacts, class Rel>
EngineImpact run_impact(Simulation& sim, Contacts contacts, Rel rel, int max_steps) {
  EngineImpact out;
  out.v_in = rel(sim);
  std::int64_t touching = 0;
  bool started = false;
  for (int n = 0; n < max_steps; ++n) {
    sim.step();
    const bool now = contacts(sim) > 0;
    if (now) {
      ++touching;
      started = true;
    } else if (started) {
      break;
    }
  }
  out.duration = static_cast<double>(touching) * sim.dt();
  out.v_out = rel(sim);
  return out;
}

// Stiff bonds (x100) make a one-element fiber a rigid body on the contact's
// time scale: the bond's axial period is ~15x shorter than the impact.
constexpr double rigid_bonds = 100.0;
// Duration in the engine is counted in whole steps (dt = t_c / 2000) and
// the Verlet integration of the onset adds O(dt); 0.5 % covers both.
constexpr double duration_tolerance = 5e-3;
// Restitution: the task's 1e-3 (energy lost to bond vibration and step
// discretization are both far below it).
constexpr double restitution_tolerance = 1e-3;

std::vector<Row> head_on_collision(const Context&) {
  std::vector<Row> rows;
  const std::string name = "head_on_collision";
  for (const double beta : {0.0, 0.016}) {
    Scene s;
    s.source = name;
    s.materials.push_back(case_material(beta, rigid_bonds));
    s.contact.fiber_fiber = true;
    const double gap = 1e-5;
    s.fibers = {fiber(Vector3d(-short_length - 0.5 * gap, 0, 0), Vector3d::UnitX(), short_length, 2),
                fiber(Vector3d(0.5 * gap, 0, 0), Vector3d::UnitX(), short_length, 2)};
    const double v0 = 0.2;  // m/s approach speed
    Simulation probe(s);
    const double m = fiber_mass(probe, 0);
    const double m_star = 0.5 * m;  // m* of two equal elements (Eq. 27 convention)
    const Material& mat = s.materials[0];
    const double e_star = mat.youngs / (1.0 - mat.poisson * mat.poisson);
    const double k = std::sqrt(2.0 * radius) / 3.0 * e_star;  // Eq. 16
    const Impact1dof ref = impact_1dof(k, m_star, beta, v0);
    s.dt = std::min(0.3 * probe.critical_time_step(), ref.duration / 2000.0);
    Simulation sim(s);
    for (std::uint32_t i = 0; i < 2; ++i) sim.nodes().v[i] = Vector3d(0.5 * v0, 0, 0);
    for (std::uint32_t i = 2; i < 4; ++i) sim.nodes().v[i] = Vector3d(-0.5 * v0, 0, 0);
    // Close the gap before the contact (no force acts while apart).
    const auto rel = [](const Simulation& x) { return (fiber_velocity(x, 0) - fiber_velocity(x, 1)).x(); };
    const auto touching = [](Simulation& x) { return engine(x).stats().fiber_fiber; };
    const EngineImpact r = run_impact(sim, touching, rel, 200 * 2000);
    const std::string tag = "beta_c=" + std::string(beta == 0.0 ? "0" : "0.016") + " ";
    rows.push_back(relative_row(name, tag + "contact duration (s) vs 1-DOF RK4", r.duration,
                                ref.duration, duration_tolerance));
    rows.push_back(absolute_row(name, tag + "restitution vs 1-DOF RK4", -r.v_out / r.v_in,
                                ref.restitution, restitution_tolerance));
  }
  return rows;
}

std::vector<Row> wall_impact(const Context&) {
  std::vector<Row> rows;
  const std::string name = "wall_impact";
  for (const double beta : {0.0, 0.016}) {
    Scene s;
    s.source = name;
    s.materials.push_back(case_material(beta, rigid_bonds));
    const double gap = 1e-5;
    s.fibers = {fiber(Vector3d(0, 0, gap), Vector3d::UnitZ(), short_length, 2)};
    s.walls = {plane("bottom", Vector3d::Zero(), Vector3d::UnitZ())};
    const double v0 = 0.2;
    Simulation probe(s);
    const double m = fiber_mass(probe, 0);  // wall: m* = element mass
    const Material& mat = s.materials[0];
    const Wall& w = s.walls[0];
    const double e_w = mat.youngs * w.youngs /
                       ((1.0 - w.poisson * w.poisson) * mat.youngs + (1.0 - mat.poisson * mat.poisson) * w.youngs);
    const double k = 4.0 * std::sqrt(radius) / 3.0 * e_w;  // Eq. 23
    const Impact1dof ref = impact_1dof(k, m, beta, v0);
    s.dt = std::min(0.3 * probe.critical_time_step(), ref.duration / 2000.0);
    Simulation sim(s);
    for (auto& v : sim.nodes().v) v = Vector3d(0, 0, -v0);
    const auto rel = [](const Simulation& x) { return -fiber_velocity(x, 0).z(); };
    const auto touching = [](Simulation& x) { return engine(x).stats().fiber_wall; };
    const EngineImpact r = run_impact(sim, touching, rel, 200 * 2000);
    const std::string tag = "beta_c=" + std::string(beta == 0.0 ? "0" : "0.016") + " ";
    rows.push_back(relative_row(name, tag + "contact duration (s) vs 1-DOF RK4", r.duration,
                                ref.duration, duration_tolerance));
    rows.push_back(absolute_row(name, tag + "restitution vs 1-DOF RK4", -r.v_out / r.v_in,
                                ref.restitution, restitution_tolerance));
  }
  return rows;
}

// --- squeezes between two plates ------------------------------------------
// Fiber A lies on the bottom plate along x, fiber B on top of it at angle
// theta in the x-y plane; the top plate moves down slowly. Gravity is off, so
// at quasi-static equilibrium both plates carry the fiber-fiber force; the
// overlap comes from the node positions (2 r minus the axis distance).
struct SqueezeSample {
  double delta = 0.0, force = 0.0;
};
std::vector<SqueezeSample> squeeze(double theta, const std::vector<double>& delta_over_r,
                                   double length) {
  Scene s;
  s.source = "squeeze";
  s.materials.push_back(case_material(0.3, 1.0));  // damped: quasi-static
  s.contact.fiber_fiber = true;
  const Vector3d da(1, 0, 0), db(std::cos(theta), std::sin(theta), 0);
  s.fibers = {fiber(Vector3d(0, 0, radius) - 0.5 * length * da, da, length, 2),
              fiber(Vector3d(0, 0, 3.0 * radius) - 0.5 * length * db, db, length, 2)};
  Wall top = plane("top", Vector3d(0, 0, 4.0 * radius + 1e-6), -Vector3d::UnitZ());
  const double speed = 1e-3;  // m/s
  top.motion = {MotionSegment{-speed, 0.0, 0.0, {}}};
  s.walls = {plane("bottom", Vector3d::Zero(), Vector3d::UnitZ()), top};
  Simulation probe(s);
  s.dt = 0.3 * probe.critical_time_step();
  Simulation sim(s);
  auto& ce = engine(sim);
  std::vector<SqueezeSample> out;
  std::size_t next = 0;
  const auto max_steps = static_cast<std::int64_t>(4.0 * delta_over_r.back() * radius / speed / s.dt) + 1000;
  for (std::int64_t n = 0; n < max_steps && next < delta_over_r.size(); ++n) {
    sim.step();
    const double gap = fiber_center(sim, 1).z() - fiber_center(sim, 0).z();
    const double delta = 2.0 * radius - gap;
    if (delta >= delta_over_r[next] * radius) {
      out.push_back({delta, 0.5 * (ce.walls()[0].normal_force + ce.walls()[1].normal_force)});
      ++next;
    }
  }
  return out;
}

double effective_modulus(const Material& m) { return m.youngs / (1.0 - m.poisson * m.poisson); }

// Eq. 19 (F_n^min), written out from the paper.
double eq19(double delta, double kappa, double alpha, double e_star) {
  return 2.0 / 3.0 * kappa * std::sqrt(radius) * std::pow(alpha, -1.5) * e_star * std::pow(delta, 1.5);
}

// Quasi-static plate forces match the law within 1 % (damping force at
// 1 mm/s and residual oscillation are below 0.3 %).
constexpr double squeeze_tolerance = 0.01;
const std::vector<double> squeeze_levels = {0.04, 0.07, 0.1};  // delta / r

std::vector<Row> crossed_squeeze(const Context&) {
  std::vector<Row> rows;
  const std::string name = "crossed_squeeze";
  const Material m = case_material(0.3, 1.0);
  const contact::NormalLawParams p;
  for (const double deg : {90.0, 60.0, 30.0}) {
    const double theta = deg * pi / 180.0;
    const auto samples = squeeze(theta, squeeze_levels, 0.02);
    // Eq. 21 for theta >= 0.1 pi: (2 - 5/(2 pi) (theta - 0.1 pi)) F_n^min; = Eq. 19 at pi/2.
    const double w = 2.0 - 5.0 / (2.0 * pi) * (theta - 0.1 * pi);
    for (std::size_t i = 0; i < squeeze_levels.size(); ++i) {
      const std::string metric = "theta=" + std::to_string(static_cast<int>(deg)) + " F_n at delta/r=" +
                                 std::to_string(squeeze_levels[i]).substr(0, 4) +
                                 (deg == 90.0 ? " vs Eq.19" : " vs Eq.21");
      if (i >= samples.size()) {
        rows.push_back(relative_row(name, metric, std::nan(""), 1.0, squeeze_tolerance));
        continue;
      }
      const double ref = w * eq19(samples[i].delta, p.kappa, p.alpha, effective_modulus(m));
      rows.push_back(relative_row(name, metric + " (N)", samples[i].force, ref, squeeze_tolerance));
    }
  }
  return rows;
}

std::vector<Row> parallel_squeeze(const Context&) {
  std::vector<Row> rows;
  const std::string name = "parallel_squeeze";
  const Material m = case_material(0.3, 1.0);
  const contact::NormalLawParams p;
  const double length = short_length;
  const auto samples = squeeze(0.0, squeeze_levels, length);
  const double lc = length - 2.0 * radius;  // overlap of the two cylinder parts
  for (std::size_t i = 0; i < squeeze_levels.size(); ++i) {
    const std::string metric = "F_n at delta/r=" + std::to_string(squeeze_levels[i]).substr(0, 4) + " vs Eq.18 (N)";
    if (i >= samples.size()) {
      rows.push_back(relative_row(name, metric, std::nan(""), 1.0, squeeze_tolerance));
      continue;
    }
    const double d = samples[i].delta;
    const double b = std::sqrt(2.0 * radius * d);
    const double ref = p.kappa * pi * lc / (2.0 * (1.8864 + std::log(lc / (2.0 * b)))) * effective_modulus(m) * d;
    rows.push_back(relative_row(name, metric, samples[i].force, ref, squeeze_tolerance));
  }
  return rows;
}

// --- a fiber on an inclined plane -----------------------------------------
// The plane is z = 0; gravity is tilted by `tilt` in the x-z plane and the
// fiber (5 nodes, L = 20 mm) lies along x, so it can slide but not roll.
struct InclineRun {
  double creep = 0.0;          // |x displacement| between t = 0.2 s and 1.2 s (m)
  double acceleration = 0.0;   // mean x acceleration between t = 0.2 s and 0.4 s (m/s^2)
};
InclineRun incline(double tilt_deg, double mu, contact::TangentialModel model, bool full) {
  Scene s;
  s.source = "incline";
  s.materials.push_back(case_material(0.3, 1.0));
  s.contact.tangential = model;
  s.contact.mu_fw = mu;
  const double tilt = tilt_deg * pi / 180.0;
  const double g = 9.81;
  s.gravity = Vector3d(g * std::sin(tilt), 0.0, -g * std::cos(tilt));
  s.fibers = {fiber(Vector3d(-0.01, 0, radius), Vector3d::UnitX(), 0.02, 5)};
  s.walls = {plane("incline", Vector3d::Zero(), Vector3d::UnitZ())};
  Simulation probe(s);
  s.dt = 0.5 * probe.critical_time_step();
  Simulation sim(s);
  InclineRun out;
  const auto steps_to = [&](double t) { return static_cast<std::int64_t>(std::llround(t / s.dt)); };
  while (sim.step_count() < steps_to(0.2)) sim.step();
  const double x0 = fiber_center(sim, 0).x();
  const double v0 = fiber_velocity(sim, 0).x();
  const double t0 = sim.time();
  if (!full) {
    while (sim.step_count() < steps_to(0.4)) sim.step();
    out.acceleration = (fiber_velocity(sim, 0).x() - v0) / (sim.time() - t0);
    return out;
  }
  while (sim.step_count() < steps_to(1.2)) sim.step();
  out.creep = std::abs(fiber_center(sim, 0).x() - x0);
  return out;
}

std::vector<Row> incline_case(const Context&) {
  std::vector<Row> rows;
  const std::string name = "incline";
  constexpr double mu = 0.6;
  // Holding: no creep beyond 1e-3 r over 1 s once the contact has settled
  // (the elastic Mindlin set-up of a few um happens in the first 0.2 s).
  const double hold_limit = 1e-3 * radius;
  const auto hold = incline(20.0, mu, contact::TangentialModel::mindlin, true);
  rows.push_back(absolute_row(name, "Mindlin tan(20deg)<mu: creep over 1 s (m)", hold.creep, 0.0, hold_limit));
  // Sliding: a = g (sin - mu cos); 2 % as asked (pitching of the fiber and
  // the damped normal contact perturb the normal force slightly).
  const double tilt = 40.0 * pi / 180.0;
  const double a_ref = 9.81 * (std::sin(tilt) - mu * std::cos(tilt));
  const auto slide = incline(40.0, mu, contact::TangentialModel::mindlin, false);
  rows.push_back(relative_row(name, "Mindlin tan(40deg)>mu: acceleration (m/s^2)", slide.acceleration, a_ref, 0.02));
  const auto cslide = incline(40.0, mu, contact::TangentialModel::coulomb, false);
  rows.push_back(relative_row(name, "Coulomb tan(40deg)>mu: acceleration (m/s^2)", cslide.acceleration, a_ref, 0.02));
  // Coulomb cannot hold (no static friction): the row passes when it creeps
  // farther than the Mindlin limit; the value is the creep distance.
  const auto creep = incline(20.0, mu, contact::TangentialModel::coulomb, true);
  Row r{name, "Coulomb tan(20deg)<mu: creep over 1 s (m), pass = creeps", creep.creep, hold_limit, 0.0, false,
        std::isfinite(creep.creep) && creep.creep > hold_limit};
  rows.push_back(r);
  return rows;
}

// --- oblique impacts onto a wall -------------------------------------------
// A one-element fiber standing on its end (axis along z) hits the wall with
// its hemisphere (Eq. 23) at speed v and incidence psi from the normal,
// moving in the x-z plane. When the contact slides throughout, J_t / J_n = mu
// exactly (Coulomb's limit); below the gross-sliding angle it is smaller.
// (An element parallel to the wall is no use here: its line law is ~250x
// stiffer than the Mindlin K_t = 8 G* a, so Mindlin sticks during the whole
// impact up to psi ~ 89.5 deg; see docs/verification.md.)
double impulse_ratio(double psi_deg, double mu, contact::TangentialModel model) {
  Scene s;
  s.source = "oblique_impact";
  s.materials.push_back(case_material(0.016, rigid_bonds));
  s.contact.tangential = model;
  s.contact.mu_fw = mu;
  const double gap = 1e-6;
  s.fibers = {fiber(Vector3d(0, 0, gap), Vector3d::UnitZ(), short_length, 2)};
  s.walls = {plane("wall", Vector3d::Zero(), Vector3d::UnitZ())};
  Simulation probe(s);
  s.dt = 0.2 * probe.critical_time_step();
  Simulation sim(s);
  const double psi = psi_deg * pi / 180.0, v = 0.2;
  for (auto& u : sim.nodes().v) u = Vector3d(v * std::sin(psi), 0.0, -v * std::cos(psi));
  const Vector3d before = fiber_velocity(sim, 0);
  const auto touching = [](Simulation& x) { return engine(x).stats().fiber_wall; };
  const auto vz = [](const Simulation& x) { return -fiber_velocity(x, 0).z(); };
  run_impact(sim, touching, vz, 2000000);
  const Vector3d dv = fiber_velocity(sim, 0) - before;
  return std::abs(dv.x()) / std::abs(dv.z());
}

std::vector<Row> oblique_impact(const Context& ctx) {
  std::vector<Row> rows;
  const std::string name = "oblique_impact";
  constexpr double mu = 0.5;
  // Coulomb slides during the whole contact at these angles: ratio = mu to
  // round-off (at 60 deg the tipping fiber's contact point stops sliding:
  // 0.35). Mindlin starts every contact sticking (K_t ~ sqrt(delta) builds
  // the force up from zero), so its ratio approaches mu from below; 2 %.
  for (const double psi : {75.0, 80.0, 85.0})
    rows.push_back(relative_row(name, "Coulomb psi=" + std::to_string(static_cast<int>(psi)) + " J_t/J_n vs mu",
                                impulse_ratio(psi, mu, contact::TangentialModel::coulomb), mu, 1e-6));
  for (const double psi : {75.0, 85.0})
    rows.push_back(relative_row(name, "Mindlin psi=" + std::to_string(static_cast<int>(psi)) + " J_t/J_n vs mu",
                                impulse_ratio(psi, mu, contact::TangentialModel::mindlin), mu, 0.02));
  // Near-normal incidence: the contact sticks, the ratio stays below mu.
  const double low = impulse_ratio(20.0, mu, contact::TangentialModel::mindlin);
  // The sweep over incidence angles for plots (tangential / normal impulse).
  if (!ctx.out_dir.empty()) {
    std::filesystem::create_directories(ctx.out_dir);
    std::ofstream csv(ctx.out_dir / "oblique_impact.csv");
    csv << "psi_deg,tan_psi,ratio_coulomb,ratio_mindlin,mu\n";
    for (int psi = 5; psi <= 85; psi += 5)
      csv << psi << "," << std::tan(psi * pi / 180.0) << ","
          << impulse_ratio(psi, mu, contact::TangentialModel::coulomb) << ","
          << impulse_ratio(psi, mu, contact::TangentialModel::mindlin) << "," << mu << "\n";
  }
  rows.push_back(Row{name, "Mindlin psi=20 J_t/J_n, pass = below mu (sticks)", low, mu, 0.0, false,
                     std::isfinite(low) && low < mu});
  return rows;
}

}  // namespace

// dem/src/verify/example_cases.cpp: the shipped head_on.toml example.
Case head_on_example_case();

std::vector<Case> contact_cases() {
  return {
      {"head_on_collision", "two free one-element fibers end to end: duration and restitution vs 1-DOF ODE",
       head_on_collision},
      {"wall_impact", "element end onto a flat wall: duration and restitution vs 1-DOF ODE", wall_impact},
      {"crossed_squeeze", "crossed fibers (90/60/30 deg) squeezed between plates: Eq. 19 / Eq. 21",
       crossed_squeeze},
      {"parallel_squeeze", "parallel fibers squeezed between plates: Eq. 18", parallel_squeeze},
      {"incline", "fiber on an inclined plane: Mindlin holds, sliding at g (sin - mu cos), Coulomb creeps",
       incline_case},
      {"oblique_impact", "element onto a wall over incidence angles: J_t / J_n = mu when sliding",
       oblique_impact},
      head_on_example_case(),
  };
}

}  // namespace fiberdem::verify
