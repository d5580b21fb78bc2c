// Is the frictionless wall contact force a conservative field? The work of
// the node forces of one element against a plane around a closed loop of
// node heights must vanish (a conservative force is the gradient of a
// potential; a non-zero loop work is energy a vibrating fiber can gain every
// cycle). Independent reference: the loop work of any gradient field is 0.
//
// The element: two nodes at heights h0, h1 above the plane (penetrations
// p = r - h), no friction, no damping. The node forces come from
// plane_contact -> evaluate_contact -> distribute, exactly as in the engine.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "contact/contact.hpp"
#include "stability_scenes.hpp"

namespace fiberdem::stab {
namespace {

using Eigen::Vector3d;

constexpr double kLb = (kL - 2.0 * kR) / 10.0;  // paper element, 5.76 mm

// z-forces on node 0 and node 1 at penetrations (p0, p1), as the engine
// applies a flat wall: the elastic node loads of plane_line_contact plus the
// rest of the kernel's force (damping, friction: zero here) by distribute.
std::array<double, 2> node_forces(double p0, double p1) {
  const contact::Segment seg{Vector3d(0.0, 0.0, kR - p0), Vector3d(kLb, 0.0, kR - p1)};
  contact::PairParams p;
  p.e_star = contact::wall_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  p.g_star = contact::shear_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  p.mu = 0.0;
  p.beta_c = 0.0;
  const contact::WallLineParams lp{kR, p.e_star, p.normal.kappa, kLb, 0.02};
  const auto c =
      contact::plane_line_contact(seg, contact::Plane{Vector3d::Zero(), Vector3d::UnitZ()}, lp);
  if (!c) return {0.0, 0.0};
  contact::ContactHistory h;
  const auto res = contact::evaluate_contact(c->g, c->nf, p, kR, 1e-4, Vector3d::Zero(), 1e-6, h);
  const auto l =
      contact::distribute(seg, c->g.s, c->g.point, res.force_on_a - c->elastic.f0 - c->elastic.f1);
  return {l.f0.z() + c->elastic.f0.z(), l.f1.z() + c->elastic.f1.z()};
}

// Work done BY the contact on the nodes around the rectangle
// (a0, b0) -> (a1, b0) -> (a1, b1) -> (a0, b1) -> (a0, b0) in (p0, p1),
// midpoint rule with n steps per side. dh = -dp.
double loop_work(double a0, double a1, double b0, double b1, int n = 4000) {
  const std::array<std::array<double, 4>, 4> sides = {
      {{a0, b0, a1, b0}, {a1, b0, a1, b1}, {a1, b1, a0, b1}, {a0, b1, a0, b0}}};
  double w = 0.0;
  for (const auto& s : sides) {
    const double d0 = (s[2] - s[0]) / n, d1 = (s[3] - s[1]) / n;
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n;
      const auto f = node_forces(s[0] + t * (s[2] - s[0]), s[1] + t * (s[3] - s[1]));
      w += -(f[0] * d0 + f[1] * d1);
    }
  }
  return w;
}

// The scale of the work: force at the deepest corner times the loop's side.
double work_scale(double a1, double b1, double side) {
  const auto f = node_forces(a1, b1);
  return (std::abs(f[0]) + std::abs(f[1])) * side;
}

// Midpoint-rule error of a smooth field with 4000 steps per side: ~1e-7 of
// the scale; 1e-4 leaves room and still detects a non-conservative field.
constexpr double kLoopTolerance = 1e-4;

TEST(WallContactWork, LoopWithBothEndsInsideDoesNoWork) {
  // Both ends penetrate (wall_parallel over the whole element).
  const double a0 = 1e-6, a1 = 3e-6, b0 = 1e-6, b1 = 3e-6;
  const double w = loop_work(a0, a1, b0, b1);
  const double scale = work_scale(a1, b1, a1 - a0);
  RecordProperty("loop_work_over_scale", fmt(w / scale));
  EXPECT_LT(std::abs(w), kLoopTolerance * scale)
      << "loop work " << w << " J, scale " << scale << " J";
}

TEST(WallContactWork, LoopWithOneEndInsideDoesNoWork) {
  // One end in (p0 > 0 > p1): until the flat-wall contact became the
  // gradient of one energy (contact/wall_line.hpp) Eq. 22 over the
  // penetrating part L_c = L p0 / (p0 - p1) at the mean overlap p0 / 2 was
  // not a gradient (the log term makes F depend on L_c and delta
  // non-linearly): this loop did -5.6e-9 J = -4 % of the scale per cycle.
  const double a0 = 1e-6, a1 = 3e-6, b0 = -3e-6, b1 = -1e-6;
  const double w = loop_work(a0, a1, b0, b1);
  const double scale = work_scale(a1, b1, a1 - a0);
  RecordProperty("loop_work_over_scale", fmt(w / scale));
  EXPECT_LT(std::abs(w), kLoopTolerance * scale)
      << "loop work " << w << " J, scale " << scale << " J";
}

TEST(WallContactWork, LoopThroughFullPartialAndTiltBandDoesNoWork) {
  // The loop crosses p1 = 0 (full <-> partial line contact) and, with
  // |p0 - p1| / L up to 3.5e-4 ... 0.1 of a 5.76 mm element, the blend band
  // sin(0.02) .. sin(0.04) between Eq. 22 and Eq. 23 (wall_line.hpp).
  for (const auto& box : {std::array<double, 4>{1e-6, 3e-6, -2e-6, 2e-6},
                          std::array<double, 4>{60e-6, 300e-6, -10e-6, 40e-6}}) {
    const double w = loop_work(box[0], box[1], box[2], box[3]);
    const double scale = work_scale(box[1], box[3], box[1] - box[0]);
    EXPECT_LT(std::abs(w), kLoopTolerance * scale)
        << "box " << box[0] << " " << box[1] << " " << box[2] << " " << box[3] << ": loop work "
        << w << " J, scale " << scale << " J";
  }
}

}  // namespace
}  // namespace fiberdem::stab

