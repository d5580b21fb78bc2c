// Material extremes: bond/contact modulus ratio E_b / E_c from 1e-2 to 1e3
// (Material::bond_youngs vs Material::youngs), walls 500 x stiffer than the
// fibers (the paper's 3.2 GPa against 6.35 MPa), and friction mu = 0 and
// mu = 10. Each case at dt = 0.5 x the critical estimate unless it says
// otherwise, with an explicit physical expectation (conservation laws or a
// closed form).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "stability_scenes.hpp"

namespace fiberdem::stab {
namespace {

// The result structs' "never measured" value of the gains (no contact
// opened, no flight after the bounce): the expectations first check it moved.
constexpr double kNotMeasured = -1.0;
// The 0.5 r overlap guard (ContactOptions::max_overlap_ratio): the largest
// overlap stays below it.
constexpr double kOverlapGuard = 0.5;
// Energies: no gain above 0.1 % where the energy is exact (out of contact,
// friction only dissipates), 10 % during contact (bounded velocity-Verlet
// error plus the 2/5 or 1/2 F delta estimate of the stored energy).
constexpr double kExactEnergyGain = 1e-3;
constexpr double kContactEnergyGain = 0.1;
// Crossed impact: momentum conserved to 1e-9 of the initial (round-off of
// equal and opposite contact forces over ~1e4 steps); restitution at most 1,
// plus 1e-3 for the end-of-contact sampling.
constexpr double kMomentumRoundOff = 1e-9;
constexpr double kRestitutionSlack = 1e-3;
// Flat drop: the measured envelope of the flight energy is +2.6 % up to
// 0.25 x the estimate and +8.0 % up to 0.5 x (below): 3 % and 10 %.
constexpr double kFlatDropGainFine = 0.03;
constexpr double kFlatDropGainCoarse = 0.10;
// Frictionless slide: the horizontal momentum is exact, so the mean velocity
// (0.1 m/s) and the travel (2 mm) to round-off, 1e-12 m/s and 1e-12 m.
constexpr double kSlideVelocityRoundOff = 1e-12;
constexpr double kSlideTravelRoundOff = 1e-12;
// A slide under friction cannot stop sooner than the closed form (a rigid
// block's v0^2 / (2 mu g)); 0.95 x it for the discrete stop (the hops and the
// last step).
constexpr double kStopDistanceFraction = 0.95;
// Stopped: the Coulomb fiber's mean speed over the last 10 ms below 5 % of
// v0 (it rocks and walks on by 1-2 %, measured 1.9 %); the Mindlin fiber at
// rest, below 1e-3 v0 (measured 4.7e-4 v0), and at most 0.5 mm past the
// Coulomb distance (measured 88 um against 51); the groove's fiber below
// 2 % of v0 after 0.1 s with at most 1 % of its kinetic energy gained.
constexpr double kCoulombStoppedSpeed = 0.05;
constexpr double kMindlinStoppedSpeed = 1e-3;
constexpr double kMindlinExtraTravel = 0.5e-3;
constexpr double kGrooveStoppedSpeed = 0.02;
constexpr double kGrooveEnergyGain = 0.01;

Eigen::Vector3d momentum(const Simulation& sim, int fiber = -1) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i)
    if (fiber < 0 || nd.fiber[i] == static_cast<std::uint32_t>(fiber)) p += nd.mass[i] * nd.v[i];
  return p;
}

double mass_of(const Simulation& sim, int fiber) {
  double m = 0.0;
  const auto& nd = sim.nodes();
  for (std::size_t i = 0; i < nd.size(); ++i)
    if (nd.fiber[i] == static_cast<std::uint32_t>(fiber)) m += nd.mass[i];
  return m;
}

// ---------------------------------------------------------------------------
// E_b / E_c. Fiber B falls across fiber A (right angle, middle of an element
// of each) at 0.2 m/s; no gravity, no walls, no damping, Mindlin friction
// mu_ff = 1.4, dt = 0.5 x the estimate. Expectations: the run succeeds;
// total momentum is conserved (contact forces are equal and opposite, bonds
// internal) to 1e-9 of the initial; whenever no contact is active after the
// first one (exact energy: no contact term) the energy is at most 0.1 %
// above the initial (friction only dissipates); during contact at most 10 %
// (bounded velocity-Verlet error plus the stored-energy estimate of the laws,
// 2/5 or 1/2 F delta); the relative velocity of the centers of mass of B and
// A at the end is at most the approach speed (restitution <= 1); the largest
// overlap stays below the 0.5 r guard.
struct ImpactResult {
  RunSummary summary;
  double dt_c = 0.0, momentum_error = 0.0, energy_gain = 0.0, free_energy_gain = -1.0;
  double restitution = 0.0, max_overlap = 0.0;
};

