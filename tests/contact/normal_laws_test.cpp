// Normal laws (Eqs. 16-23) against values computed by hand from the printed
// equations (Python, double precision), stiffness against finite differences,
// and the extremes (theta = 0, pi/2, tiny L_c, overlap beyond r).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "fiberdem/contact/normal_laws.hpp"

namespace fiberdem::contact {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double r = 1.2e-3;
constexpr double e_c = 6.35e6;
constexpr double delta = 1e-4;
constexpr double lc = 5e-3;
const double e_star = fiber_effective_modulus(e_c, 0.3);
const double e_wall = wall_effective_modulus(e_c, 0.3, 3.2e9, 0.3);
// The reference values are printed with 17 digits; relative agreement to
// 1e-13 allows for different operation order (pow vs sqrt, log).
constexpr double rel = 1e-13;
// Central differences with h = 1e-4 delta: truncation ~h^2 f''' / 6 ~ 1e-9
// relative, round-off ~eps/h ~ 1e-12: 1e-7 is safe.
constexpr double fd_rel = 1e-7;
// ... plus 1e-12 N/m where the stiffness is ~0 (tiny overlaps).
constexpr double kFdAbs = 1e-12;
// sqrt(5/6) of the hemisphere law, O(1): an ulp or two.
constexpr double kDampingFactorRoundOff = 1e-15;
// Just below the branch point 0.1 pi (by 1e-12 relative in theta) Eq. 21
// meets 2 F_min continuously: within 1e-9 of F_max.
constexpr double kBranchContinuity = 1e-9;
// "Never below Eq. 19": up to 1e-12 relative round-off between the laws.
constexpr double kFloorRoundOff = 1e-12;

void expect_rel(double got, double want) { EXPECT_NEAR(got, want, rel * std::abs(want)); }

TEST(NormalLaws, HandValuesEq16To23) {
  const NormalLawParams p;
  expect_rel(hemisphere_hemisphere(r, e_star, delta).force, 0.11395062173386945);  // Eq. 16
  expect_rel(hemisphere_cylinder(r, e_star, delta, p.alpha).force, 0.13688240658058587);  // 17
  expect_rel(parallel_cylinders(r, e_star, delta, lc, p.kappa, p.alpha).force,
             3.8965711660626403);  // Eq. 18
  expect_rel(crossed_cylinders(r, e_star, delta, p.kappa, p.alpha).force,
             0.41911506360827705);  // Eq. 19
  expect_rel(skewed_cylinders(r, e_star, delta, lc, 0.05, p.kappa, p.alpha).force,
             3.4098210720694833);  // Eq. 21, first branch
  expect_rel(skewed_cylinders(r, e_star, delta, lc, 0.3 * pi, p.kappa, p.alpha).force,
             0.6286725954124156);  // Eq. 21, second branch
  expect_rel(e_wall, 6964202.388906492);
  expect_rel(wall_parallel(r, e_wall, delta, 6e-3, p.kappa).force, 9.790591043681266);  // 22
  expect_rel(wall_end(r, e_wall, delta).force, 0.3216627299140959);  // Eq. 23
}

TEST(NormalLaws, DampingFactorMatchesLawExponent) {
  const NormalLawParams p;
  EXPECT_NEAR(hemisphere_hemisphere(r, e_star, delta).damping_c, std::sqrt(5.0 / 6.0),
              kDampingFactorRoundOff);
  EXPECT_EQ(parallel_cylinders(r, e_star, delta, lc, p.kappa, p.alpha).damping_c, 1.0);
  EXPECT_EQ(wall_parallel(r, e_wall, delta, 6e-3, p.kappa).damping_c, 1.0);
}

TEST(NormalLaws, StiffnessIsDerivativeOfForce) {
  const NormalLawParams p;
  for (ContactType type :
       {ContactType::hemisphere_hemisphere, ContactType::hemisphere_cylinder,
        ContactType::cylinder_parallel, ContactType::cylinder_skewed, ContactType::wall_parallel,
        ContactType::wall_end}) {
    const double es =
        (type == ContactType::wall_parallel || type == ContactType::wall_end) ? e_wall : e_star;
    for (double theta : {0.0, 0.05, 0.2, 1.2}) {
      for (double l : {5e-3, 1e-4}) {  // 1e-4: log term clamped / floor active
        for (double d : {1e-6, 1e-4, 1.5 * r}) {
          const double h = 1e-4 * d;
          const auto f = [&](double x) {
            return normal_force<double>(type, p, r, es, x, theta, l).force;
          };
          const double fd = (f(d + h) - f(d - h)) / (2 * h);
          const double k = normal_force<double>(type, p, r, es, d, theta, l).stiffness;
          EXPECT_NEAR(k, fd, fd_rel * std::abs(fd) + kFdAbs)
              << to_string(type) << " theta=" << theta << " L=" << l << " d=" << d;
        }
      }
    }
  }
}

TEST(NormalLaws, SkewedLawIsContinuousAndReachesFminAtRightAngle) {
  const NormalLawParams p;
  const double fmin = crossed_cylinders(r, e_star, delta, p.kappa, p.alpha).force;
  const double fmax = parallel_cylinders(r, e_star, delta, lc, p.kappa, p.alpha).force;
  expect_rel(skewed_cylinders(r, e_star, delta, lc, 0.0, p.kappa, p.alpha).force, fmax);
  expect_rel(skewed_cylinders(r, e_star, delta, lc, pi / 2, p.kappa, p.alpha).force, fmin);
  const double below = skewed_cylinders(r, e_star, delta, lc, 0.1 * pi * (1 - 1e-12), p.kappa,
                                        p.alpha).force;
  const double at = skewed_cylinders(r, e_star, delta, lc, 0.1 * pi, p.kappa, p.alpha).force;
  EXPECT_NEAR(below, 2 * fmin, kBranchContinuity * fmax);
  expect_rel(at, 2 * fmin);
}

TEST(NormalLaws, LineLawsStayFiniteAndRepulsiveAtExtremes) {
  const NormalLawParams p;
  for (double l : {0.0, 1e-12, 1e-6, 1e-4, 6e-3}) {
    for (double d : {1e-9, 1e-4, r, 2 * r}) {
      const double fmin = crossed_cylinders(r, e_star, d, p.kappa, p.alpha).force;
      for (double theta : {0.0, 0.1, 0.1 * pi, pi / 2}) {
        const auto f = skewed_cylinders(r, e_star, d, l, theta, p.kappa, p.alpha);
        EXPECT_TRUE(std::isfinite(f.force) && std::isfinite(f.stiffness));
        EXPECT_GE(f.force, fmin * (1 - kFloorRoundOff))
            << "L=" << l << " d=" << d;  // never below Eq. 19
        EXPECT_GT(f.stiffness, 0.0);
      }
      const auto par = parallel_cylinders(r, e_star, d, l, p.kappa, p.alpha);
      EXPECT_GE(par.force, fmin * (1 - kFloorRoundOff));
      const auto w = wall_parallel(r, e_wall, d, l, p.kappa);
      EXPECT_TRUE(std::isfinite(w.force));
      EXPECT_GE(w.force, wall_end(r, e_wall, d).force * (1 - kFloorRoundOff));
    }
  }
}

TEST(NormalLaws, SimplifiedModelUsesHertzForFiberPairsOnly) {
  NormalLawParams p;
  p.model = NormalModel::simplified;
  const double hh = hemisphere_hemisphere(r, e_star, delta).force;
  for (ContactType t : {ContactType::hemisphere_cylinder, ContactType::cylinder_parallel,
                        ContactType::cylinder_skewed}) {
    expect_rel(normal_force<double>(t, p, r, e_star, delta, 0.3, lc).force, hh);
  }
  expect_rel(normal_force<double>(ContactType::wall_end, p, r, e_wall, delta, 0.0, 0.0).force,
             0.3216627299140959);
}

}  // namespace
}  // namespace fiberdem::contact
