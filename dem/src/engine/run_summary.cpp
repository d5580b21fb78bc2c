// RunSummary: the status and termination strings (one table each) and the brief report.
#include <array>
#include <cstdio>
#include <utility>

#include "fiberdem/simulation.hpp"

namespace fiberdem {

namespace {
constexpr std::array<std::pair<Termination, const char*>, 7> kTerminationNames{{
    {Termination::duration, "duration"},
    {Termination::kinetic_energy, "kinetic_energy"},
    {Termination::max_force, "max_force"},
    {Termination::motion_done, "motion_done"},
    {Termination::blow_up, "blow-up"},
    {Termination::hook, "hook"},
    {Termination::signal, "signal"},
}};
}  // namespace

std::string to_string(Termination t) {
  for (const auto& [value, name] : kTerminationNames)
    if (value == t) return name;
  return "unknown";
}

std::string to_string(RunStatus s) {
  switch (s) {
    case RunStatus::success: return "SUCCESS";
    case RunStatus::failure: return "FAILURE";
    case RunStatus::interrupted: return "INTERRUPTED";
  }
  return "UNKNOWN";
}

std::string RunSummary::brief_report() const {
  char tail[160];
  std::snprintf(tail, sizeof tail, "), %lld steps, t = %.6g s, wall %.3g s, %.1f ns/node-step",
                static_cast<long long>(steps), simulated_time, wall_time, ns_per_node_step);
  return to_string(status) + ": " + message + " (" + to_string(termination) + tail;
}

}  // namespace fiberdem