ImpactResult crossed_impact(double eb_over_ec) {
  Material m = fiber_material();
  m.bond_youngs = eb_over_ec * m.youngs;
  const double lb = (kL - 2 * kR) / 10;
  Scene s = stability_scene(m)
                .fiber(fiber({-kL / 2 - lb / 2, 0, 0}, {1, 0, 0}))
                .fiber(fiber({0, -kL / 2 - lb / 2, 2 * kR + 0.1e-3}, {0, 1, 0}))
                .fiber_contacts()
                .build();
  ImpactResult r;
  r.dt_c = Simulation(s).critical_time_step();
  s.dt = 0.5 * r.dt_c;
  s.duration = 4e-3;
  Simulation sim(s);
  const double v0 = 0.2;
  for (std::size_t i = 0; i < sim.nodes().size(); ++i)
    if (sim.nodes().fiber[i] == 1) sim.nodes().v[i] = Eigen::Vector3d(0, 0, -v0);
  const Eigen::Vector3d p0 = momentum(sim);
  const double e0 = mechanical_energy(sim);
  bool touched = false;
  r.summary = sim.run([&](const Simulation& x) {
    r.momentum_error = std::max(r.momentum_error, (momentum(x) - p0).norm() / p0.norm());
    const double gain = mechanical_energy(x) / e0 - 1.0;
    r.energy_gain = std::max(r.energy_gain, gain);
    const bool contact = engine(x).stats().fiber_fiber > 0;
    touched = touched || contact;
    if (touched && !contact) r.free_energy_gain = std::max(r.free_energy_gain, gain);
    r.max_overlap = std::max(r.max_overlap, engine(x).stats().max_overlap_ratio);
    return true;
  });
  const double vb = momentum(sim, 1).z() / mass_of(sim, 1);
  const double va = momentum(sim, 0).z() / mass_of(sim, 0);
  r.restitution = (vb - va) / v0;
  return r;
}

class BondContactRatio : public ::testing::TestWithParam<double> {};

TEST_P(BondContactRatio, CrossedImpactConservesMomentumAndGainsNoEnergy) {
  const ImpactResult r = crossed_impact(GetParam());
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  EXPECT_LT(r.momentum_error, kMomentumRoundOff);
  EXPECT_LT(r.energy_gain, kContactEnergyGain);
  EXPECT_GT(r.free_energy_gain, kNotMeasured) << "the contact never opened";
  EXPECT_LT(r.free_energy_gain, kExactEnergyGain);
  EXPECT_LE(std::abs(r.restitution), 1.0 + kRestitutionSlack);
  EXPECT_LT(r.max_overlap, kOverlapGuard);
  RecordProperty("dt_c", fmt(r.dt_c));
  RecordProperty("energy_gain", fmt(r.energy_gain));
  RecordProperty("free_energy_gain", fmt(r.free_energy_gain));
  RecordProperty("restitution", fmt(r.restitution));
  RecordProperty("max_overlap_over_r", fmt(r.max_overlap));
  std::printf(
      "E_b/E_c %g: dt_c %.3g s, steps %lld, energy gain %.3g (out of contact %.3g), "
      "restitution %.3f, max overlap %.3g r\n",
      GetParam(), r.dt_c, static_cast<long long>(r.summary.steps), r.energy_gain,
      r.free_energy_gain, r.restitution, r.max_overlap);
}

INSTANTIATE_TEST_SUITE_P(Ratios, BondContactRatio,
                         ::testing::Values(1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3));

