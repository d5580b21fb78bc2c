// The integrator with the bond model: energy conservation without damping,
// and the decay rate of a one-bond oscillator with bond damping (Eqs. 3, 7).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fiberdem/simulation.hpp"
#include "test_fiber.hpp"
#include "tolerances.hpp"

namespace fiberdem {
namespace {

constexpr double kPi = std::numbers::pi;
// The energy is really exchanged, not a trivially rigid motion: the largest
// bond energy is at least 10 % of E0 (free fiber) or 0.1 % of E0 (tumbling).
constexpr double kMinBondShareFree = 0.1;
constexpr double kMinBondShareTumbling = 1e-3;
// Window-mean drift of the tumbling fiber: the figure (docs/verification.md).
constexpr double kTumblingDriftTolerance = 1e-4;
// Undamped oscillator: Verlet is symplectic, peak amplitudes constant to
// O((omega dt)^2) = 1e-5 with peak refinement ~1e-7: the decrement below 1e-6.
constexpr double kUndampedDecrement = 1e-6;

double total_energy(const Simulation& sim) {
  const Energies e = sim.energies();
  return e.kinetic() + e.bond_elastic;
}

// Random translational and angular velocities with zero mean: a vibrating
// free fiber exciting all its modes (translations ~1 cm/s, spins ~1 rad/s).
void randomize_velocities(Simulation& sim, std::uint64_t seed, double v, double w) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i) {
    nd.v[i] = v * Vec3(g(rng), g(rng), g(rng));
    nd.w[i] = w * Vec3(g(rng), g(rng), g(rng));
  }
}

TEST(Energy, UndampedVibratingFiberConservesTotalEnergy) {
  // Paper fiber, 11 nodes, dt = 6e-6 s (paper), 1e5 steps = 0.6 s.
  Simulation sim(test::paper_fiber_scene(11, 6e-6));
  randomize_velocities(sim, 42, 0.01, 1.0);
  const double e0 = total_energy(sim);
  ASSERT_GT(e0, 0.0);
  constexpr int kSteps = 100000, kWindow = 2000;
  double first = 0.0, last = 0.0, worst = 0.0, bond_max = 0.0;
  for (int n = 1; n <= kSteps; ++n) {
    sim.step();
    const double e = total_energy(sim);
    worst = std::max(worst, std::abs(e - e0));
    bond_max = std::max(bond_max, sim.energies().bond_elastic);
    if (n <= kWindow) first += e / kWindow;
    if (n > kSteps - kWindow) last += e / kWindow;
  }
  // The energy is really exchanged (not a trivially rigid motion).
  EXPECT_GT(bond_max, kMinBondShareFree * e0);
  // Secular drift (window means at start and end): acceptance of the issue.
  constexpr double kDriftTolerance = 1e-4;
  EXPECT_LT(std::abs(last - first) / e0, kDriftTolerance);
  RecordProperty("relative_drift", test::fmt(std::abs(last - first) / e0));
  RecordProperty("relative_excursion", test::fmt(worst / e0));
  // Velocity Verlet keeps a shadow energy; the measured one oscillates by
  // O((omega dt)^2) of the highest modes: omega_max dt = 2 dt / dt_c =
  // 0.17 here, (omega dt)^2 / 8 = 4e-3 bounds the excursion.
  const double wdt = 2.0 * sim.dt() / sim.critical_time_step();
  EXPECT_LT(worst / e0, wdt * wdt / 8.0);
}

// A free fiber tumbling and vibrating (issue 16, the energy source of the
// two open stick cases): no gravity, walls or damping; the fiber's initial
// motion from the scene's own keys (fibers[].angular_velocity, a spin with a
// component along the fiber, node_velocities in a bending shape,
// node_angular_velocities for twist and bend); dt a quarter of the bonds'
// critical step. A closed undamped system: the window means of the total
// energy at the start and the end of 1e5 steps must agree to 1e-4 (the
// issue's acceptance). Before the half-step bond frame (model/bond_lanes.hpp)
// the stored shear lagged half a step's rotation: energy grew e-fold every
// ~0.05 s and the 5-node case went non-finite at step 39,077; at W = 0 (bending
// alone) it fell by 2.3 %.
struct Tumble {
  int nodes;
  double length, spin, bend_speed, node_spin;
};

