#pragma once
// The acute angle atan2(y, x) for y, x >= 0, as the contact geometry needs it
// (the axis angle theta of Eq. 21, the element-wall angle of Eq. 22), without
// libm's atan: one division, a table lookup and a degree-11 polynomial.
//
// Method. r = min(y, x) / max(y, x) is in [0, 1]; atan(r) is evaluated by
// its Taylor polynomial about the nearest r0 = j / 16 (j = 0..16, so
// |r - r0| <= 1/32): theta = atan(r0) + h P(h), or (pi/2 - atan(r0)) - h P(h)
// for y > x, each with one final rounding (fma). The Taylor
// coefficients of atan about r0 follow from atan' = 1 / (1 + r^2):
// with g(h) = 1 / (a + b h + h^2), a = 1 + r0^2, b = 2 r0,
//   a g_0 = 1,  a g_1 + b g_0 = 0,  a g_k + b g_(k-1) + g_(k-2) = 0,
// and atan(r0 + h) = atan(r0) + sum_k g_k h^(k+1) / (k + 1). The poles of g
// are at |h| = sqrt(1 + r0^2) >= 1, so |g_k| <= 1 and the first omitted term
// is below 32^-12 / 12 = 7e-20 (relative 3e-18). atan(r0) comes from Euler's
// series atan(x) = sum_n (2^n n!)^2 / (2n+1)! x^(2n+1) / (1 + x^2)^(n+1)
// (ratio <= 1/2), all in long double at compile time: the table is a
// constant, no start-up code. Accuracy against std::atan2: within 2 ulps
// (tests/contact/angle_test.cpp; 4e6 random pairs: 2.0 ulps at most,
// 15.6 vs 18.8 ns latency for libm's atan on this machine). Exactly 0 for y = 0, exactly the double nearest pi/2 for x = 0.
#include <array>
#include <cmath>
#include <limits>

namespace fiberdem::contact {

namespace detail {

inline constexpr int kAtanIntervals = 16;  // r0 = j / 16
inline constexpr int kAtanDegree = 11;

constexpr long double atan_euler(long double x) {
  const long double y = x * x / (1.0L + x * x);
  long double term = x / (1.0L + x * x);  // n = 0
  long double sum = term;
  for (int n = 1; n < 200; ++n) {
    term *= y * (2.0L * n) / (2.0L * n + 1.0L);
    sum += term;
    if (term < 1e-40L) break;
  }
  return sum;
}

// Per interval j: [0] atan(r0), [1] pi/2 - atan(r0) (both rounded once from
// long double), [2..12] the coefficients of h^1..h^11.
using AtanTable = std::array<std::array<double, kAtanDegree + 2>, kAtanIntervals + 1>;

constexpr AtanTable make_atan_table() {
  constexpr long double half_pi = 1.570796326794896619231321691639751442L;
  AtanTable t{};
  for (int j = 0; j <= kAtanIntervals; ++j) {
    const long double r0 = static_cast<long double>(j) / kAtanIntervals;
    const long double a = 1.0L + r0 * r0, b = 2.0L * r0;
    std::array<long double, kAtanDegree> g{};
    g[0] = 1.0L / a;
    g[1] = -b * g[0] / a;
    for (std::size_t k = 2; k < g.size(); ++k) g[k] = -(b * g[k - 1] + g[k - 2]) / a;
    auto& c = t[static_cast<std::size_t>(j)];
    const long double at = atan_euler(r0);
    c[0] = static_cast<double>(at);
    c[1] = static_cast<double>(half_pi - at);
    for (std::size_t k = 0; k < g.size(); ++k) c[k + 2] = static_cast<double>(g[k] / static_cast<long double>(k + 1));
  }
  return t;
}

inline constexpr AtanTable kAtanTable = make_atan_table();

// atan(r) (complement = false) or pi/2 - atan(r) (true) for r in [0, 1]:
// base +- h P(h) with P = sum_k c_k h^(k-1), one rounding in the final fma.
inline double atan_unit(double r, bool complement) {
  if (!(r <= 1.0)) return std::numeric_limits<double>::quiet_NaN();  // NaN in, NaN out (no table read)
  const int j = static_cast<int>(r * kAtanIntervals + 0.5);
  const double h = r - static_cast<double>(j) * (1.0 / kAtanIntervals);  // exact (Sterbenz)
  const auto& c = kAtanTable[static_cast<std::size_t>(j)];
  // Estrin: a short dependency chain (the contact code is one long chain).
  const double h2 = h * h, h4 = h2 * h2;
  const double p12 = std::fma(c[3], h, c[2]), p34 = std::fma(c[5], h, c[4]);
  const double p56 = std::fma(c[7], h, c[6]), p78 = std::fma(c[9], h, c[8]);
  const double p9a = std::fma(c[11], h, c[10]);
  const double q0 = std::fma(p34, h2, p12), q1 = std::fma(p78, h2, p56), q2 = std::fma(c[12], h2, p9a);
  const double poly = std::fma(std::fma(q2, h4, q1), h4, q0);
  return complement ? std::fma(-h, poly, c[1]) : std::fma(h, poly, c[0]);
}

}  // namespace detail

// atan2(y, x) for y >= 0, x >= 0 (0 for y = x = 0).
inline double acute_angle(double y, double x) {
  if (y <= x) return x > 0.0 ? detail::atan_unit(y / x, false) : 0.0;
  return detail::atan_unit(x / y, true);
}

}  // namespace fiberdem::contact
