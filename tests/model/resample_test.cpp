// packing.resample (model/resample.hpp): a fiber chain carried to another
// node count. The references are closed forms: the old polyline's nodes for
// positions, and for the loaded cantilever the elastica (the same 1 % as the
// cantilever test) plus statics (a resampled equilibrium stays put).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <numbers>
#include <string>
#include <unistd.h>
#include <vector>

#include "fiberdem/elastica.hpp"
#include "fiberdem/io/checkpoint.hpp"
#include "model/resample.hpp"  // library-internal header (dem/src)
#include "test_fiber.hpp"
#include "tolerances.hpp"
#include "verify/cantilever.hpp"

namespace fiberdem {
namespace {

namespace fs = std::filesystem;

// A chain on a circular arc (radius R) with uniform bond states: the
// resultants of pure bending, in the plane perpendicular to each bond.
struct Arc {
  std::vector<Vec3> x;
  std::vector<BondState> b;
};

Arc arc_chain(std::size_t nodes, double radius, double span_angle) {
  Arc a;
  for (std::size_t k = 0; k < nodes; ++k) {
    const double t = span_angle * static_cast<double>(k) / static_cast<double>(nodes - 1);
    a.x.emplace_back(radius * std::sin(t), radius * (1.0 - std::cos(t)), 0.0);
  }
  for (std::size_t k = 0; k + 1 < nodes; ++k) {
    BondState s{};
    s.axis = (a.x[k + 1] - a.x[k]).normalized();
    s.bend_moment = 0.02 * Vec3::UnitZ();  // perpendicular to every axis in the plane
    s.shear_force = 0.3 * Vec3::UnitZ();
    s.twist_moment = 1e-3 * static_cast<double>(k);  // linear along the fiber
    a.b.push_back(s);
  }
  return a;
}

constexpr double kExact = 1e-15;  // relative: copies and means of equal values
// Absolute round-off of the quantities below: twist moments 1e-3 k N m (a
// mean of up to 4 values: 1e-16; a copy: 1e-18), bend moments ~2e-2 N m
// (copied: 1e-17), node positions ~3e-2 m (interpolated: 1e-17), unit axes
// (normalised: 1e-15).
constexpr double kTwistMeanRoundOff = 1e-16;
constexpr double kTwistCopyRoundOff = 1e-18;
constexpr double kMomentCopyRoundOff = 1e-17;
constexpr double kPositionRoundOff = 1e-17;

TEST(ResampleChain, SubsampleByAnIntegerFactorKeepsTheOldNodesBitForBit) {
  const Arc a = arc_chain(41, 0.03, 1.2);
  for (std::size_t n : {21u, 11u, 5u, 2u}) {
    std::vector<Vec3> x(n);
    std::vector<BondState> b(n - 1);
    resample_chain(a.x, a.b, x, b);
    const std::size_t step = 40 / (n - 1);
    for (std::size_t j = 0; j < n; ++j) EXPECT_EQ(x[j], a.x[j * step]) << "n " << n << " node " << j;
    for (std::size_t j = 0; j + 1 < n; ++j) {
      EXPECT_NEAR(b[j].bend_moment.z(), 0.02, 0.02 * kExact);
      EXPECT_NEAR(b[j].shear_force.z(), 0.3, 0.3 * kExact);
      // The mean of a linear twist over bonds j*step .. (j+1)*step - 1.
      EXPECT_NEAR(b[j].twist_moment,
                  1e-3 * (static_cast<double>(j * step) + 0.5 * static_cast<double>(step - 1)),
                  kTwistMeanRoundOff);
      EXPECT_NEAR(b[j].axis.norm(), 1.0, test::kAbsRoundOff);
      EXPECT_NEAR(b[j].axis.dot((x[j + 1] - x[j]).normalized()), 1.0, test::kAbsRoundOff);
    }
  }
}

TEST(ResampleChain, SameCountIsTheIdentity) {
  const Arc a = arc_chain(11, 0.03, 1.2);
  std::vector<Vec3> x(11);
  std::vector<BondState> b(10);
  resample_chain(a.x, a.b, x, b);
  for (std::size_t j = 0; j < 11; ++j) EXPECT_EQ(x[j], a.x[j]);
  for (std::size_t j = 0; j < 10; ++j) {
    EXPECT_NEAR((b[j].bend_moment - a.b[j].bend_moment).norm(), 0.0, kMomentCopyRoundOff);
    EXPECT_NEAR(b[j].twist_moment, a.b[j].twist_moment, kTwistCopyRoundOff);
  }
}

TEST(ResampleChain, UpsampledNodesLieOnTheOldPolylineAtEvenParameter) {
  const Arc a = arc_chain(11, 0.03, 1.2);
  std::vector<Vec3> x(31);
  std::vector<BondState> b(30);
  resample_chain(a.x, a.b, x, b);
  for (std::size_t j = 0; j < 31; ++j) {
    // u = j / 3 in old node units: old node k = floor(u), fraction u - k.
    const std::size_t k = std::min<std::size_t>(j / 3, 9);
    const double f = static_cast<double>(j) / 3.0 - static_cast<double>(k);
    const Vec3 want = (1.0 - f) * a.x[k] + f * a.x[k + 1];
    EXPECT_NEAR((x[j] - want).norm(), 0.0, kPositionRoundOff) << "node " << j;
  }
  // Each new bond lies inside one old bond: it takes that bond's twist.
  for (std::size_t j = 0; j < 30; ++j)
    EXPECT_NEAR(b[j].twist_moment, 1e-3 * static_cast<double>(j / 3), kTwistCopyRoundOff) << j;
}

TEST(ResampleChain, RefusesChainsWithoutABond) {
  std::vector<Vec3> one(1, Vec3::Zero()), x(5);
  std::vector<BondState> none, b(4);
  EXPECT_THROW(resample_chain(one, none, x, b), std::invalid_argument);
}

// The paper's cantilever (alpha = 1: tip rotation ~0.4 rad) solved at one
// N_n, checkpointed, and restarted at another N_n with the load applied at
// once. The bond states carry the bending moment M(s) of the loaded beam, so
// the restart is an equilibrium up to the discretization: the tip moves by
// a small fraction of its deflection and the result is the elastica's. A
// restart with the states zeroed (a naive re-mesh that forgets the loads)
// moves the tip by about its whole deflection: the test can tell.
struct Restart {
  double y_start = 0.0, y_end = 0.0, y_ref = 0.0;
  RunStatus status = RunStatus::success;
};

Restart restart_cantilever(int from_nodes, int to_nodes, bool zero_states) {
  const fs::path dir = fs::temp_directory_path() /
                       ("fiberdem_resample_" + std::to_string(::getpid()) + "_" +
                        std::to_string(from_nodes) + "_" + std::to_string(to_nodes));
  fs::create_directories(dir);
  verify::CantileverSetup c;
  c.alpha = 1.0;
  c.nodes = from_nodes;
  {
    Simulation first(verify::cantilever_scene(c));
    first.run();
    if (zero_states)
      for (auto& s : first.bond_states()) s.shear_force = s.bend_moment = Vec3::Zero();
    save_checkpoint(first, dir / "checkpoint.bin");
  }
  c.nodes = to_nodes;
  Scene s = verify::cantilever_scene(c);
  s.loads[0].ramp_time = 0.0;  // the load is already carried
  Simulation sim(s);
  load_checkpoint(sim, dir / "checkpoint.bin", RestoreMode::resample);
  Restart r;
  const double span = c.length - 2.0 * c.radius;
  r.y_start = -sim.nodes().x[sim.node_index(0, -1)].y() / span;
  r.status = sim.run().status;
  r.y_end = -sim.nodes().x[sim.node_index(0, -1)].y() / span;
  r.y_ref = elastica_tip_load(1.0).y0_over_L;
  fs::remove_all(dir);
  return r;
}

constexpr double kElastica = 0.01;    // the cantilever test's tolerance
constexpr double kStaysPut = 0.01;    // of the deflection: N_n 11 vs 21 differ by ~0.5 %
constexpr double kNaiveMoves = 0.3;   // a restart without the loads moves by ~1x

class ResampleCantilever : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(ResampleCantilever, RestartsInEquilibriumAndConvergesToTheElastica) {
  const auto [from, to] = GetParam();
  const Restart r = restart_cantilever(from, to, false);
  EXPECT_EQ(r.status, RunStatus::success);
  EXPECT_NEAR(r.y_end, r.y_ref, kElastica * r.y_ref);
  EXPECT_LT(std::abs(r.y_end - r.y_start), kStaysPut * r.y_ref);
  RecordProperty("tip_move_over_deflection", test::fmt(std::abs(r.y_end - r.y_start) / r.y_ref));
  RecordProperty("rel_error", test::fmt(r.y_end / r.y_ref - 1.0));
}

INSTANTIATE_TEST_SUITE_P(Counts, ResampleCantilever,
                         ::testing::Values(std::pair{21, 11}, std::pair{11, 21}, std::pair{41, 11},
                                           std::pair{11, 11}));

TEST(ResampleCantilever, ARestartWithoutTheBondLoadsIsNotAnEquilibrium) {
  const Restart r = restart_cantilever(21, 11, true);
  EXPECT_GT(std::abs(r.y_end - r.y_start), kNaiveMoves * r.y_ref);
  RecordProperty("tip_move_over_deflection", test::fmt(std::abs(r.y_end - r.y_start) / r.y_ref));
}

}  // namespace
}  // namespace fiberdem