// ---------------------------------------------------------------------------
// Walls 500 x stiffer than the fibers (E_w = 3.2 GPa, E_c = 6.35 MPa): the
// paper fiber dropped onto the floor at 0.3 m/s (flat: 0.1 to 1 m/s), flat or tilted (one end
// first: wall_end -> partial line contact -> wall_parallel), under gravity,
// no damping, no friction work (the drop is vertical). The energy is exact
// while no contact is active (kinetic + bond + gravity), so the energy in
// flight after the bounce is the test: an elastic bounce returns what came
// in, no more.
struct DropResult {
  RunSummary summary;
  double energy_gain = 0.0;   // max over the run, contact energy estimated
  double flight_gain = -1.0;  // max after the first contact, no contact active
  double max_wall_overlap = 0.0;
};

DropResult drop(double tilt_deg, double dt, double speed = 0.3) {
  const double t = tilt_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Vector3d d(std::cos(t), 0.0, std::sin(t));
  // Lowest hemisphere 0.2 mm above the floor.
  Scene s = stability_scene()
                .fiber(fiber(Eigen::Vector3d(-kL / 2 * std::cos(t), 0.0, kR + 0.2e-3) - kR * d, d))
                .wall(plane("floor", 0.0, 1.0))
                .gravity(Eigen::Vector3d(0, 0, -9.81))
                .dt(dt)
                .build();
  s.duration = 0.01;
  Simulation sim(s);
  for (auto& v : sim.nodes().v) v = Eigen::Vector3d(0, 0, -speed);
  const double e0 = mechanical_energy(sim);
  DropResult r;
  bool touched = false;
  r.summary = sim.run([&](const Simulation& x) {
    const double gain = mechanical_energy(x) / e0 - 1.0;
    r.energy_gain = std::max(r.energy_gain, gain);
    const bool contact = engine(x).walls()[0].contacts > 0;
    touched = touched || contact;
    if (touched && !contact) r.flight_gain = std::max(r.flight_gain, gain);
    double zmin = 1.0;
    for (const auto& p : x.nodes().x) zmin = std::min(zmin, p.z());
    r.max_wall_overlap = std::max(r.max_wall_overlap, (kR - zmin) / kR);
    return true;
  });
  std::printf(
      "drop tilt %g deg at %g m/s, dt %.3g s: %s, energy gain %.3g, in flight %.3g, max wall "
      "overlap %.3g r\n",
      tilt_deg, speed, s.dt, r.summary.message.c_str(), r.energy_gain, r.flight_gain,
      r.max_wall_overlap);
  return r;
}

double floor_dt_c() {
  const Scene s = stability_scene()
                      .fiber(fiber({-kL / 2, 0, kR}, {1, 0, 0}))
                      .wall(plane("floor", 0.0, 1.0))
                      .build();
  return Simulation(s).critical_time_step();
}

// Tilted drops (0.5, 5, 45 deg: the contact starts at one end and spreads)
// at the paper's dt = 6e-6 s (0.17 x the estimate 3.51e-5 s) and at 0.9 x
// the estimate. Expectations: the run succeeds, the wall overlap stays below
// the 0.5 r guard, and the energy in flight after the bounce is at most
// 0.1 % above the initial (measured: -1 % to -6 %, friction mu_fw = 0.6 at
// the sliding end dissipates).
class StiffWallDrop : public ::testing::TestWithParam<double> {};

TEST_P(StiffWallDrop, PaperTimeStepBouncesWithoutEnergyGain) {
  const DropResult r = drop(GetParam(), 6e-6);
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  EXPECT_GT(r.flight_gain, kNotMeasured) << "no flight after the bounce";
  EXPECT_LT(r.flight_gain, kExactEnergyGain);
  EXPECT_LT(r.max_wall_overlap, kOverlapGuard);
  RecordProperty("flight_energy_gain", fmt(r.flight_gain));
}

TEST_P(StiffWallDrop, NinetyPercentOfTheEstimateBouncesWithoutEnergyGain) {
  const DropResult r = drop(GetParam(), 0.9 * floor_dt_c());
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  EXPECT_GT(r.flight_gain, kNotMeasured) << "no flight after the bounce";
  EXPECT_LT(r.flight_gain, kExactEnergyGain);
  EXPECT_LT(r.max_wall_overlap, kOverlapGuard);
  RecordProperty("flight_energy_gain", fmt(r.flight_gain));
}

INSTANTIATE_TEST_SUITE_P(Tilts, StiffWallDrop, ::testing::Values(0.5, 5.0, 45.0));

