// The distributed sweep's job order (sweep/schedule.hpp).
#include "sweep/schedule.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "fiberdem/io/scene_io.hpp"

namespace fiberdem::app::sweep {

std::optional<RunEstimate> job_cost(const Job& j) {
  std::vector<std::string> specs = j.specs();
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      return estimate_run(load_scene(j.scene, specs));
    } catch (const std::exception&) {
      std::erase_if(specs, [](const std::string& sp) { return sp.rfind("packing.from=", 0) == 0; });
    }
  }
  return std::nullopt;
}

std::vector<std::size_t> longest_first(const std::vector<Job>& jobs,
                                       const std::vector<double>& cost) {
  std::vector<double> path = cost;  // critical path from the job on
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const int p = jobs[i].pour_index;
    if (p < 0) continue;
    const auto pi = static_cast<std::size_t>(p);
    path[pi] = std::max(path[pi], cost[pi] + cost[i]);
  }
  std::vector<std::size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return path[a] > path[b]; });
  return order;
}

}  // namespace fiberdem::app::sweep
