#pragma once
// The trapezoid rule on [0, 1] with N equally spaced stations: the
// quadrature of the line contacts' energies along an element
// (wall_line.cpp, fiber_line.cpp).
namespace fiberdem::contact {

template <int N>
struct Trapezoid {
  static_assert(N >= 2, "the trapezoid rule needs two stations");
  static constexpr double interval = 1.0 / (N - 1);
  static double station(int i) { return i * interval; }
  static double weight(int i) { return (i == 0 || i == N - 1) ? 0.5 * interval : interval; }
};

}  // namespace fiberdem::contact