namespace fiberdem::stab {
namespace {

// Incremental Mindlin spring (Eqs. 25-26): K_t = 8 G* a grows with the
// overlap, the stored force is updated by -K_t v_t dt. A sticking point
// contact taken around a closed loop of (overlap, tangential displacement)
// — push sideways at a deep overlap, lift to a shallow one, return
// sideways, press back — must not give the body more work than the change of
// the energy the spring stores (1/2 |F_t|^2 / K_t, the engine's bookkeeping):
// W_on_body + (U_end - U_start) <= 0 for a passive contact.
struct LoopResult {
  double work_on_body = 0.0, stored_end = 0.0, scale = 0.0;
};

LoopResult mindlin_loop(double d1, double d2, double u) {
  contact::PairParams p;
  p.e_star = contact::wall_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  p.g_star = contact::shear_effective_modulus(6.35e6, 0.3, kEw, 0.3);
  p.mu = 1e6;  // always sticking
  p.beta_c = 0.0;
  contact::ContactHistory h;
  const double dt = 1e-6;
  const int n = 20000;
  double delta = d1, x = 0.0;
  LoopResult r;
  // Legs: (d delta, d x) per leg.
  const double legs[4][2] = {{0.0, u}, {d2 - d1, 0.0}, {0.0, -u}, {d1 - d2, 0.0}};
  for (const auto& leg : legs) {
    for (int k = 0; k < n; ++k) {
      // Velocity of the body (a) relative to the wall: approach = -z.
      const Vector3d v(leg[1] / (n * dt), 0.0, -leg[0] / (n * dt));
      const double mid = delta + 0.5 * leg[0] / n;
      contact::ContactGeometry g{contact::ContactType::wall_end,
                                 mid,
                                 Vector3d::UnitZ(),
                                 Vector3d(x, 0.0, -0.5 * mid),
                                 0.0,
                                 0.0,
                                 0.0,
                                 0.0};
      const auto res = contact::evaluate_contact(g, p, kR, 1e-4, v, dt, h);
      r.work_on_body += res.force_on_a.dot(v) * dt;
      delta += leg[0] / n;
      x += leg[1] / n;
    }
  }
  const double kt = contact::mindlin_stiffness(p.g_star, kR, d1);
  r.stored_end = 0.5 * h.tangential_force.squaredNorm() / kt;
  r.scale = 0.5 * kt * u * u;  // energy stored by the first leg
  return r;
}

// The force is taken at the end of each of the 20,000 steps per leg (the
// engine's order), a first-order rule: 1e-4 of the scale per loop; 1e-3 is
// the tolerance.
constexpr double kMindlinLoopTolerance = 1e-3;
TEST(MindlinWork, LoopAtConstantOverlapDoesNoNetWork) {
  const LoopResult r = mindlin_loop(0.02 * kR, 0.02 * kR, 5e-6);
  EXPECT_LT(std::abs(r.work_on_body + r.stored_end), kMindlinLoopTolerance * r.scale)
      << "work " << r.work_on_body << " J, stored " << r.stored_end << " J";
}

// Exposes a model limitation (dem/src/contact/kernel.cpp, Mindlin branch of
// evaluate_contact): the increment -K_t(delta) v_t dt uses the stiffness of
// the current overlap but the stored force keeps the value it had at the
// old one, so loading sideways at a deep overlap and unloading at a shallow
// one returns more than was stored. Measured for 0.02 r -> 0.01 r with
// u = 5 um: W_on_body + U_end = +0.379 x the energy 1/2 K1 u^2 stored by
// the first leg, which is the closed form of the incremental rule,
// (1 - k) + (1 - k)^2 with k = K2 / K1 = 1 / sqrt(2) (work 1/2 (K1 - K2) u^2
// given back, residual force (K1 - K2) u stored). With a loaded,
// vibrating, sticking contact this is a steady energy source (probably
// part of the Mindlin blow-ups of docs/stability.md, finding 1). The usual
// remedy (Mindlin-Deresiewicz, e.g. Thornton's scaling) scales the stored
// force by K_t(new) / K_t(old) when the overlap decreases: the kernel does so
// since 2026-12-15 (contact.tangential_unload_scaling, default true), and
// this test and the pressed strut below pass (they were DISABLED_ before).
TEST(MindlinWork, LoopThroughAShallowerOverlapGivesNoEnergy) {
  const LoopResult r = mindlin_loop(0.02 * kR, 0.01 * kR, 5e-6);
  RecordProperty("gain_over_scale", fmt((r.work_on_body + r.stored_end) / r.scale));
  EXPECT_LE(r.work_on_body + r.stored_end, kMindlinLoopTolerance * r.scale)
      << "energy created: " << (r.work_on_body + r.stored_end) / r.scale << " x the stored";
}

// The same in a run, with no line contact at all: a 3-node strut (L = 20 mm)
// tilted 0.5 rad, its top node clamped, its bottom hemisphere pressed on the
// floor by a dead load on node 0 (wall_end, Eq. 23, a point contact), from
// random node velocities (0.01 m/s) and spins (1 rad/s), no damping,
// dt = 0.3 x dt_c, 0.2 s. Expectation: the mechanical energy (with the
// load's potential) never rises above its start by more than 0.5 x the
// initial kinetic energy (the bounded Verlet error). Measured max gain /
// KE0: frictionless 0.017 (0.03 N) and 0.16 (0.1 N); Coulomb mu = 0.6:
// 0 (it dissipates); Mindlin mu = 0.6: 6.2 (0.03 N) and 316 (0.1 N).
constexpr double kStrutGain = 0.5;  // x the initial kinetic energy
double strut_gain(contact::TangentialModel model, double mu, double load) {
  const double t = 0.5;
  const Vector3d d(std::cos(t), 0, std::sin(t));
  test::SceneBuilder b = stability_scene();
  b.fiber(fiber(Vector3d(0, 0, kR) - kR * d, d, 0.02, kR, 3))
      .fix({0, 2, true, true})
      .wall(plane("floor", 0.0, 1.0))
      .load({0, 0, {0, 0, -load}, {0, 0, 0}, 0.0});
  b.scene().contact.tangential = model;
  b.scene().contact.mu_fw = mu;
  Scene s = b.dt_fraction(0.3).build();
  s.duration = 0.2;
  Simulation sim(s);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t i = 0; i < 2; ++i) {
    sim.nodes().v[i] = 0.01 * Vector3d(g(rng), g(rng), g(rng));
    sim.nodes().w[i] = 1.0 * Vector3d(g(rng), g(rng), g(rng));
  }
  const double e0 = mechanical_energy(sim), ke0 = sim.energies().kinetic();
  double gain = 0.0;
  const RunSummary r = sim.run([&](const Simulation& x) {
    gain = std::max(gain, (mechanical_energy(x) - e0) / ke0);
    return true;
  });
  EXPECT_EQ(r.status, RunStatus::success) << r.message;
  return gain;
}

TEST(MindlinWork, PressedStrutWithoutOrWithCoulombFrictionGainsNoEnergy) {
  for (double load : {0.03, 0.1}) {
    EXPECT_LT(strut_gain(contact::TangentialModel::mindlin, 0.0, load), kStrutGain) << load;
    EXPECT_LT(strut_gain(contact::TangentialModel::coulomb, 0.6, load), kStrutGain) << load;
  }
}

TEST(MindlinWork, PressedStrutWithMindlinFrictionGainsNoEnergy) {
  for (double load : {0.03, 0.1})
    EXPECT_LT(strut_gain(contact::TangentialModel::mindlin, 0.6, load), kStrutGain) << load;
}

}  // namespace
}  // namespace fiberdem::stab
