#pragma once
// Observers: everything a run writes or reports while it steps (time series,
// contact force samples, VTK snapshots, checkpoints, progress). The run
// driver (run_scene) composes them; each is told of the run's start, of each
// step and of the end, and owns its file. An observer never changes the
// simulation: results are the same with or without it.
#include "fiberdem/simulation.hpp"

namespace fiberdem {

class Observer {
 public:
  virtual ~Observer() = default;
  // Before the first step of this process; `fresh`: a new run (not a resume).
  virtual void start(const Simulation& /*sim*/, bool /*fresh*/) {}
  // After each step (keep it cheap: decide from the step count first).
  virtual void after_step(const Simulation& sim) = 0;
  // After the last step, with the run's summary.
  virtual void finish(const Simulation& /*sim*/, const RunSummary& /*summary*/) {}
};

}  // namespace fiberdem