double tumbling_drift(const Tumble& c, double* excursion, double* bond_share) {
  Scene s = test::paper_fiber_scene(c.nodes, 1.0);
  FiberSpec& f = s.fibers[0];
  f.length = c.length;
  f.angular_velocity = c.spin * Vec3(0.3, 1.0, 0.2).normalized();
  for (int k = 0; k < c.nodes; ++k) {
    const double u = static_cast<double>(k) / (c.nodes - 1) - 0.5;
    f.node_velocities.push_back(
        c.bend_speed * Vec3(0.0, std::cos(kPi * u) - 2.0 / kPi, 0.5 * std::sin(2.0 * kPi * u)));
    f.node_angular_velocities.push_back(c.node_spin * Vec3(std::sin(2.0 * kPi * u), 0.3, 0.0));
  }
  s.dt = 0.25 * Simulation(s).critical_time_step();
  Simulation sim(s);
  const double e0 = total_energy(sim);
  constexpr int kSteps = 100000, kWindow = 2000;
  double first = 0.0, last = 0.0, worst = 0.0, bond_max = 0.0;
  for (int n = 1; n <= kSteps; ++n) {
    sim.step();
    const double e = total_energy(sim);
    if (!std::isfinite(e)) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(e - e0));
    bond_max = std::max(bond_max, sim.energies().bond_elastic);
    if (n <= kWindow) first += e / kWindow;
    if (n > kSteps - kWindow) last += e / kWindow;
  }
  *excursion = worst / e0;
  *bond_share = bond_max / e0;
  return std::abs(last - first) / e0;
}

TEST(Energy, FreeTumblingVibratingFiberConservesTotalEnergy) {
  // The stick cases' fiber (5 nodes, 20 mm; 200 rad/s, 0.5 m/s bending) and
  // the paper fiber (11 nodes, 60 mm; 100 rad/s, 1 m/s, 20 rad/s node spins).
  const Tumble cases[] = {
      {5, 0.02, 200.0, 0.5, 0.0}, {11, 0.06, 100.0, 1.0, 20.0}, {5, 0.02, 0.0, 0.5, 0.0}};
  int k = 0;
  for (const Tumble& c : cases) {
    double excursion = 0.0, bond_share = 0.0;
    const double drift = tumbling_drift(c, &excursion, &bond_share);
    EXPECT_LT(drift, kTumblingDriftTolerance)
        << "case " << k << " (N_n " << c.nodes << ", spin " << c.spin << " rad/s)";
    EXPECT_GT(bond_share, kMinBondShareTumbling)
        << "case " << k << ": the bonds must really be loaded";
    RecordProperty("drift_" + std::to_string(k), test::fmt(drift));
    RecordProperty("excursion_" + std::to_string(k), test::fmt(excursion));
    ++k;
  }
}

struct Oscillator {
  double stretch0_amplitude = 0.0;
  std::vector<double> peaks;  // successive maxima of the bond stretch
  double m_osc = 0.0, kn = 0.0, cn = 0.0, dt = 0.0;
};

// Axial one-bond oscillator: a 2-node paper fiber (l_b = 57.6 mm) with
// beta_b > 0; both nodes free (symmetric initial velocities) or node 0 fixed
// in translation. No rotation or shear is excited.
Oscillator run_oscillator(bool fix_node0, double beta) {
  Scene s = test::paper_fiber_scene(2, 1.0);
  s.materials[0].bond_damping = beta;
  if (fix_node0) s.fixed.push_back(FixedNode{0, 0, true, false});
  Simulation probe(s);
  Oscillator o;
  o.kn = probe.params_of_bond(0).kn;
  o.cn = probe.params_of_bond(0).cn;
  const double m0 = probe.nodes().mass[0], m1 = probe.nodes().mass[1];
  // The mass of the relative coordinate: m0 m1 / (m0 + m1), or m1 alone.
  o.m_osc = fix_node0 ? m1 : m0 * m1 / (m0 + m1);
  const double period = 2.0 * kPi / std::sqrt(o.kn / o.m_osc);
  s.dt = period / 2000.0;
  Simulation sim(s);
  o.dt = s.dt;
  if (fix_node0) {
    sim.nodes().v[1] = Vec3(0.01, 0, 0);
  } else {
    sim.nodes().v[0] = Vec3(-0.005, 0, 0);
    sim.nodes().v[1] = Vec3(0.005, 0, 0);
  }
  const double l0 = sim.params_of_bond(0).rest_length;
  std::vector<double> y;
  for (int n = 0; n < 12 * 2000; ++n) {
    sim.step();
    y.push_back((sim.nodes().x[1] - sim.nodes().x[0]).norm() - l0);
  }
  // Peaks refined by a parabola through the three samples around each.
  for (std::size_t k = 1; k + 1 < y.size(); ++k) {
    if (y[k] > y[k - 1] && y[k] >= y[k + 1] && y[k] > 0.0) {
      const double a = y[k - 1], b = y[k], c = y[k + 1];
      o.peaks.push_back(b + (a - c) * (a - c) / (8.0 * (2.0 * b - a - c)));
    }
  }
  return o;
}

