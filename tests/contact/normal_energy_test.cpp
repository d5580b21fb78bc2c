// Stored energy of the normal laws (normal_energy.hpp, Eqs. 16-23) against
// an independent numerical quadrature of each force law written here
// (adaptive Simpson with Richardson extrapolation on geometrically graded
// panels), and -dE/d(delta) = F by central differences. Covers every type,
// Eq. 21 on both branches and at the branch point, the log term clamped at
// D = 1, and the max with the point law on both sides of the crossover.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "contact/normal_energy.hpp"

namespace fiberdem::contact {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double r = 1.2e-3;
const double e_star = fiber_effective_modulus(6.35e6, 0.3);
const double e_wall = wall_effective_modulus(6.35e6, 0.3, 3.2e9, 0.3);

// Adaptive Simpson: on [a, b] with Simpson value `whole`, split until the
// two halves agree with the whole to 15 tol (the classical criterion; the
// Richardson term (left + right - whole) / 15 is added).
double simpson(const std::function<double(double)>& f, double a, double fa, double m, double fm,
               double b, double fb, double whole, double tol, int depth) {
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double diff = left + right - whole;
  if (depth <= 0 || std::abs(diff) <= 15.0 * tol) return left + right + diff / 15.0;
  return simpson(f, a, fa, lm, flm, m, fm, left, 0.5 * tol, depth - 1) +
         simpson(f, m, fm, rm, frm, b, fb, right, 0.5 * tol, depth - 1);
}

// integral_0^x f on the panels [x 2^-(k+1), x 2^-k], k = 0..79 (the line
// laws go like delta / ln(1/delta) at 0, the panels resolve that), each
// adaptive to an absolute tolerance of rel_tol times a scale of the integral.
double quadrature(const std::function<double(double)>& f, double x, double rel_tol) {
  const double scale = 0.5 * f(x) * x;  // of the order of the integral
  double sum = 0.0;
  double hi = x;
  for (int k = 0; k < 80; ++k) {
    const double lo = 0.5 * hi;
    const double m = 0.5 * (lo + hi);
    const double flo = f(lo), fm = f(m), fhi = f(hi);
    const double whole = (hi - lo) / 6.0 * (flo + 4.0 * fm + fhi);
    sum += simpson(f, lo, flo, m, fm, hi, fhi, whole, rel_tol * scale * (hi - lo) / x, 60);
    hi = lo;
  }
  return sum;  // the rest below x 2^-80 is < 1e-40 of the integral
}

struct Case {
  ContactType type;
  double theta, contact_length;
  NormalModel model = NormalModel::geometry_dependent;
};

std::string name(const Case& c, double delta) {
  return std::string(to_string(c.type)) + " theta=" + std::to_string(c.theta) +
         " L=" + std::to_string(c.contact_length) + " delta=" + std::to_string(delta);
}

bool wall(ContactType t) { return t == ContactType::wall_parallel || t == ContactType::wall_end; }

double force(const Case& c, double delta) {
  NormalLawParams p;
  p.model = c.model;
  return normal_force<double>(c.type, p, r, wall(c.type) ? e_wall : e_star, delta, c.theta,
                              c.contact_length)
      .force;
}

double energy(const Case& c, double delta) {
  NormalLawParams p;
  p.model = c.model;
  return normal_energy<double>(c.type, p, r, wall(c.type) ? e_wall : e_star, delta, c.theta,
                               c.contact_length);
}

// The log denominator of Eqs. 18/20 (b = sqrt(2 r delta)) and 22 (b = 2 sqrt(r delta)),
// retyped from the paper to tell the clamped cases.
double log_denominator(ContactType t, double delta, double lc) {
  const double b =
      t == ContactType::wall_parallel ? 2.0 * std::sqrt(r * delta) : std::sqrt(2.0 * r * delta);
  return 1.8864 + std::log(lc / (2.0 * b));
}

const Case kCases[] = {
    {ContactType::hemisphere_hemisphere, 0.0, 0.0},                        // Eq. 16
    {ContactType::hemisphere_cylinder, 0.0, 0.0},                          // Eq. 17
    {ContactType::cylinder_parallel, 0.0, 5e-3},                           // Eq. 18
    {ContactType::cylinder_parallel, 0.0, 1e-3},                           // 18, clamped / floor
    {ContactType::cylinder_parallel, 0.0, 2e-4},                           // 18, floor early
    {ContactType::cylinder_skewed, 0.5 * pi, 5e-3},                        // Eq. 19 (F_min)
    {ContactType::cylinder_skewed, 0.05, 5e-3},                            // Eq. 21, s < 1
    {ContactType::cylinder_skewed, 0.25, 1e-3},                            // 21, clamped F_max
    {ContactType::cylinder_skewed, 0.1 * pi, 5e-3},                        // 21, branch point
    {ContactType::cylinder_skewed, 0.3 * pi, 5e-3},                        // 21, second branch
    {ContactType::cylinder_skewed, 0.0, 5e-3},                             // Eq. 20 (theta = 0)
    {ContactType::wall_parallel, 0.0, 6e-3},                               // Eq. 22
    {ContactType::wall_parallel, 0.0, 1e-3},                               // 22, clamped / floor
    {ContactType::wall_parallel, 0.0, 0.0},                                // 22, L_c = 0: Eq. 23
    {ContactType::wall_end, 0.0, 0.0},                                     // Eq. 23
    {ContactType::cylinder_parallel, 0.0, 5e-3, NormalModel::simplified},  // Fig. 7: Eq. 16
};
const double kOverlaps[] = {1e-8, 1e-6, 1e-5, 1e-4, 4e-4, 1e-3, 1.5 * r};

// The closed forms are exact; 1e-10 relative as asked by the issue. The
// quadrature is run to 1e-13 of 1/2 F delta, far below.
constexpr double energy_rel = 1e-10;
constexpr double quadrature_rel = 1e-13;
// Power laws (F ~ delta^1.5): the stored energy is 2/5 F delta exactly, so
// round-off only: 1e-14 relative (docs/verification.md, "Stored energy of
// every law").
constexpr double kTwoFifthsRel = 1e-14;

TEST(NormalEnergy, EqualsQuadratureOfTheForceLawForEveryLaw) {
  double worst = 0.0;
  for (const Case& c : kCases) {
    for (double delta : kOverlaps) {
      const double want = quadrature([&](double x) { return force(c, x); }, delta, quadrature_rel);
      EXPECT_NEAR(energy(c, delta), want, energy_rel * want) << name(c, delta);
      worst = std::max(worst, std::abs(energy(c, delta) - want) / want);
    }
  }
  RecordProperty("max_relative_deviation", std::to_string(worst));
  std::printf("max relative deviation from quadrature: %.3g\n", worst);
}

TEST(NormalEnergy, SweepCoversClampedLogTermAndBothSidesOfThePointLawFloor) {
  // The cases above must reach the guarded regions of normal_laws.hpp, else
  // the quadrature comparison would not test them: D < 1 somewhere, and the
  // point law above the line law somewhere (while the line law wins elsewhere).
  int clamped = 0, floor = 0, line = 0;
  for (const Case& c : kCases) {
    if (c.type != ContactType::cylinder_parallel && c.type != ContactType::wall_parallel) continue;
    if (c.contact_length <= 0.0 || c.model == NormalModel::simplified) continue;
    for (double delta : kOverlaps) {
      const double d = log_denominator(c.type, delta, c.contact_length);
      if (d < 1.0) ++clamped;
      const double pre =
          c.type == ContactType::wall_parallel ? 2.5 * pi * e_wall : 2.5 * pi / 2 * e_star;
      const double f_line = pre * c.contact_length * delta / std::max(d, 1.0);
      (f_line < force(c, delta) * (1 - 1e-12)) ? ++floor : ++line;
    }
  }
  EXPECT_GT(clamped, 0);
  EXPECT_GT(floor, 0);
  EXPECT_GT(line, 0);
}

TEST(NormalEnergy, PowerLawsStoreTwoFifthsOfForceTimesOverlap) {
  // Eq. 19 (crossed, theta = pi/2) stored 1/2 F delta before issue 16: 25 % high.
  for (const Case& c : {kCases[0], kCases[1], kCases[5], kCases[9], kCases[14]}) {
    for (double delta : kOverlaps)
      EXPECT_NEAR(energy(c, delta), 0.4 * force(c, delta) * delta,
                  kTwoFifthsRel * force(c, delta) * delta)
          << name(c, delta);
  }
}

TEST(NormalEnergy, DerivativeIsTheForce) {
  // F = dE/d(delta) = -dE/d(separation).
  // Central differences, h = 1e-5 delta: truncation h^2 E''' / 6 ~ 2e-11
  // relative (E''' ~ F / delta^2 up to the log factor), round-off
  // eps E / (h F) ~ 1e-11: 1e-7 leaves room for the kinks of the max / clamp,
  // which the chosen overlaps avoid by more than h.
  constexpr double fd_rel = 1e-7;
  for (const Case& c : kCases) {
    for (double delta : kOverlaps) {
      const double h = 1e-5 * delta;
      const double fd = (energy(c, delta + h) - energy(c, delta - h)) / (2.0 * h);
      EXPECT_NEAR(fd, force(c, delta), fd_rel * force(c, delta)) << name(c, delta);
    }
  }
}

TEST(NormalEnergy, ZeroWithoutOverlap) {
  for (const Case& c : kCases) {
    EXPECT_EQ(energy(c, 0.0), 0.0);
    EXPECT_EQ(energy(c, -1e-6), 0.0);
  }
}

}  // namespace
}  // namespace fiberdem::contact
