// Damping independent of the mesh (issue 17, item 2; docs/model.md "Damping
// and the mesh"). With Material::damping_length = l the bonds are
// Kelvin-Voigt (c = tau k per spring, tau from Eqs. 7-10 at element length
// l) and the contact damping mass of Eq. 27 is the mass of l of fiber (point
// laws) or of the contact length (line laws). References, all independent of
// the code under test:
//  - a Kelvin-Voigt chain has damping matrix tau K, so each mode decays at
//    sigma = zeta omega = tau omega^2 / 2 (closed form), at any N_n;
//  - a stiff fiber dropped end-first on a floor is a rigid body on the Hertz
//    law of Eq. 23 with the Eq. 27 dashpot: the 1-DOF ODE, solved here by RK4.
// The paper's damping (damping_length = 0) is run alongside to show the
// N_n dependence these cases remove.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fiberdem/contact/normal_laws.hpp"
#include "fiberdem/model/bond.hpp"
#include "fiberdem/simulation.hpp"
#include "scene_builder.hpp"

namespace fiberdem {
namespace {

using test::SceneBuilder;

// Kelvin-Voigt damping sigma = tau omega^2 / 2 at every N_n: measured to
// 6e-4; 1 % leaves room for the peak fit.
constexpr double kKelvinVoigtTolerance = 0.01;
// The paper's damping falls as 1 / (N_n - 1): N_n 6 vs 61 should differ by
// 12x; demand more than 5x.
constexpr double kMinPaperDampingRatio = 5.0;

using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.2e-3, kL = 0.06;  // the paper's fiber (Table 1)
constexpr double kRho = 1157.5, kE = 6.35e6, kNu = 0.3;
// The paper's element length at N_n = 11: the reference damping length.
constexpr double kDampingLength = (kL - 2.0 * kR) / 10.0;
// Issue 17: the same decay or restitution at every N_n within 2 %.
constexpr double kMeshTolerance = 0.02;

Scene free_fiber(int nodes, double beta_b, double damping_length, double length = kL) {
  Material m = test::paper_material();
  m.bond_damping = beta_b;
  m.damping_length = damping_length;
  FiberSpec f;
  f.nodes = nodes;
  f.length = length;
  Scene s = SceneBuilder().material(m).fiber(f).no_gravity().no_vtk().build();
  s.stop.check_interval = 0;
  return s;
}

// Peaks of a sampled signal (strict local maxima above zero).
struct Ringdown {
  double sigma = 0.0;  // decay rate of the peak amplitudes (1/s)
  double omega = 0.0;  // undamped angular frequency, sqrt(omega_d^2 + sigma^2)
};

Ringdown fit_ringdown(const std::vector<double>& t, const std::vector<double>& y, double t_from) {
  std::vector<double> tp, lp;
  for (std::size_t k = 1; k + 1 < y.size(); ++k)
    if (t[k] >= t_from && y[k] > 0.0 && y[k] > y[k - 1] && y[k] >= y[k + 1]) {
      tp.push_back(t[k]);
      lp.push_back(std::log(y[k]));
    }
  Ringdown r;
  if (tp.size() < 4) return r;
  // Least squares line through (t, ln A).
  const double n = static_cast<double>(tp.size());
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (std::size_t k = 0; k < tp.size(); ++k) {
    st += tp[k];
    sl += lp[k];
    stt += tp[k] * tp[k];
    stl += tp[k] * lp[k];
  }
  r.sigma = -(n * stl - st * sl) / (n * stt - st * st);
  const double period = (tp.back() - tp.front()) / (n - 1.0);
  const double wd = 2.0 * kPi / period;
  r.omega = std::sqrt(wd * wd + r.sigma * r.sigma);
  return r;
}

// Free-free axial ringdown: node velocities along the first mode
// cos(pi x / L), the signal is the end-to-end stretch.
Ringdown axial_ringdown(int nodes, double beta_b, double damping_length) {
  Scene s = free_fiber(nodes, beta_b, damping_length);
  const double span = kL - 2.0 * kR;
  for (int i = 0; i < nodes; ++i) {
    const double x = span * i / (nodes - 1);
    s.fibers[0].node_velocities.push_back(Vector3d(1e-3 * std::cos(kPi * x / span), 0.0, 0.0));
  }
  {
    const Simulation probe(s);
    s.dt = 0.3 * probe.critical_time_step();
  }
  Simulation sim(s);
  std::vector<double> t, y;
  const auto last = static_cast<std::size_t>(nodes - 1);
  while (sim.time() < 0.02) {
    sim.step();
    t.push_back(sim.time());
    y.push_back((sim.nodes().x[last] - sim.nodes().x[0]).norm() - span);
  }
  return fit_ringdown(t, y, 2e-3);  // after the higher modes have died out
}

// Cantilever ringdown: a 20 mm fiber (first mode ~70 Hz), node 0 clamped,
// velocities along (x / L)^2, the signal is the tip's transverse displacement.
constexpr double kShort = 0.02;
Ringdown bending_ringdown(int nodes, double beta_b, double damping_length) {
  Scene s = free_fiber(nodes, beta_b, damping_length, kShort);
  s.fixed.push_back(FixedNode{0, 0, true, true});
  const double span = kShort - 2.0 * kR;
  for (int i = 0; i < nodes; ++i) {
    const double x = span * i / (nodes - 1) / span;
    s.fibers[0].node_velocities.push_back(Vector3d(0.0, 0.0, 1e-3 * x * x));
  }
  {
    const Simulation probe(s);
    s.dt = 0.3 * probe.critical_time_step();
  }
  Simulation sim(s);
  std::vector<double> t, y;
  const auto last = static_cast<std::size_t>(nodes - 1);
  while (sim.time() < 0.1) {
    sim.step();
    t.push_back(sim.time());
    y.push_back(sim.nodes().x[last].z());
  }
  return fit_ringdown(t, y, 0.015);
}

// tau of the springs at the reference length (Eqs. 7-10 with an interior
// node of a fiber with element length l: m* = rho A l / 2 about, J* likewise
// for the rod inertia rule), computed here from the closed forms.
double reference_tau_axial(double beta_b, double l) {
  const double area = kPi * kR * kR;
  const double m_star = 0.5 * kRho * (kPi * kR * kR * (kL - 2.0 * kR) + 4.0 / 3.0 * kPi * kR * kR * kR) *
                        l / kL;
  const double k = kE * area / l;
  return beta_b * std::sqrt(2.0 * m_star * k) / k;
}

TEST(MeshIndependentDamping, AxialModeDecaysAtTauOmegaSquaredOverTwoAtEveryNodeCount) {
  const double beta_b = 0.3;
  const double tau = reference_tau_axial(beta_b, kDampingLength);
  double sigma_ref = 0.0;
  for (int nodes : {61, 41, 21, 11, 6}) {
    const Ringdown kv = axial_ringdown(nodes, beta_b, kDampingLength);
    const Ringdown paper = axial_ringdown(nodes, beta_b, 0.0);
    if (sigma_ref == 0.0) sigma_ref = kv.sigma;
    std::printf("N_n %2d: Kelvin-Voigt sigma %.4g 1/s, omega %.5g rad/s, 2 sigma / (tau omega^2) %.5f;"
                " paper's damping sigma %.4g 1/s\n",
                nodes, kv.sigma, kv.omega, 2.0 * kv.sigma / (tau * kv.omega * kv.omega), paper.sigma);
    // The damping itself is exact at every N_n: sigma = tau omega^2 / 2
    // (measured to 6e-4; 1e-2 leaves room for the peak fit).
    EXPECT_NEAR(2.0 * kv.sigma / (tau * kv.omega * kv.omega), 1.0, kKelvinVoigtTolerance)
        << "N_n " << nodes;
    // The decay of the physical fiber within 2 % from N_n = 11 up. At N_n = 6
    // it is 2.9 % below N_n = 61 because the 5-element chain's axial
    // frequency is 1.5 % low (sigma ~ omega^2): elastic discretization, not
    // damping (measured 2026-12-22).
    if (nodes >= 11) {
      EXPECT_NEAR(kv.sigma / sigma_ref, 1.0, kMeshTolerance) << "N_n " << nodes;
    }
  }
}

TEST(MeshIndependentDamping, PaperDampingOfTheAxialModeChangesWithTheNodeCount) {
  // The problem this option solves, measured: with Eqs. 7-10 as printed the
  // damper c is the same at any l_b, so the rod's viscosity c l_b / A and the
  // modal decay fall as 1 / (N_n - 1).
  const Ringdown coarse = axial_ringdown(6, 0.3, 0.0);
  const Ringdown fine = axial_ringdown(61, 0.3, 0.0);
  std::printf("paper's bond damping: sigma %.4g 1/s at N_n 6, %.4g 1/s at N_n 61\n", coarse.sigma,
              fine.sigma);
  EXPECT_GT(coarse.sigma / fine.sigma, kMinPaperDampingRatio);
}

// tau of the bend spring at the reference length for the 20 mm fiber
// (Eq. 10: J* = half the rod inertia m (l^2/12 + r^2/4) of an interior node).
double reference_tau_bend(double beta_b, double l) {
  const double volume = kPi * kR * kR * (kShort - 2.0 * kR) + 4.0 / 3.0 * kPi * kR * kR * kR;
  const double m = kRho * volume * l / kShort;
  const double j_star = 0.5 * m * (l * l / 12.0 + kR * kR / 4.0);
  const double k = kE * kPi * std::pow(kR, 4) / 4.0 / l;
  return beta_b * std::sqrt(2.0 * j_star * k) / k;
}

TEST(MeshIndependentDamping, CantileverDecayIsTheSameAtEveryNodeCount) {
  const double beta_b = 0.3;
  const double tau_bend = reference_tau_bend(beta_b, kDampingLength);
  double sigma_ref = 0.0, over_ref = 0.0;
  for (int nodes : {31, 21, 11, 6}) {
    const Ringdown kv = bending_ringdown(nodes, beta_b, kDampingLength);
    const double over = kv.sigma / (kv.omega * kv.omega);  // tau_eff / 2
    if (sigma_ref == 0.0) {
      sigma_ref = kv.sigma;
      over_ref = over;
    }
    std::printf("cantilever N_n %2d: sigma %.4g 1/s, omega %.5g rad/s, sigma / omega^2 %.5g s\n",
                nodes, kv.sigma, kv.omega, over);
    // Damping per unit omega^2 (what the option makes mesh independent;
    // measured within 2e-4 of each other at N_n 6-41). sigma itself follows
    // the frequency: N_n = 6 is 2.7 % below N_n = 41 (omega 1.4 % low).
    EXPECT_NEAR(over / over_ref, 1.0, kMeshTolerance) << "N_n " << nodes;
    // Against the closed form tau_bend / 2 of a bending-only Kelvin-Voigt
    // beam: measured 0.56 % below (the shear springs, whose tau is
    // sqrt(E / G) = 1.6 x shorter, carry a small share of the mode).
    EXPECT_NEAR(2.0 * over / tau_bend, 1.0, kMeshTolerance) << "N_n " << nodes;
    if (nodes >= 11) {
      EXPECT_NEAR(kv.sigma / sigma_ref, 1.0, kMeshTolerance) << "N_n " << nodes;
    }
  }
}

// Rigid fiber (E_b = 1000 E_c) falling end-first on a floor at 0.1 m/s:
// Hertz of the hemisphere on the wall (Eq. 23) with the Eq. 27 dashpot,
// c sqrt(5/6) beta_c sqrt(2 m K), m the damping mass. The DEM restitution
// against the 1-DOF ODE of the fiber's mass on that law (RK4).
double ode_restitution(double mass, double damping_mass, double beta_c, double e_star, double v0) {
  const double a = 4.0 / 3.0 * e_star * std::sqrt(kR);  // F = a delta^1.5
  const auto accel = [&](double d, double v) {          // d: overlap, v = d'
    if (d <= 0.0) return 0.0;
    const double k = 1.5 * a * std::sqrt(d);
    const double f = a * d * std::sqrt(d) + std::sqrt(5.0 / 6.0) * beta_c *
                                                std::sqrt(2.0 * damping_mass * k) * v;
    return -std::max(0.0, f) / mass;
  };
  double d = 0.0, v = v0;
  const double h = 1e-8;
  do {
    const double k1d = v, k1v = accel(d, v);
    const double k2d = v + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
    const double k3d = v + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
    const double k4d = v + h * k3v, k4v = accel(d + h * k3d, v + h * k3v);
    d += h / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  } while (d > 0.0);
  return -v / v0;
}

double dem_restitution(int nodes, double beta_c, double damping_length, double* mass) {
  Scene s = free_fiber(nodes, 0.0, damping_length);
  s.materials[0].bond_youngs = 1000.0 * kE;
  s.materials[0].contact_damping = beta_c;
  s.fibers[0].direction = Vector3d(0.0, 0.0, 1.0);
  s.fibers[0].start = Vector3d(0.0, 0.0, 1e-7);
  s.fibers[0].velocity = Vector3d(0.0, 0.0, -0.1);
  Wall w = test::plane_wall("floor", Vector3d::Zero(), Vector3d::UnitZ());
  w.youngs = kE;  // a floor as soft as the fiber (a longer, deeper impact)
  w.poisson = kNu;
  s.walls = {w};
  {
    const Simulation probe(s);
    s.dt = 0.2 * probe.critical_time_step();
  }
  Simulation sim(s);
  double m = 0.0;
  for (std::size_t i = 0; i < sim.nodes().size(); ++i) m += sim.nodes().mass[i];
  if (mass) *mass = m;
  const auto vz = [&] {
    double p = 0.0;
    for (std::size_t i = 0; i < sim.nodes().size(); ++i) p += sim.nodes().mass[i] * sim.nodes().v[i].z();
    return p / m;
  };
  // Until the tip has left the floor again (and a little margin).
  while (sim.time() < 0.02 && !(vz() > 0.0 && sim.nodes().x[0].z() > kR + 1e-6)) sim.step();
  return vz() / 0.1;
}

TEST(MeshIndependentDamping, EndImpactRestitutionMatchesTheRigidBodyOdeAtEveryNodeCount) {
  const double beta_c = 0.3;
  const double e_star = contact::wall_effective_modulus(kE, kNu, kE, kNu);
  const double line = kRho * kPi * kR * kR;
  for (int nodes : {6, 11, 21, 41, 61}) {
    double mass = 0.0;
    const double e_dem = dem_restitution(nodes, beta_c, kDampingLength, &mass);
    const double e_ode = ode_restitution(mass, line * kDampingLength, beta_c, e_star, 0.1);
    const double e_paper = dem_restitution(nodes, beta_c, 0.0, nullptr);
    std::printf("end impact N_n %2d: e = %.5f (ODE %.5f); paper's damping mass: e = %.5f\n", nodes,
                e_dem, e_ode, e_paper);
    EXPECT_NEAR(e_dem / e_ode, 1.0, kMeshTolerance) << "N_n " << nodes;
  }
}

}  // namespace
}  // namespace fiberdem
