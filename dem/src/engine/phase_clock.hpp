#pragma once
// The clock of the per-phase wall times (PhaseTimes, fiberdem/simulation.hpp):
// a few steady_clock reads per step, shared by Simulation and ContactEngine.
#include <chrono>

namespace fiberdem {

using PhaseClock = std::chrono::steady_clock;

inline double seconds_since(PhaseClock::time_point t0) {
  return std::chrono::duration<double>(PhaseClock::now() - t0).count();
}

}  // namespace fiberdem