// Flat drop (all ten elements hit together, wall_parallel, Eq. 22): the
// line law is nearly linear, so the contact switches on with its full
// stiffness and the impact lasts only a few steps; the energy it returns
// depends on where in a step the contact starts, so it scatters in sign with
// dt. Measured envelope of the energy in flight after the bounce over drop
// speeds 0.1, 0.2, 0.3, 0.5 and 1 m/s: <= +2.6 % for dt <= 0.25 x the
// estimate (about +1.2 % of it is the model, see below), <= +8.0 % up to
// 0.5 x, +11 to +25 % at 0.6-0.75 x, +31 % to +272 % at 0.85-1.0 x (no guard
// stops these runs). Expectations: <= 3 % at 0.1 and 0.2 x, <= 10 % at 0.3,
// 0.4 and 0.5 x, for 0.1, 0.3 and 1 m/s. `fiberdem check` warns above 0.5 x.
TEST(StiffWallFlatDrop, EnergyErrorOfAFlatBounceIsBoundedUpToHalfTheEstimate) {
  const double dtc = floor_dt_c();
  for (double v : {0.1, 0.3, 1.0}) {
    for (double f : {0.1, 0.2, 0.3, 0.4, 0.5}) {
      const DropResult r = drop(0.0, f * dtc, v);
      EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
      EXPECT_GT(r.flight_gain, kNotMeasured) << "no flight after the bounce";
      EXPECT_LT(r.flight_gain, f <= 0.2 ? kFlatDropGainFine : kFlatDropGainCoarse)
          << "v " << v << " m/s, " << f << " x dt_c";
      EXPECT_LT(r.max_wall_overlap, kOverlapGuard);
    }
  }
}

// The flat bounce at the paper's dt. Until the flat-wall contact was the
// gradient of one energy (contact/wall_line.hpp) it returned +1.22 % energy
// (+1.14 % at 0.056 x the estimate: the model, not the step; 1.5e-3 just
// before): 12 of the 122 element-steps in contact were partial line
// contacts (one end in), the only non-gradient force of the scene.
TEST(StiffWallFlatDrop, PaperTimeStepBouncesWithoutEnergyGain) {
  const DropResult r = drop(0.0, 6e-6);
  RecordProperty("flight_energy_gain", fmt(r.flight_gain));
  std::printf("flat drop at 6 us: flight energy gain %.3g\n", r.flight_gain);
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  EXPECT_LT(r.flight_gain, kExactEnergyGain);
}

// ---------------------------------------------------------------------------
// Friction extremes: the paper fiber lying on the floor slides along its axis
// at v0 = 0.1 m/s under gravity.
struct SlideResult {
  RunSummary summary;
  double mean_vx_error = 0.0;  // mu = 0: max |P_x / M - v0|
  double travel = 0.0;         // x displacement of the center of mass
  double final_speed = 0.0;
  double energy_gain = 0.0;
  double dt = 0.0;
};

SlideResult slide(double mu, contact::TangentialModel model, double duration, double beta_c = 0.0) {
  Material mat = fiber_material();
  mat.contact_damping = beta_c;
  Wall floor = plane("floor", 0.0, 1.0);
  floor.friction = mu;
  test::SceneBuilder b = stability_scene(mat);
  b.fiber(fiber({-kL / 2, 0, kR}, {1, 0, 0})).wall(floor).gravity(Eigen::Vector3d(0, 0, -9.81));
  b.scene().contact.tangential = model;
  Scene s = b.dt_fraction(0.5).build();
  s.duration = duration;
  Simulation sim(s);
  const double v0 = 0.1;
  for (auto& v : sim.nodes().v) v = Eigen::Vector3d(v0, 0, 0);
  const double m = mass_of(sim, 0);
  auto com_x = [&](const Simulation& x) {
    double c = 0.0;
    for (std::size_t i = 0; i < x.nodes().size(); ++i) c += x.nodes().mass[i] * x.nodes().x[i].x();
    return c / m;
  };
  const double x0 = com_x(sim);
  const double e0 = mechanical_energy(sim);
  SlideResult r;
  r.dt = s.dt;
  r.summary = sim.run([&](const Simulation& x) {
    r.mean_vx_error = std::max(r.mean_vx_error, std::abs(momentum(x).x() / m - v0));
    r.energy_gain = std::max(r.energy_gain, mechanical_energy(x) / e0 - 1.0);
    return true;
  });
  r.travel = com_x(sim) - x0;
  r.final_speed = std::abs(momentum(sim).x() / m);
  return r;
}

