// Mindlin spring under a changing overlap (issue 16, kernel.cpp step 5): the
// spring keeps its stiffness inside the band (no ratchet, a conservative
// linear spring), takes the new K_t beyond it without raising its energy, and
// over any sequence of normal and tangential moves never returns more energy
// than was put into it. References are hand formulas (K_t = 8 G* a,
// a = sqrt(2 r delta) / 2) and the work summed here.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "contact/kernel.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;
constexpr double r = 1.2e-3;
constexpr double m_eff = 2.5e-5;
constexpr double dt = 1e-5;
constexpr double rel = 1e-12;  // a few products: round-off ~1e-15
// A loop that returns exactly what it stored: zero up to 1e-15 of the force
// scale K_t(1e-5) x 1e-8 m (round-off of one increment and its reverse).
constexpr double kLoopReturnRel = 1e-15;
// Energy bookkeeping over 20,000 random steps: round-off of the running sums
// (1e-12 relative), plus 1e-30 J where the work is still ~0.
constexpr double kEnergyBookkeepingRel = 1e-12;
constexpr double kEnergyBookkeepingAbs = 1e-30;

PairParams params() {
  PairParams p;
  p.tangential = TangentialModel::mindlin;
  p.e_star = fiber_effective_modulus(6.35e6, 0.3);
  p.g_star = 1.0 / (2 * (2 - 0.3) / (6.35e6 / (2 * 1.3)));  // Eq. 26, equal materials
  p.mu = 1e3;                                               // never slides
  p.beta_c = 0.0;
  return p;
}

ContactGeometry at(double delta) {
  ContactGeometry g{};
  g.type = ContactType::hemisphere_hemisphere;
  g.delta = delta;
  g.normal = Vector3d::UnitZ();
  g.s = 1.0;
  return g;
}

double kt_hand(double delta) { return 8.0 * params().g_star * 0.5 * std::sqrt(2 * r * delta); }

// One step with tangential velocity v along x; returns F_t,x.
double step(const PairParams& p, double delta, double v, ContactHistory& h) {
  return evaluate_contact(at(delta), p, r, m_eff, Vector3d(v, 0, 0), dt, h).force_on_a.x();
}

TEST(MindlinBand, OverlapVibrationInsideTheBandLeavesTheForceUnchanged) {
  const PairParams p = params();
  const double d0 = 1e-5;
  ContactHistory h;
  const double f0 = step(p, d0, 1e-3, h);  // u = 1e-8 m
  EXPECT_NEAR(f0, -kt_hand(d0) * 1e-8, rel * std::abs(f0));
  // K_t ~ sqrt(delta): delta x 1.3 -> K x 1.14, x 0.7 -> K x 0.84, both inside 20 %.
  double f = f0;
  for (int k = 0; k < 1000; ++k) f = step(p, d0 * (k % 2 ? 1.3 : 0.7), 0.0, h);
  EXPECT_EQ(f, f0);  // no ratchet: a linear spring of fixed stiffness
  EXPECT_NEAR(h.stiffness, kt_hand(d0),
              rel * kt_hand(d0));  // still the stiffness it was loaded with
}

TEST(MindlinBand, LoopInsideTheBandReturnsExactlyWhatItStored) {
  const PairParams p = params();
  ContactHistory h;
  step(p, 1e-5, 1e-3, h);                      // push at delta 1
  const double f = step(p, 1.3e-5, -1e-3, h);  // pull back at a deeper overlap
  EXPECT_NEAR(f, 0.0, kLoopReturnRel * kt_hand(1e-5) * 1e-8);
}

TEST(MindlinBand, BeyondTheBandUnloadingScalesAndLoadingKeepsTheForce) {
  const PairParams p = params();
  ContactHistory h;
  const double d0 = 1e-5;
  const double f0 = step(p, d0, 1e-3, h);
  // Overlap / 4: K_t / 2, outside the band: force scaled by K(new) / K(old).
  const double f1 = step(p, d0 / 4, 0.0, h);
  EXPECT_NEAR(f1, f0 * kt_hand(d0 / 4) / kt_hand(d0), rel * std::abs(f0));
  EXPECT_NEAR(h.stiffness, kt_hand(d0 / 4), rel * kt_hand(d0));
  // Back to d0: K_t x 2, outside the band: the force is kept, K takes the new value.
  const double f2 = step(p, d0, 0.0, h);
  EXPECT_EQ(f2, f1);
  EXPECT_NEAR(h.stiffness, kt_hand(d0), rel * kt_hand(d0));
  // Energy F^2 / 2K fell at each re-reference.
  EXPECT_LT(f2 * f2 / kt_hand(d0), f0 * f0 / kt_hand(d0));
}

TEST(MindlinBand, RandomNormalAndTangentialMovesNeverReturnMoreThanStored) {
  // 20,000 steps of random overlap (1e-6 .. 1e-4 m, jumps and small moves)
  // and random tangential velocity: the spring energy F^2 / (2 K) never
  // exceeds the work put in, W = sum of -(F_before + F_after) / 2 v dt
  // (exact for the linear increment at fixed K), up to round-off.
  const PairParams p = params();
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ContactHistory h;
  double work = 0.0, delta = 1e-5, f_prev = 0.0, max_excess = 0.0;
  for (int k = 0; k < 20000; ++k) {
    if (unit(rng) < 0.3) delta = std::clamp(delta * (0.5 + unit(rng)), 1e-6, 1e-4);
    const double v = (unit(rng) - 0.5) * 2e-3;
    ContactHistory before = h;
    const double f = step(p, delta, v, h);
    // The stored force after re-referencing, before the increment: f + K v dt.
    const double s = f + h.stiffness * v * dt;
    work += -(s + f) / 2.0 * v * dt;
    // Re-referencing itself may only lower the energy.
    if (before.stiffness > 0.0) {
      EXPECT_LE(s * s / h.stiffness, f_prev * f_prev / before.stiffness * (1 + rel));
    }
    const double energy = f * f / (2.0 * h.stiffness);
    max_excess = std::max(max_excess, energy - work);
    f_prev = f;
  }
  EXPECT_LE(max_excess, kEnergyBookkeepingRel * work + kEnergyBookkeepingAbs);
  EXPECT_GT(work, 0.0);
}

}  // namespace
}  // namespace fiberdem::contact
