#pragma once
// Fiber-fiber contacts: the pair loop over the pair table (geometry, joint
// rule, laws; issue 4) and the joint carry-over of histories, writing one
// load record per side of each pair (contact::LeverLoad, Eqs. 11-14 before
// the split) for the assembly pass. Owns the law parameters, the records and
// their per-element layout, and the stage's counters.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/pair_table.hpp"
#include "engine/travel_bounds.hpp"

namespace fiberdem {

struct ContactStats {
  std::array<int, contact::contact_type_count> by_type{};
  int fiber_fiber = 0, fiber_wall = 0, fiber_fiber_static = 0;
  double max_overlap_ratio = 0.0;
};

// Where each element finds its records, in ascending pair order: its i-side
// records (pairs (e, j): a contiguous range of the list, `iside_offset`),
// then its j-side records (pairs (i, e): CSR `jside_offset` / `jside`).
struct PairIncidence {
  std::vector<std::uint32_t>
      iside_offset;  // per element: its pairs (e, j) are [offset[e], offset[e+1])
  std::vector<std::uint32_t> jside_offset;  // per element: CSR into jside
  std::vector<std::uint32_t> jside;         // pair indices k of pairs (i, e), ascending
};

class FiberPairContacts {
 public:
  FiberPairContacts() = default;
  FiberPairContacts(const Scene& scene);

  // Evaluate every candidate pair not skipped by its travel bound; writes
  // the slots of `table`, the records, and the fiber-fiber part of `stats`.
  void run(const StepInput& in, const ElementTable& el, PairTable& table,
           const TravelBounds& travel, ContactStats& stats);

  // Records 2k (element i's side) and 2k + 1 (element j's) of pair k. An
  // inactive pair's records are zero (adding +0.0 changes no sum except the
  // sign of a zero). Remade, all zero, after each new layout: every active
  // pair is evaluated (never skipped) before the next assembly.
  const std::vector<contact::LeverLoad>& side_loads() const { return side_loads_; }
  const PairIncidence& incidence() const { return inc_; }
  // Curved elements: the bending couple of each record (+ on the element's
  // n0, - on n1); empty for straight elements.
  const std::vector<Eigen::Vector3d>& couples() const { return couples_; }
  bool curved() const { return curved_; }


  const contact::PairParams& params(int ma, int mb) const {
    return ff_params_[static_cast<std::size_t>(ma * nmat_ + mb)];
  }
  // Normal law energies plus Mindlin springs of the active pairs.
  double elastic_energy(const ElementTable& el, const PairTable& table) const;
  // Largest contact stiffness dF/d delta of the element's own material pair
  // at the reference overlap (for the critical time step).
  double reference_stiffness(const ContactElement& e, double len) const;
  // Diagnostic naming the deepest pair when the overlap limit is exceeded.
  std::string check_health(const ElementTable& el, const PairTable& table,
                           const ContactStats& stats, std::int64_t step, double t) const;

  void set_pair_skipping(bool on) { skip_pairs_ = on; }
  std::int64_t joint_carry_overs() const { return carried_; }
  std::int64_t skipped_pairs() const { return skipped_; }
  std::int64_t evaluated_pairs() const { return evaluated_; }
  // Curved elements: this step's arcs, by element (empty otherwise).
  const std::vector<ElementArc>& arcs() const { return arcs_; }

 private:
  // The history of a contact that opened this step.
  struct Released {
    std::uint32_t pair;
    contact::ContactHistory history;
  };
  // Pair k: geometry, joint rule, laws, records; false if not in contact.
  // Opened contacts append their history to *released.
  bool evaluate_pair(const StepInput& in, const ElementTable& el, PairTable& table,
                     const TravelBounds& travel, std::size_t k, std::vector<Released>* released);
  // The steps of evaluate_pair: the geometry (also the pair's skip bound),
  // a pair out of contact, the laws (writes the slot), the two records.
  // Inlined into evaluate_pair (defined in fiber_contacts.cpp only; the hot
  // loop: the split cost ~3 % of the bench bed as calls).
  struct PairGeometry;
  [[gnu::always_inline]] inline void pair_geometry(const StepInput& in, const ElementTable& el, const PairSlot& slot,
                     PairBound& bound, const TravelBounds& travel, PairGeometry& pg) const;
  [[gnu::always_inline]] inline void open_pair(std::size_t k, PairSlot& slot,
                                               std::vector<Released>* released);
  [[gnu::always_inline]] inline contact::ContactResult pair_law(const StepInput& in, const ElementTable& el, PairSlot& slot,
                                  PairGeometry& pg) const;
  [[gnu::always_inline]] inline void write_pair_loads(std::size_t k, const contact::Segment& sa,
                                                      const contact::Segment& sb,
                        const PairGeometry& pg, const contact::ContactResult& res);
  void carry_over_joints(const StepInput& in, const ElementTable& el, PairTable& table,
                         const TravelBounds& travel, ContactStats& stats);
  contact::ContactHistory* released_of(std::uint32_t pair);
  ElementArc element_arc(const StepInput& in, const ElementTable& el, std::uint32_t e,
                         const contact::Segment& seg) const;
  // Curved elements, once a step before the pair loop (a pass over the
  // elements, parallel, each element its own entries): every element's arc
  // and its largest offset.
  void update_arcs(const StepInput& in, const ElementTable& el);
  void lay_out(const ElementTable& el, const PairTable& table, int threads);

  std::vector<contact::PairParams> ff_params_;  // per material pair (ma * nmat + mb)
  int nmat_ = 1;
  contact::GeometryOptions gopt_;
  double max_overlap_ratio_ = 0.5;
  bool carry_history_ = false;  // contact.history_across_joints with Mindlin friction
  std::vector<contact::LeverLoad> side_loads_;
  bool curved_ = false;
  bool compliant_ = false;  // curved: contact.local_compliance
  bool line_energy_ = false;  // contact.parallel_line_energy
  std::vector<Eigen::Vector3d> couples_;  // curved elements: per record
  // Curved elements, per element (update_arcs): this step's arc and its
  // largest offset (the pair skip test subtracts both elements' from the
  // chords' margin).
  std::vector<ElementArc> arcs_;
  std::vector<double> reach_;
  PairIncidence inc_;
  std::vector<std::uint32_t> jside_fill_;     // scratch of lay_out
  std::uint64_t layout_ = ~std::uint64_t{0};  // the table layout of side_loads_ / inc_
  // This step's contacts that became active without history, and the
  // histories of contacts that opened (kept for this step only, for a
  // contact that reappears across a joint), by thread (static schedule);
  // then merged and sorted.
  std::vector<std::vector<std::uint32_t>> fresh_thread_;
  std::vector<std::uint32_t> fresh_;
  std::vector<std::vector<Released>> released_thread_;
  std::vector<Released> released_;       // merged, ascending pair
  std::vector<Released> released_late_;  // opened again while carrying over
  std::int64_t carried_ = 0, skipped_ = 0, evaluated_ = 0;
  bool skip_pairs_ = true;
};

}  // namespace fiberdem