TEST(FrictionExtremes, FrictionlessSlideKeepsItsVelocity) {
  // mu = 0: the floor's force is along its normal only, so the horizontal
  // momentum is conserved exactly (round-off).
  const SlideResult r = slide(0.0, contact::TangentialModel::mindlin, 0.02);
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  EXPECT_LT(r.mean_vx_error, kSlideVelocityRoundOff);
  EXPECT_NEAR(r.travel, 0.1 * r.summary.simulated_time, kSlideTravelRoundOff);
}

TEST(FrictionExtremes, MuTenCoulombStopsNoSoonerThanTheClosedFormAllows) {
  // Coulomb (Eq. 24): |F_t| = mu F_n while sliding and the floor carries the
  // weight on average, so the center of mass cannot stop in less than
  // v0^2 / (2 mu g) = 51.0 um (a rigid block stops exactly there). Measured:
  // 186.6 um in 0.03 s, 3.7 x (142.5 um before the wall line contact put its
  // resultant at the centroid, 2026-12-15; the hops now last longer than the
  // 0.01 s this test ran before): with mu r = 12 mm > l_b / 2 = 2.9 mm the friction moment
  // tips each element (the block-tipping criterion), the fiber hops and the
  // floor force is intermittent. After the stop the undamped fiber rocks on
  // the Coulomb floor: its centre of mass oscillates at +-3-6 mm/s (+-20 um)
  // and walks on by 1-2 % of v0 on average (Coulomb cannot hold, the paper's
  // argument). The final speed, a sample of that rocking, was below 1.5
  // mu g dt = 2.6 mm/s by chance before the bonds' half-step frame (issue 16;
  // main 5532204 reaches 3.0 mm/s at 0.022 s, this code 3.6 mm/s at 0.03 s).
  // Expectations: travel >= 0.95 x the closed form; stopped: the mean speed
  // over the last 10 ms below 5 % of v0 (measured 1.9 %); no energy gain
  // (> 0.1 %).
  const double mu = 10.0, g = 9.81, v0 = 0.1;
  const SlideResult early = slide(mu, contact::TangentialModel::coulomb, 0.02);
  const SlideResult r = slide(mu, contact::TangentialModel::coulomb, 0.03);
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  EXPECT_GE(r.travel, kStopDistanceFraction * v0 * v0 / (2 * mu * g));
  EXPECT_LT(
      std::abs(r.travel - early.travel) / (r.summary.simulated_time - early.summary.simulated_time),
      kCoulombStoppedSpeed * v0);
  EXPECT_LT(r.energy_gain, kExactEnergyGain);
  RecordProperty("travel_um", fmt(r.travel * 1e6));
  RecordProperty("final_speed", fmt(r.final_speed));
  std::printf("Coulomb mu 10: travel %.4g um (closed form %.4g), final speed %.3g m/s\n",
              r.travel * 1e6, 1e6 * v0 * v0 / (2 * mu * g), r.final_speed);
}

TEST(FrictionExtremes, MuTenMindlinStopsNoSoonerThanCoulombAllows) {
  // Mindlin (Eqs. 25, 28): the tangential force never exceeds mu F_n, so the
  // fiber cannot stop in less than v0^2 / (2 mu g); the tangential spring
  // then holds it (contact damping 0.1 damps the spring). Expectations: the
  // travel is at least 0.95 x the Coulomb distance and at most that plus
  // 0.5 mm; the fiber ends at rest (speed < 1e-3 v0 after 0.05 s); no energy
  // gain. Measured: 88.4 um, final speed 4.7e-5 m/s.
  const double mu = 10.0, g = 9.81, v0 = 0.1;
  const SlideResult r = slide(mu, contact::TangentialModel::mindlin, 0.05, 0.1);
  EXPECT_EQ(r.summary.status, RunStatus::success) << r.summary.message;
  const double coulomb = v0 * v0 / (2 * mu * g);
  EXPECT_GE(r.travel, kStopDistanceFraction * coulomb);
  EXPECT_LE(r.travel, coulomb + kMindlinExtraTravel);
  EXPECT_LT(r.final_speed, kMindlinStoppedSpeed * v0);
  EXPECT_LT(r.energy_gain, kExactEnergyGain);
  RecordProperty("travel_um", fmt(r.travel * 1e6));
  std::printf("Mindlin mu 10: travel %.4g um (Coulomb %.4g), final speed %.3g m/s\n",
              r.travel * 1e6, coulomb * 1e6, r.final_speed);
}

