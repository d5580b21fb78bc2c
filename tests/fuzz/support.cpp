// The one engine function the scene reader needs (model/packing.cpp), so the
// fuzz targets need not link the engine: the volume of a sphero-cylinder of
// length L tip to tip and radius r, as in dem/src/engine/simulation.cpp.
#include <numbers>

namespace fiberdem {
double fiber_volume(double length, double radius) {
  const double pi = std::numbers::pi;
  return pi * radius * radius * (length - 2.0 * radius) + 4.0 / 3.0 * pi * radius * radius * radius;
}
}  // namespace fiberdem
