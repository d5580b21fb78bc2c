// The booked elastic energy of a wall line contact (contact::normal_energy
// of the mean overlap + contact::wall_profile_energy) against the work the
// contact's own node forces do when the element is pressed into a pitched
// position (issue 16, item 2: the pitch energy of a line contact was not
// booked). Reference: the work of the node forces along a path from first
// touch, by quadrature; Eq. 22 with its log term is not exactly a gradient
// field, so two different paths bound how well any potential can agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "contact/contact.hpp"
#include "contact/normal_energy.hpp"

namespace fiberdem::contact {
namespace {

using Eigen::Vector3d;

constexpr double kR = 1.2e-3;
constexpr double kLb = 4.4e-3;

PairParams params() {
  PairParams p;
  p.e_star = wall_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
  p.g_star = shear_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);
  p.mu = 0.0;
  return p;
}

// Penetrations (p0, p1) -> z forces on the nodes (frictionless, undamped).
std::array<double, 2> node_forces(double p0, double p1) {
  const Segment seg{Vector3d(0.0, 0.0, kR - p0), Vector3d(kLb, 0.0, kR - p1)};
  const auto g = plane_contact(seg, kR, Plane{Vector3d::Zero(), Vector3d::UnitZ()});
  if (!g) return {0.0, 0.0};
  ContactHistory h;
  const auto res = evaluate_contact(*g, params(), kR, 2.5e-5, Vector3d::Zero(), 1e-6, h);
  const auto l = distribute(seg, g->s, g->point, res.force_on_a);
  return {l.f0.z(), l.f1.z()};
}

double booked(double p0, double p1, bool with_profile) {
  const Segment seg{Vector3d(0.0, 0.0, kR - p0), Vector3d(kLb, 0.0, kR - p1)};
  const auto g = plane_contact(seg, kR, Plane{Vector3d::Zero(), Vector3d::UnitZ()});
  if (!g) return 0.0;
  const PairParams p = params();
  const auto nf =
      normal_force<double>(g->type, p.normal, kR, p.e_star, g->delta, g->theta, g->contact_length);
  return normal_energy<double>(g->type, p.normal, kR, p.e_star, g->delta, g->theta,
                               g->contact_length) +
         (with_profile ? wall_profile_energy(*g, nf.force) : 0.0);
}

// Work done ON the contact (against its forces) along straight legs through
// the given corners, midpoint rule; dp = -dh, force z > 0 pushes out.
double path_work(const std::vector<std::array<double, 2>>& corners, int n = 5000) {
  double w = 0.0;
  for (std::size_t c = 0; c + 1 < corners.size(); ++c) {
    const auto& a = corners[c];
    const auto& b = corners[c + 1];
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) / n;
      const auto f = node_forces(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]));
      w += f[0] * (b[0] - a[0]) / n + f[1] * (b[1] - a[1]) / n;
    }
  }
  return w;
}

struct Works {
  double a, b;  // two paths from first touch of the deeper end
};
// Path A: the element pressed straight down from where its deeper end
// touches; path B: the same start, the deeper end pressed to its depth
// first (the other end half way), then the other end.
Works works(double p0, double p1) {
  const double m = std::max(p0, p1);
  const std::array<double, 2> mid =
      p1 >= p0 ? std::array<double, 2>{p0 - 0.5 * m, p1} : std::array<double, 2>{p0, p1 - 0.5 * m};
  return {path_work({{p0 - m, p1 - m}, {p0, p1}}), path_work({{p0 - m, p1 - m}, mid, {p0, p1}})};
}

// Midpoint rule, 5000 steps per leg, on a field with at most a kink where
// the type changes: error well below 1e-5 of the energy.
constexpr double kQuadrature = 1e-5;
// Partial contacts: the profile term must bring the booking at least 4x
// closer to the path work than the old booking (measured 0.16 and 0.17 from the
// figures above).
constexpr double kMinImprovement = 0.25;
// Continuity where the partial contact becomes full (eps = 1e-15 m against
// p1 = 3e-8 m): 1e-6 relative (docs/verification.md).
constexpr double kContinuityTol = 1e-6;

