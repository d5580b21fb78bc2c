#pragma once
// The order in which a distributed sweep hands out its jobs: longest first
// by the `fiberdem check` estimate, a pour ranked by its own cost plus that
// of its longest case (the critical path), so that the pours that gate the
// most work start first and the long cases do not start last.
#include <optional>
#include <vector>

#include "commands.hpp"
#include "sweep/jobs.hpp"

namespace fiberdem::app::sweep {

// The estimated cost of a job (estimate_run of `fiberdem check`). A case
// that starts from its pour's bed is estimated on a freshly placed packing
// (the bed does not exist before the sweep runs).
std::optional<RunEstimate> job_cost(const Job& j);

// Job indices, most expensive critical path first (ties: file order).
// cost[i] is job i's estimate in seconds (0 when unknown or not to run).
std::vector<std::size_t> longest_first(const std::vector<Job>& jobs,
                                       const std::vector<double>& cost);

}  // namespace fiberdem::app::sweep
