// Critical time step: fiber_max_frequency against hand-computed normal modes,
// and runs of the paper fiber at 0.5, 0.9 and 1.1 times the estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fiberdem/io/scene_io.hpp"
#include "fiberdem/model/bond.hpp"
#include "fiberdem/model/stability.hpp"
#include "fiberdem/simulation.hpp"
#include "test_fiber.hpp"

namespace fiberdem {
namespace {

// Dense symmetric eigenproblem of size <= 66: a few ulps of the largest entry.
constexpr double kEigenRoundOff = 1e-10;
// fiber_max_frequency of a 2-node fiber against the largest of its four
// closed-form modes: the same eigenproblem, 1e-9 relative.
constexpr double kTwoNodeModes = 1e-9;
// model-notes: the bond axial, bending and twisting modes give dt_c from
// 1.8e-5 to 1.3e-4 s depending on the inertia convention.
constexpr double kPaperDtcMin = 1.8e-5;
constexpr double kPaperDtcMax = 1.3e-4;

BondParams only(double kn, double kt, double ktwist, double kbend, double length = 0.01) {
  BondParams p{};
  p.kn = kn;
  p.kt = kt;
  p.ktwist = ktwist;
  p.kbend = kbend;
  p.rest_length = length;
  return p;
}

const std::vector<bool> kFree2{false, false};

TEST(FiberMaxFrequency, TwoNodesAxialOnly) {
  // omega^2 = K (1/m1 + 1/m2) for two masses on a spring.
  const double k = 100.0, m1 = 2.0, m2 = 3.0;
  const double w = fiber_max_frequency(only(k, 0, 0, 0), {m1, m2}, {1.0, 1.0}, kFree2, kFree2);
  const double ref = std::sqrt(k * (1.0 / m1 + 1.0 / m2));
  EXPECT_NEAR(w, ref, kEigenRoundOff * ref);
}

TEST(FiberMaxFrequency, TwoNodesAxialOnlyWithFixedNode) {
  const double k = 100.0, m1 = 2.0, m2 = 3.0;
  const double w =
      fiber_max_frequency(only(k, 0, 0, 0), {m1, m2}, {1.0, 1.0}, {true, false}, {true, false});
  EXPECT_NEAR(w, std::sqrt(k / m2), kEigenRoundOff * std::sqrt(k / m2));
}

TEST(FiberMaxFrequency, TwoNodesTwistOnly) {
  const double k = 5.0, j1 = 0.5, j2 = 0.25;
  const double w = fiber_max_frequency(only(0, 0, k, 0), {1.0, 1.0}, {j1, j2}, kFree2, kFree2);
  const double ref = std::sqrt(k * (1.0 / j1 + 1.0 / j2));
  EXPECT_NEAR(w, ref, kEigenRoundOff * ref);
}

TEST(FiberMaxFrequency, ThreeNodeAxialChain) {
  // Free-free chain of equal masses: K/m [[1,-1,0],[-1,2,-1],[0,-1,1]] has
  // eigenvalues 0, 1, 3 (times K/m).
  const double k = 7.0, m = 0.5;
  const std::vector<bool> free3(3, false);
  const double w = fiber_max_frequency(only(k, 0, 0, 0), {m, m, m}, {1, 1, 1}, free3, free3);
  EXPECT_NEAR(w, std::sqrt(3.0 * k / m), kEigenRoundOff * std::sqrt(3.0 * k / m));
}

TEST(FiberMaxFrequency, TwoNodePaperBondAllModes) {
  // Two equal nodes (m, J), all four bond stiffnesses of the paper fiber.
  // In one transverse plane the shear strain is u_j - u_i - h (th_i + th_j)
  // (h = l/2) and the bend th_j - th_i; the modes separate into
  //   axial:            omega^2 = 2 K_n / m
  //   twist:            omega^2 = 2 K_twist / J
  //   shear-rotation:   u antisymmetric, th symmetric:
  //                     omega^2 = 2 K_t (1/m + h^2/J)
  //   bending:          th antisymmetric: omega^2 = 2 K_bend / J
  const double l = 0.00576, r = 1.2e-3;
  const BondParams p = make_bond_params(6.35e6, 0.3, r, l, 0.0, 1.0, 1.0);
  const double m = 2.976e-5, j = m * (l * l / 12.0 + r * r / 4.0);
  const double h = 0.5 * l;
  const double w2 = std::max({2.0 * p.kn / m, 2.0 * p.ktwist / j, 2.0 * p.kt * (1.0 / m + h * h / j),
                              2.0 * p.kbend / j});
  const double w = fiber_max_frequency(p, {m, m}, {j, j}, kFree2, kFree2);
  EXPECT_NEAR(w, std::sqrt(w2), kTwoNodeModes * std::sqrt(w2));
  // With the rod inertia the shear-rotation mode is the fastest one here.
  EXPECT_DOUBLE_EQ(w2, 2.0 * p.kt * (1.0 / m + h * h / j));
}

// A run of the 11-node paper fiber at `factor` x the critical estimate, all
// modes excited by random velocities; returns the summary and the largest
// total energy relative to the initial one.
struct Trial {
  RunSummary summary;
  double energy_ratio = 0.0;
  double dt_c = 0.0;
};

Trial run_at(double factor) {
  Scene s = test::paper_fiber_scene(11);
  const double dt_c = Simulation(s).critical_time_step();
  s.dt = factor * dt_c;
  s.allow_unstable_dt = true;
  constexpr int kSteps = 20000;
  s.duration = kSteps * s.dt;
  Simulation sim(s);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
    sim.nodes().v[i] = 0.01 * Vec3(g(rng), g(rng), g(rng));
    sim.nodes().w[i] = 1.0 * Vec3(g(rng), g(rng), g(rng));
  }
  const auto energy = [](const Simulation& x) {
    const Energies e = x.energies();
    return e.kinetic() + e.bond_elastic;
  };
  const double e0 = energy(sim);
  Trial t;
  t.dt_c = dt_c;
  t.summary = sim.run([&](const Simulation& x) {
    t.energy_ratio = std::max(t.energy_ratio, energy(x) / e0);
    return true;
  });
  return t;
}

// Measured energy of velocity Verlet in a mode with omega dt = 2 f oscillates
// by 1 / (1 - f^2) at most (5.3 at f = 0.9); 10 separates that from growth.
constexpr double kBoundedEnergyRatio = 10.0;

TEST(CriticalTimeStep, RunsAtHalfTheEstimateStayBounded) {
  const Trial t = run_at(0.5);
  EXPECT_EQ(t.summary.status, RunStatus::success) << t.summary.message;
  EXPECT_EQ(t.summary.steps, 20000);
  EXPECT_LT(t.energy_ratio, kBoundedEnergyRatio);
  RecordProperty("energy_ratio", test::fmt(t.energy_ratio));
  RecordProperty("dt_c", test::fmt(t.dt_c));
}

TEST(CriticalTimeStep, RunsAtNinetyPercentOfTheEstimateStayBounded) {
  const Trial t = run_at(0.9);
  EXPECT_EQ(t.summary.status, RunStatus::success) << t.summary.message;
  EXPECT_LT(t.energy_ratio, kBoundedEnergyRatio);
  RecordProperty("energy_ratio", test::fmt(t.energy_ratio));
}

TEST(CriticalTimeStep, RunAboveTheEstimateFailsNamingTheTimeStep) {
  const Trial t = run_at(1.1);
  EXPECT_EQ(t.summary.status, RunStatus::failure);
  EXPECT_EQ(t.summary.termination, Termination::blow_up);
  EXPECT_NE(t.summary.message.find("time step"), std::string::npos) << t.summary.message;
  EXPECT_LT(t.summary.steps, 20000);
  RecordProperty("failed_at_step", std::to_string(t.summary.steps));
}

TEST(CriticalTimeStep, PaperFiberEstimateIsWithinThePaperRange) {
  // model-notes: bond axial, bending and twisting modes give 1.8e-5 to
  // 1.3e-4 s depending on the inertia convention; the paper's 6e-6 s is below.
  const double dt_c = Simulation(test::paper_fiber_scene(11)).critical_time_step();
  EXPECT_GT(dt_c, kPaperDtcMin);
  EXPECT_LT(dt_c, kPaperDtcMax);
  // Sphere inertia 2/5 m r^2 makes the shear-rotation mode faster.
  Scene sphere = test::paper_fiber_scene(11);
  sphere.node_inertia = NodeInertia::sphere;
  EXPECT_LT(Simulation(sphere).critical_time_step(), dt_c);
}

}  // namespace
}  // namespace fiberdem