// Fiber B in the groove of two rigid parallel rails (every node fixed, axes
// 2r apart, contact normals 30 deg from the vertical), under gravity,
// launched along its axis at v0 = 0.1 m/s.
Scene groove_scene(double mu_ff) {
  const double h = std::sqrt(3.0) * kR;  // B's axis above the rails' plane
  Material m = fiber_material();
  m.contact_damping = 0.1;
  test::SceneBuilder b = stability_scene(m);
  b.fiber(fiber({-kL / 2, -kR, 0}, {1, 0, 0}))
      .fiber(fiber({-kL / 2, kR, 0}, {1, 0, 0}))
      .fiber(fiber({-kL / 2, 0, h}, {1, 0, 0}))
      .clamp_fiber(0)
      .clamp_fiber(1)
      .gravity(Eigen::Vector3d(0, 0, -9.81))
      .fiber_contacts();
  b.scene().contact.mu_ff = mu_ff;
  Scene s = b.dt_fraction(0.5).build();
  s.duration = 0.1;
  return s;
}

TEST(FrictionExtremes, MuTenBetweenFibersStopsTheSlideOfAFiberInAGroove) {
  // Fiber-fiber mu_ff = 10 (Mindlin, beta_c = 0.1): fiber B lies in the
  // groove of two rigid parallel rails (every node fixed, axes 2r apart, so
  // the contact normals are 30 deg from the vertical), under gravity, and
  // slides along its axis at v0 = 0.1 m/s. Each rail carries N = W / (2 cos
  // 30), so the friction is at most mu W / cos 30 and B cannot stop in less
  // than v0^2 cos 30 / (2 mu g) = 44.1 um. As on the floor, mu r = 12 mm >
  // l_b / 2 tips the elements: B hops in the groove (measured: contacts
  // open and close, vertical speed ~1e-2 m/s after 0.1 s, travel 280 um =
  // 6.3 x the bound). Expectations: success, finite state, travel >= 0.95 x
  // the bound, the slide has stopped after 0.1 s (|v_x| < 0.02 v0), no
  // energy gain above 1 % of B's initial kinetic energy.
  Simulation sim(groove_scene(10.0));
  const double v0 = 0.1, g = 9.81, mu = 10.0;
  for (std::size_t i = 0; i < sim.nodes().size(); ++i)
    if (sim.nodes().fiber[i] == 2) sim.nodes().v[i] = Eigen::Vector3d(v0, 0, 0);
  auto com_x = [&](const Simulation& x) {
    double c = 0.0;
    for (std::size_t i = 0; i < x.nodes().size(); ++i)
      if (x.nodes().fiber[i] == 2) c += x.nodes().mass[i] * x.nodes().x[i].x();
    return c / mass_of(x, 2);
  };
  const double x0 = com_x(sim);
  const double e0 = mechanical_energy(sim);
  const double ke0 = sim.energies().kinetic();
  double gain = 0.0;
  const RunSummary r = sim.run([&](const Simulation& x) {
    gain = std::max(gain, (mechanical_energy(x) - e0) / ke0);
    return true;
  });
  EXPECT_EQ(r.status, RunStatus::success) << r.message;
  EXPECT_TRUE(state_finite(sim));
  const double travel = com_x(sim) - x0;
  const double bound = v0 * v0 * std::cos(3.14159265358979323846 / 6) / (2 * mu * g);
  const double speed = std::abs(momentum(sim, 2).x()) / mass_of(sim, 2);
  EXPECT_GE(travel, kStopDistanceFraction * bound);
  EXPECT_LT(speed, kGrooveStoppedSpeed * v0);
  EXPECT_LT(gain, kGrooveEnergyGain);
  RecordProperty("travel_um", fmt(travel * 1e6));
  std::printf(
      "mu_ff 10 in a groove: travel %.4g um (bound %.4g), final |v_x| %.3g m/s, energy gain %.3g x "
      "KE0\n",
      travel * 1e6, bound * 1e6, speed, gain);
}

}  // namespace
}  // namespace fiberdem::stab
