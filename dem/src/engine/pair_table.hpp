#pragma once
// The fiber-pair table: the Verlet candidate list over elements and, per
// candidate pair, its slot (contact history carried by pair identity through
// list rebuilds, and the state of the last evaluation) and its skip bound.
// It owns the slots; the fiber-contact stage writes into them each step.
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "engine/elements.hpp"

namespace fiberdem {

struct PairSlot {
  std::uint32_t i = 0, j = 0;  // element ids, i < j (stable identity)
  contact::ContactHistory history;
  double delta = 0.0, fn = 0.0, ft = 0.0;
  // Geometry the law was evaluated with (theta, L_c): for the elastic energy.
  double theta = 0.0, contact_length = 0.0;
  // A nearly parallel pair's energy U (contact/fiber_line.hpp); < 0: the
  // contact is one law at (delta, theta, L_c).
  double line_energy = -1.0;
  // Curved elements: the energy 0.5 C f^2 of the elements' local compliance
  // C in series with the law (FiberPairContacts); 0 otherwise.
  double series_energy = 0.0;
  // The contact point and normal the law was evaluated with, for
  // contact_records (the outputs; no stage reads them back): for curved
  // elements the point on the arcs, for a line contact its own geometry,
  // neither of which one chain_contact of the chords gives.
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
  contact::ContactType type = contact::ContactType::hemisphere_hemisphere;
  bool active = false, sticking = false;
  bool fresh = false;  // became active this step without history (valid for listed fresh pairs)
  // The loads of an active contact are not kept here: they go straight into
  // the fiber-contact stage's side loads.
};

// The part of a slot the skip test reads, kept apart so that skipped pairs
// cost 24 bytes of streaming, not a whole slot: the axes were `margin`
// farther apart than touching when the travel of the two elements summed to
// `stamp` (TravelBounds). Same order as the slots; a pair without one
// (margin < 0) is evaluated.
struct PairBound {
  std::uint32_t i, j;
  double margin = -1.0, stamp = 0.0;
};

class PairTable {
 public:
  PairTable() = default;
  PairTable(const ElementTable& el, double skin);

  // Rebuild the candidate list when the positions require it (or a rebuild
  // was forced), carrying histories over by pair identity. `scene_travel`
  // is TravelBounds::scene_travel(): while it has grown by less than half
  // the skin since the last build, no node can have moved far enough to need
  // one, and the list's own per-node test (the same decision) is not run.
  void update(const StepInput& in, const ElementTable& el, double scene_travel);
  void force_rebuild() { force_rebuild_ = true; }
  // Replace the slots (a restored checkpoint: sorted by (i, j)); merged by
  // identity into the list at the next update, which rebuilds it.
  void restore(std::vector<PairSlot> slots);
  // After restore(): build the list at the saved positions of the last build
  // before the checkpoint (and take its build count), instead of at the
  // current positions; the list, and every later rebuild, are then those of
  // the uninterrupted run (the run's results do not depend on it either way).
  void restore_list(std::vector<Eigen::Vector3d> reference, std::size_t builds);
  std::span<const Eigen::Vector3d> reference_positions() const {
    return list_.reference_positions();
  }

  const std::vector<PairSlot>& slots() const { return pairs_; }
  std::vector<PairSlot>& slots() { return pairs_; }
  std::vector<PairBound>& bounds() { return bounds_; }
  // Changes whenever the slots are laid out anew (rebuild, restore): the
  // fiber-contact stage lays out its node loads again.
  std::uint64_t layout() const { return layout_; }
  std::size_t rebuilds() const { return list_.builds(); }
  // Updates that ran the list's per-node rebuild test.
  std::int64_t rebuild_tests() const { return rebuild_tests_; }
  // Slot index of pair (i, j) in either order, -1 if not a candidate.
  std::int64_t find(std::uint32_t i, std::uint32_t j) const;

 private:
  neighbor::VerletList list_;
  neighbor::Options nopt_;
  bool force_rebuild_ = false;
  std::vector<Eigen::Vector3d> restored_reference_;  // restore_list, until the next update
  std::size_t restored_builds_ = 0;
  // scene_travel at the last build at the current positions; NaN when the
  // list was built elsewhere (restore_list) or never: the test is then run.
  double travel_at_build_ = std::numeric_limits<double>::quiet_NaN();
  std::int64_t rebuild_tests_ = 0;
  void rebuild(std::span<const Eigen::Vector3d> x, const ElementTable& el, int threads);
  std::vector<PairSlot> pairs_;
  std::vector<PairBound> bounds_;
  // The lists before the last rebuild: the next rebuild's output buffers.
  std::vector<PairSlot> next_pairs_;
  std::vector<PairBound> next_bounds_;
  std::uint64_t layout_ = 0;
};

}  // namespace fiberdem
