#pragma once
// DIR/sweep.csv: one row per case, its parameters, status and metrics.
#include <vector>

#include "sweep/jobs.hpp"
#include "sweep/spec.hpp"

namespace fiberdem::app::sweep {

void write_table(const Spec& s, const std::vector<Job>& jobs, const fs::path& dir);

}  // namespace fiberdem::app::sweep
