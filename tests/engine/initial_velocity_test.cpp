// Initial velocities of fibers (issue 16, item 5; docs/scene-format.md,
// [[fibers]] velocity, angular_velocity, node_velocities,
// node_angular_velocities): the rigid-body field v + w x (x - x_cm) and spin
// w at t = 0, per-node additions, fixed DOFs at rest, free flight, and a
// checkpoint/resume that does not apply them again.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <numbers>

#include "fiberdem/io/checkpoint.hpp"
#include "fiberdem/simulation.hpp"
#include "scene_builder.hpp"

namespace fiberdem {
namespace {

using test::SceneBuilder;

// Momentum is conserved exactly by the pairwise bond forces: round-off of
// the sums over 5000 steps, 1e-12 m on the centre of mass.
constexpr double kMomentumRoundOff = 1e-12;
// A sudden centrifugal load overshoots each axial mode to twice its static
// stretch (measured 2.07x): 3x bounds it.
constexpr double kMaxOvershoot = 3.0;
// Verlet's energy error, O((omega dt)^2) of the excited axial modes:
// measured 7e-9 of E0; 1e-6 bounds it.
constexpr double kEnergyError = 1e-6;

using Eigen::Vector3d;

// Tolerance of formulas evaluated in doubles on O(1) values: round-off.
constexpr double kRoundOff = 1e-12;

Scene one_fiber(const FiberSpec& f) { return SceneBuilder().fiber(f).dt(1e-5).build(); }

// Lumped centre of mass and total mass, from the positions and masses.
Vector3d centre_of_mass(const Simulation& sim, double* mass = nullptr) {
  Vector3d mx = Vector3d::Zero();
  double m = 0.0;
  for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
    mx += sim.nodes().mass[i] * sim.nodes().x[i];
    m += sim.nodes().mass[i];
  }
  if (mass) *mass = m;
  return mx / m;
}

TEST(InitialVelocity, FiberVelocityAndSpinAreARigidBodyFieldAboutTheCentreOfMass) {
  FiberSpec f;
  f.direction = Vector3d(1.0, 0.5, -0.2).normalized();
  f.start = Vector3d(0.01, -0.02, 0.03);
  f.velocity = Vector3d(0.3, -0.1, 0.2);
  f.angular_velocity = Vector3d(2.0, -5.0, 7.0);
  const Simulation sim(one_fiber(f));
  double m = 0.0;
  const Vector3d cm = centre_of_mass(sim, &m);
  Vector3d p = Vector3d::Zero();
  for (std::size_t i = 0; i < sim.nodes().size(); ++i) {
    const Vector3d expect = f.velocity + f.angular_velocity.cross(sim.nodes().x[i] - cm);
    EXPECT_LT((sim.nodes().v[i] - expect).norm(), kRoundOff) << "node " << i;
    EXPECT_EQ(sim.nodes().w[i], f.angular_velocity) << "node " << i;
    p += sim.nodes().mass[i] * sim.nodes().v[i];
  }
  // Linear momentum M v: the spin about the centre of mass adds none.
  EXPECT_LT((p / m - f.velocity).norm(), kRoundOff);
}

TEST(InitialVelocity, PerNodeEntriesAddToTheRigidBodyField) {
  FiberSpec f;
  f.nodes = 4;
  f.velocity = Vector3d(0.0, 0.0, 1.0);
  f.node_velocities = {Vector3d(1, 0, 0), Vector3d(0, 2, 0), Vector3d(0, 0, 3),
                       Vector3d(-1, -1, -1)};
  f.node_angular_velocities = {Vector3d(0, 0, 9), Vector3d::Zero(), Vector3d::Zero(),
                               Vector3d(4, 0, 0)};
  const Simulation sim(one_fiber(f));
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(sim.nodes().v[i], f.velocity + f.node_velocities[i]) << "node " << i;
    EXPECT_EQ(sim.nodes().w[i], f.node_angular_velocities[i]) << "node " << i;
  }
}

TEST(InitialVelocity, FixedDegreesOfFreedomStayAtRest) {
  // The parser refuses this (SceneParserInitialMotion.FixedNodesMustStartAtRest);
  // a scene built in code gets the constraint.
  FiberSpec f;
  f.velocity = Vector3d(0.0, 0.0, 1.0);
  f.angular_velocity = Vector3d(1.0, 0.0, 0.0);
  Scene s = one_fiber(f);
  s.fixed = {{0, 0, true, false}, {0, -1, false, true}};
  Simulation sim(s);
  EXPECT_TRUE(sim.nodes().v[0].isZero(0.0));
  EXPECT_FALSE(sim.nodes().w[0].isZero(0.0));
  EXPECT_FALSE(sim.nodes().v[10].isZero(0.0));
  EXPECT_TRUE(sim.nodes().w[10].isZero(0.0));
  for (int n = 0; n < 10; ++n) sim.step();
  EXPECT_TRUE(sim.nodes().v[0].isZero(0.0));
}

