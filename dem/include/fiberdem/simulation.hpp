#pragma once
// A running simulation: the state built from a Scene and the time loop.
// Step order (style.md): prescribed motion -> (neighbor candidates -> contact
// geometry -> laws) -> bonds -> external loads -> integration -> observers.
// A scene pays only for what it contains: no walls, no contact search unless
// the scene asks for them.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fiberdem/model/bond.hpp"
#include "fiberdem/model/fiber_state.hpp"
#include "fiberdem/model/lumping.hpp"  // lump_fiber, fiber_volume (part of this API)
#include "fiberdem/model/scene.hpp"

namespace fiberdem {

struct Energies {
  double kinetic_translational = 0.0;
  double kinetic_rotational = 0.0;
  double bond_elastic = 0.0;
  double contact_elastic = 0.0;
  double kinetic() const { return kinetic_translational + kinetic_rotational; }
};

enum class RunStatus { success, failure, interrupted };
// "SUCCESS", "FAILURE", "INTERRUPTED".
std::string to_string(RunStatus s);

// Why a run ended. In files (summary.json) as the strings of to_string.
enum class Termination {
  duration,        // reached the scene duration
  kinetic_energy,  // stop criterion stop.kinetic_energy_below
  max_force,       // stop criterion stop.max_force_below
  motion_done,     // every wall motion program has completed
  blow_up,         // a health check failed (status failure)
  hook,            // the step hook asked to stop (status interrupted)
  signal,          // the stop flag was set, e.g. by SIGINT (status interrupted)
};
// The one conversion table: "duration", "kinetic_energy", "max_force",
// "motion_done", "blow-up", "hook", "signal".
std::string to_string(Termination t);

struct RunSummary {
  RunStatus status = RunStatus::success;
  Termination termination = Termination::duration;
  std::string message;
  std::int64_t steps = 0;
  double simulated_time = 0.0;
  double wall_time = 0.0;
  double ns_per_node_step = 0.0;
  // One line: "SUCCESS: reached the scene duration (duration), 1000 steps,
  // t = 0.1 s, wall 2.5 s, 410.2 ns/node-step".
  std::string brief_report() const;
};

// Wall-clock seconds spent per phase of the step (always on: a few
// steady_clock reads per step, ~0.1 us, against milliseconds of work).
struct PhaseTimes {
  double neighbor = 0.0;        // candidate list rebuilds (inside contacts)
  double fiber_contacts = 0.0;  // fiber-fiber geometry + laws + gather (excl. neighbor)
  double wall_contacts = 0.0;   // element-wall contacts + gather
  double bonds = 0.0;           // Eqs. 1-10 + gather
  double integration = 0.0;     // velocity Verlet kicks/drift, externals, wall motion
  double total() const { return neighbor + fiber_contacts + wall_contacts + bonds + integration; }
};

class ContactEngine;  // dem/src/engine: contacts and walls, only when the scene has them
class HealthGuard;    // dem/src/engine/health_guard.hpp: scene-scaled blow-up guards

class Simulation {
 public:
  explicit Simulation(const Scene& scene);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // One velocity-Verlet step of dt.
  void step();

  // Callback after a step; return false to stop the run (status interrupted).
  using StepHook = std::function<bool(const Simulation&)>;
  // Run until the scene's duration or stop criterion; `hook` is called every
  // step (keep it cheap); `stop_flag` (e.g. set by a signal) ends the run.
  RunSummary run(const StepHook& hook = {}, const std::atomic<bool>* stop_flag = nullptr);

  const Scene& scene() const { return scene_; }
  const NodeArrays& nodes() const { return nodes_; }
  NodeArrays& nodes() { return nodes_; }
  const std::vector<FiberRange>& fibers() const { return fibers_; }
  const std::vector<BondState>& bond_states() const { return bonds_; }
  std::vector<BondState>& bond_states() { return bonds_; }
  const std::vector<BondParams>& bond_params() const { return bond_params_; }
  std::size_t bond_count() const { return bond_node0_.size(); }
  std::uint32_t bond_node0(std::size_t b) const { return bond_node0_[b]; }
  const BondParams& params_of_bond(std::size_t b) const { return bond_params_[bond_param_index_[b]]; }

  double time() const { return time_; }
  std::int64_t step_count() const { return steps_; }
  void set_time(double t, std::int64_t steps) { time_ = t; steps_ = steps; }
  double dt() const { return dt_; }
  void set_dt(double dt) { dt_ = dt; }

  Energies energies() const;
  // Empty when the state is healthy; otherwise a diagnostic (non-finite
  // values, a wildly stretched bond, an overlap beyond the scene's limit,
  // mechanical energy or a node speed beyond the scene's own scales:
  // docs/stability.md, "Blow-up guards").
  std::string health_diagnostic() const;
  double max_unbalanced_force() const;  // largest |F| on a free node in the last step
  void set_last_max_force(double f) { max_force_ = f; }
  // Recompute the forces of the current state (after replacing it, e.g. from
  // a packing). Not idempotent for incremental springs: never call mid-run.
  void recompute_forces() { compute_forces(); }
  // Baseline of the energy and speed guards at the current state (run()
  // calls it at its start; also after construction).
  void reset_health_baseline();
  // Node index of (fiber, node); node < 0 counts from the end (-1 = last).
  std::uint32_t node_index(int fiber, int node) const;

  // Critical time step estimate of the bonded fibers (2 / omega_max of the
  // linearized straight-fiber system, per fiber type), and of contacts when present.
  double critical_time_step() const;

  ContactEngine* contacts() { return contacts_.get(); }
  const ContactEngine* contacts() const { return contacts_.get(); }
  void set_threads(int n) { threads_ = n; }
  int threads() const { return threads_; }
  const PhaseTimes& phase_times() const { return times_; }
  PhaseTimes& phase_times() { return times_; }

 private:
  void compute_forces(bool zeroed = false);  // zeroed: f and m are already zero
  void apply_bonds();
  void apply_external();
  bool stop_criterion_met(Termination& which) const;
  std::string blow_up_diagnostic() const;  // state-based checks only
  void apply_initial_velocities();

  Scene scene_;
  NodeArrays nodes_;
  std::vector<FiberRange> fibers_;
  std::vector<std::uint32_t> bond_node0_;
  std::vector<std::uint32_t> bond_param_index_;
  std::vector<BondParams> bond_params_;
  std::vector<BondState> bonds_;
  std::vector<BondLoad> bond_loads_;
  std::vector<std::uint8_t> fixed_rot_;  // per node
  std::vector<std::uint8_t> fixed_trans_;
  std::unique_ptr<ContactEngine> contacts_;
  std::unique_ptr<HealthGuard> guard_;
  double dt_ = 0.0;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  int threads_ = 1;
  double max_force_ = 0.0;
  PhaseTimes times_;
};

}  // namespace fiberdem