TEST(WallProfileEnergy, PitchedLineContactEnergyIsTheWorkToPressItThere) {
  // Both ends in, level to 3:1. Eq. 22's log term makes the force field not
  // exactly conservative; the spread of the two path works bounds how close
  // any stored energy can be. Measured (J): (1, 2) x 1e-8: booked 3.657e-12,
  // paths 3.670e-12 / 3.706e-12, without the profile term 3.522e-12;
  // (1, 3): 6.931e-12, paths 7.002e-12 / 7.158e-12, without 6.381e-12.
  for (const auto& pp : std::vector<std::array<double, 2>>{
           {1e-8, 1e-8}, {1e-8, 2e-8}, {0.5e-8, 1.5e-8}, {1e-8, 3e-8}, {3e-8, 1e-8}}) {
    const Works w = works(pp[0], pp[1]);
    const double u = booked(pp[0], pp[1], true);
    EXPECT_LE(std::abs(u - w.a), std::abs(w.a - w.b) + kQuadrature * u)
        << "p " << pp[0] << " " << pp[1] << ": booked " << u << ", paths " << w.a << " " << w.b;
    if (pp[0] != pp[1]) {  // and the pitch energy was missing before
      const double u_old = booked(pp[0], pp[1], false);
      EXPECT_GT(std::abs(u_old - w.a), std::abs(w.a - w.b)) << "p " << pp[0] << " " << pp[1];
    }
  }
}

TEST(WallProfileEnergy, PartialLineContactEnergyIsCloserToItsWork) {
  // One end out: Eq. 22 over L_c = L p_in / (p_in - p_out) varies L_c along
  // the path, so the partial contact is not conservative (docs/stability.md,
  // finding 1) and its path works differ by ~3 %. Expectation: the profile
  // term brings the booked energy at least 4 x closer to the work of the
  // straight press than the mean-overlap integral alone. Measured (J):
  // (-1, 3) x 1e-8: 3.690e-12 vs path 3.876e-12, without 2.745e-12;
  // (-2, 2): 1.125e-12 vs 1.183e-12, without 0.836e-12.
  for (const auto& pp : std::vector<std::array<double, 2>>{{-1e-8, 3e-8}, {-2e-8, 2e-8}}) {
    const Works w = works(pp[0], pp[1]);
    const double err = std::abs(booked(pp[0], pp[1], true) - w.a);
    const double err_old = std::abs(booked(pp[0], pp[1], false) - w.a);
    EXPECT_LT(err, kMinImprovement * err_old) << "p " << pp[0] << " " << pp[1];
  }
}

TEST(WallProfileEnergy, ProfileTermIsContinuousWhereThePartialContactBecomesFull) {
  // At the moment the other end touches, the full contact's centroid is at
  // s = 2/3 (or 1/3) and the partial one's at 1/3 of its part: the same
  // (s_part - 1/2)^2 = 1/36, so the booked energy does not jump there.
  const double p1 = 3e-8, eps = 1e-15;
  const double in = booked(eps, p1, true), out = booked(-eps, p1, true);
  EXPECT_NEAR(in, out, kContinuityTol * in);
}

TEST(WallProfileEnergy, PointContactsHaveNoProfileTerm) {
  const Segment a{Vector3d(0.0, 0.0, kR - 1e-7), Vector3d(kLb, 0.0, kR + 0.1 * kLb)};
  const auto g = plane_contact(a, kR, Plane{Vector3d::Zero(), Vector3d::UnitZ()});
  ASSERT_TRUE(g.has_value());
  ASSERT_EQ(g->type, ContactType::wall_end);
  EXPECT_EQ(wall_profile_energy(*g, 1.0), 0.0);
}

}  // namespace
}  // namespace fiberdem::contact