// Predicted logarithmic decrement of m x'' + c x' + K x = 0.
double predicted_decrement(const Oscillator& o) {
  const double zeta = o.cn / (2.0 * std::sqrt(o.m_osc * o.kn));
  return 2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta);
}

double measured_decrement(const Oscillator& o) {
  const std::size_t n = o.peaks.size() - 1;
  return std::log(o.peaks.front() / o.peaks.back()) / static_cast<double>(n);
}

// Velocity Verlet with the damping evaluated at half-step velocities:
// errors O((omega dt)^2) = (2 pi / 2000)^2 = 1e-5 relative; peak refinement
// error ~1e-7. 1e-3 leaves margin while a wrong mass convention (factor
// sqrt 2 in zeta) or a missing damping term is far outside.
constexpr double kDecrementTolerance = 1e-3;

TEST(BondDamping, FreeOneBondOscillatorDecaysAtEq7Rate) {
  const double beta = 0.05;
  const Oscillator o = run_oscillator(false, beta);
  ASSERT_GE(o.peaks.size(), 10u);
  // Convention (make_bond_params / simulation.cpp): c_n = beta sqrt(2 m* K_n)
  // with m* the pair's effective mass, here exactly the oscillator mass, so
  // zeta = beta / sqrt(2).
  EXPECT_NEAR(o.cn, beta * std::sqrt(2.0 * o.m_osc * o.kn), test::kRelRoundOff * o.cn);
  const double pred = predicted_decrement(o);
  EXPECT_NEAR(pred, 2.0 * kPi * (beta / std::sqrt(2.0)) / std::sqrt(1.0 - beta * beta / 2.0),
              test::kRelRoundOff);  // decrement ~0.2: the same closed form, round-off
  EXPECT_NEAR(measured_decrement(o), pred, kDecrementTolerance * pred);
  RecordProperty("decrement_rel_error", test::fmt(measured_decrement(o) / pred - 1.0));
}

TEST(BondDamping, OneBondOscillatorWithFixedNodeDecaysAtEq7Rate) {
  const double beta = 0.08;
  const Oscillator o = run_oscillator(true, beta);
  ASSERT_GE(o.peaks.size(), 10u);
  // Same c_n (effective mass of the unfixed pair), oscillator mass m_1:
  // zeta = beta sqrt(2 m1/2 K) / (2 sqrt(m1 K)) = beta / 2.
  const double pred = predicted_decrement(o);
  EXPECT_NEAR(pred, 2.0 * kPi * (beta / 2.0) / std::sqrt(1.0 - beta * beta / 4.0),
              test::kRelRoundOff);
  EXPECT_NEAR(measured_decrement(o), pred, kDecrementTolerance * pred);
  RecordProperty("decrement_rel_error", test::fmt(measured_decrement(o) / pred - 1.0));
}

TEST(BondDamping, UndampedOscillatorDoesNotDecay) {
  const Oscillator o = run_oscillator(false, 0.0);
  ASSERT_GE(o.peaks.size(), 10u);
  // Verlet is symplectic: peak amplitudes constant to O((omega dt)^2).
  EXPECT_LT(std::abs(measured_decrement(o)), kUndampedDecrement);
}

}  // namespace
}  // namespace fiberdem
