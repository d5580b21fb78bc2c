#pragma once
// The contact engine: a small composer of the contact stages of a step, in
// order (docs/architecture.md):
//   travel bounds -> pair table (neighbor candidates) -> fiber-pair contacts
//   -> fiber-wall contacts -> assembly (pairs, then walls; the bonds follow
//   in Simulation) ; the walls' prescribed motion runs before the drift.
// Each stage owns its data and receives node state, dt and the thread count
// explicitly; results are bitwise identical for any thread count. Created by
// Simulation only when the scene has contacts or walls.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/container_observer.hpp"
#include "engine/fiber_contacts.hpp"
#include "engine/pair_table.hpp"
#include "engine/travel_bounds.hpp"
#include "engine/wall_contacts.hpp"
#include "engine/wall_set.hpp"
#include "fiberdem/simulation.hpp"

namespace fiberdem {

// What a checkpoint holds of the contact stages (io/checkpoint.cpp writes
// it field by field, in this order).
struct ContactState {
  std::vector<PairSlot> pairs;  // the active pairs, ascending (i, j)
  struct WallRecord {
    Eigen::Vector3d point;
    std::uint64_t segment = 0;
    double segment_time = 0.0, normal_force = 0.0, start_position = 0.0;
  };
  std::vector<WallRecord> walls;
  std::vector<contact::ContactHistory> wall_histories;  // FiberWallContacts slots
};

class ContactEngine {
 public:
  ContactEngine(const Scene& scene, const std::vector<FiberRange>& fibers);

  // Add contact forces and moments to nodes.f / nodes.m (positions at the end
  // of the drift, velocities at the half step).
  // `bonds`: the bond states (curved elements read their bending).
  void compute(NodeArrays& nodes, double dt, int threads, PhaseTimes& times,
               const std::vector<BondState>& bonds);
  // Prescribed wall motion before the drift.
  void advance_walls(double dt) { walls_.advance(dt); }
  void place_walls(const Simulation& sim) { walls_.place(sim.nodes(), sim.fibers()); }
  bool motion_finished() const { return walls_.motion_finished(); }
  // Expected end of the wall motion programs (s), +inf when unknown or none.
  double motion_end_time() const { return walls_.motion_end_time(); }

  double elastic_energy() const;
  double critical_time_step() const;
  // Empty string when healthy; otherwise a diagnostic naming the contact.
  std::string check_health(std::int64_t step, double t) const;
  // Observables for the time series (names with units) and their values now.
  std::vector<std::string> columns() const;
  void values(const Simulation& sim, std::vector<double>& out) const;

  ContactState export_state() const;
  // resume: also the walls' positions, motion and histories (a packing
  // restores only the fiber pairs).
  void restore_state(ContactState state, bool resume);
  // The Verlet list's last build (positions, build count), kept beside a
  // checkpoint (checkpoint_neighbor.bin) so a resume rebuilds it as the
  // uninterrupted run did: the time-series columns ff_candidate_pairs and
  // neighbor_rebuilds then continue unchanged. Results never depend on it.
  std::size_t neighbor_builds() const { return pairs_.rebuilds(); }
  std::span<const Eigen::Vector3d> neighbor_reference() const {
    return pairs_.reference_positions();
  }
  void restore_neighbor(std::vector<Eigen::Vector3d> reference, std::size_t builds) {
    pairs_.restore_list(std::move(reference), builds);
  }

  // For observers and tests (read-only; none resets anything).
  const std::vector<PairSlot>& pairs() const { return pairs_.slots(); }
  const ContactStats& stats() const { return stats_; }
  const std::vector<WallState>& walls() const { return walls_.walls(); }
  const std::vector<contact::ContactHistory>& wall_histories() const {
    return wall_contacts_.histories();
  }
  // The last evaluation's loads (records 2k, 2k + 1 of pair k) and wall
  // hits, and the element table (fiberdem/contact_records.hpp).
  const std::vector<contact::LeverLoad>& pair_loads() const { return pair_contacts_.side_loads(); }
  const std::vector<WallHit>& wall_hits() const { return wall_contacts_.hits(); }
  const ElementTable& elements() const { return el_; }
  std::size_t rebuilds() const { return pairs_.rebuilds(); }
  std::int64_t joint_carry_overs() const { return pair_contacts_.joint_carry_overs(); }
  std::int64_t skipped_pairs() const { return pair_contacts_.skipped_pairs(); }
  std::int64_t evaluated_pairs() const { return pair_contacts_.evaluated_pairs(); }
  const std::vector<ElementArc>& element_arcs() const { return pair_contacts_.arcs(); }
  std::int64_t skipped_wall_tests() const { return wall_contacts_.skipped_wall_tests(); }
  double total_fiber_volume() const { return el_.fiber_volume; }
  double wetted_height(const Simulation& sim) const {
    return fiberdem::wetted_height(walls_, sim.nodes(), sim.fibers());
  }
  double solid_fraction(const Simulation& sim) const {
    return fiberdem::solid_fraction(walls_, sim.nodes(), sim.fibers(), el_.fiber_volume);
  }

  void force_rebuild() { pairs_.force_rebuild(); }
  // Off: every pair and element-wall test is evaluated, the element travel
  // is summed every step and the list's rebuild test runs every step (the
  // reference the skips are tested against: the same bits).
  void set_pair_skipping(bool on) {
    pair_contacts_.set_pair_skipping(on);
    wall_contacts_.set_skipping(on);
    skipping_ = on;
  }
  // Steps whose element travel pass was deferred (nothing read it), and
  // steps that ran the candidate list's rebuild test.
  std::int64_t deferred_travel_steps() const { return travel_.deferred_steps(); }
  std::int64_t rebuild_tests() const { return pairs_.rebuild_tests(); }

 private:
  bool fiber_fiber_ = false;
  std::vector<Material> mats_;
  ElementTable el_;
  TravelBounds travel_;
  double wall_travel_ = 0.0;  // WallSet::update_travel() of this step
  bool walls_far_ = false;    // last step: every element out of every wall's reach
  bool skipping_ = true;      // set_pair_skipping
  PairTable pairs_;
  FiberPairContacts pair_contacts_;
  WallSet walls_;
  FiberWallContacts wall_contacts_;
  ContactStats stats_;
};

}  // namespace fiberdem