TEST(InitialVelocity, FreeFiberTranslatesAndSpinsRigidly) {
  // No external forces: the centre of mass moves at v; a spin about an axis
  // through the centre keeps the energy, and the bonds stretch only by the
  // centrifugal load of the rotation.
  FiberSpec f;
  f.velocity = Vector3d(0.2, -0.1, 0.05);
  f.angular_velocity = Vector3d(0.0, 0.0, 20.0);  // about z, perpendicular to the fiber
  Scene s = one_fiber(f);
  Simulation sim(s);
  const Vector3d cm0 = centre_of_mass(sim);
  const double e0 = sim.energies().kinetic();
  // Static centrifugal stretch of bond k: the nodes beyond it need the
  // inward force w^2 sum_{j>k} m_j r_j (r_j along the fiber from the centre),
  // carried by K_n = E_b pi r^2 / l_b (Eq. 3).
  const double l_b = (f.length - 2.0 * f.radius) / (f.nodes - 1);
  const double k_n = s.materials[0].bond_youngs * std::numbers::pi * f.radius * f.radius / l_b;
  const double w2 = f.angular_velocity.squaredNorm();
  double static_stretch = 0.0;
  for (int k = 0; k + 1 < f.nodes; ++k) {
    double t = 0.0;
    for (int j = k + 1; j < f.nodes; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      t += sim.nodes().mass[ju] * w2 * (sim.nodes().x[ju] - cm0).dot(f.direction);
    }
    static_stretch = std::max(static_stretch, std::abs(t) / k_n);
  }
  const int steps = 5000;
  double max_stretch = 0.0, max_energy_error = 0.0;
  for (int n = 0; n < steps; ++n) {
    sim.step();
    for (int i = 0; i + 1 < f.nodes; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      max_stretch =
          std::max(max_stretch, std::abs((sim.nodes().x[iu + 1] - sim.nodes().x[iu]).norm() - l_b));
    }
    const Energies e = sim.energies();
    max_energy_error = std::max(max_energy_error, std::abs(e.kinetic() + e.bond_elastic - e0));
  }
  const double t = steps * s.dt;
  // Momentum is conserved exactly by the bonds (pairwise forces): only
  // round-off in the sums over 5000 steps.
  EXPECT_LT((centre_of_mass(sim) - (cm0 + f.velocity * t)).norm(), kMomentumRoundOff);
  // The centrifugal load acts suddenly on the unstretched fiber: each axial
  // mode overshoots to twice its static part (undamped), so the peak is
  // about 2 x static (measured 2.07 x); 3 x bounds it, and a spurious
  // bond load from the initial spin would exceed it.
  EXPECT_LT(max_stretch, kMaxOvershoot * static_stretch) << "static " << static_stretch;
  EXPECT_GT(max_stretch, static_stretch);  // the rotation did load the bonds
  // Verlet's energy error, O((omega dt)^2) of the excited axial modes:
  // measured 7e-9 of E0; 1e-6 bounds it.
  EXPECT_LT(max_energy_error, kEnergyError * e0);
}

TEST(InitialVelocity, ResumeTakesTheCheckpointsVelocitiesNotTheInitialOnes) {
  // Two fibers launched head on collide; after the collision their
  // velocities differ from the initial ones. A Simulation built from the
  // same scene (initial velocities applied) and restored from a checkpoint
  // must continue bitwise like the uninterrupted run.
  Material mat = test::paper_material();
  mat.contact_damping = 0.1;
  FiberSpec a = test::straight_fiber(Vector3d(-0.0201, 0.0, 0.0), Vector3d::UnitX(), 3, 0.02);
  FiberSpec b = test::straight_fiber(Vector3d(0.0001, 0.0, 0.0), Vector3d::UnitX(), 3, 0.02);
  a.velocity = Vector3d(0.5, 0.0, 0.0);
  b.velocity = Vector3d(-0.5, 0.0, 0.0);
  const Scene s =
      SceneBuilder().material(mat).fiber_contacts().fiber(a).fiber(b).dt_fraction(0.2).build();
  Simulation ref(s);
  const int before = 2000, after = 500;
  for (int n = 0; n < before; ++n) ref.step();
  ASSERT_LT(ref.nodes().v[0].x(), 0.4) << "no collision before the checkpoint";
  const auto file = std::filesystem::temp_directory_path() /
                    ("fiberdem_initial_velocity_" + std::to_string(::getpid()) + ".bin");
  save_checkpoint(ref, file);
  Simulation resumed(s);
  EXPECT_EQ(resumed.nodes().v[0], a.velocity);  // freshly built: initial velocities
  load_checkpoint(resumed, file, RestoreMode::resume);
  std::filesystem::remove(file);
  for (int n = 0; n < after; ++n) {
    ref.step();
    resumed.step();
  }
  for (std::size_t i = 0; i < ref.nodes().size(); ++i) {
    ASSERT_EQ(ref.nodes().x[i], resumed.nodes().x[i]) << "node " << i;
    ASSERT_EQ(ref.nodes().v[i], resumed.nodes().v[i]) << "node " << i;
    ASSERT_EQ(ref.nodes().w[i], resumed.nodes().w[i]) << "node " << i;
  }
}

}  // namespace
}  // namespace fiberdem
