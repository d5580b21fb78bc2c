#pragma once
// The many-fiber contact engine (issue 4): Verlet candidate list over
// elements, fiber-fiber contacts with persistent history keyed by the pair
// of element ids, flat and cylindrical walls with prescribed motion, and the
// wall observables. Per-contact loads are computed in parallel into per-pair
// slots and gathered into the nodes in a fixed order: results are bitwise
// identical for any thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/contact_system.hpp"
#include "engine/wall_motion.hpp"
#include "fiberdem/contact/contact.hpp"
#include "fiberdem/neighbor/verlet_list.hpp"

namespace fiberdem {

struct ContactStats {
  std::array<int, contact::contact_type_count> by_type{};
  int fiber_fiber = 0, fiber_wall = 0, fiber_fiber_static = 0;
  double max_overlap_ratio = 0.0;
};

class ContactEngine final : public ContactSystem {
 public:
  ContactEngine(const Scene& scene, const Simulation& sim);
  void compute(Simulation& sim) override;
  void advance_walls(double t, double dt) override;
  double elastic_energy() const override;
  double critical_time_step(const Simulation& sim) const override;
  std::string check_health(const Simulation& sim) const override;
  std::vector<std::string> columns() const override;
  void values(const Simulation& sim, std::vector<double>& out) const override;

  // For observers, checkpoints and tests.
  struct PairSlot {
    std::uint32_t i = 0, j = 0;  // element ids, i < j (stable identity)
    contact::ContactHistory history;
    double delta = 0.0, fn = 0.0, ft = 0.0;
    // Geometry the law was evaluated with (theta, L_c): for elastic_energy().
    double theta = 0.0, contact_length = 0.0;
    contact::ContactType type = contact::ContactType::hemisphere_hemisphere;
    bool active = false, sticking = false;
    bool fresh = false;  // became active this step without history (valid for listed fresh pairs)
    // The loads of an active contact are not kept here: they go straight
    // into side_loads_ (see below).
  };
  const std::vector<PairSlot>& pairs() const { return pairs_; }
  std::vector<PairSlot>& pairs() {
    incidence_valid_ = false;  // the caller may change the slots: lay out the node loads again
    bounds_.clear();           // and measure every pair once more
    return pairs_;
  }
  const ContactStats& stats() const { return stats_; }
  void force_rebuild() { force_rebuild_ = true; }
  std::size_t rebuilds() const { return list_.builds(); }
  // Contacts that took over a neighbour's history across a joint (so far).
  std::int64_t joint_carry_overs() const { return carried_; }
  // Candidate-pair evaluations skipped by the travel bound / done (so far).
  std::int64_t skipped_pairs() const { return skipped_; }
  std::int64_t evaluated_pairs() const { return evaluated_; }
  // Element wall tests skipped by the travel bound (so far).
  std::int64_t skipped_wall_tests() const { return skipped_walls_; }
  void set_pair_skipping(bool on) { skip_pairs_ = on; }
  struct WallState {
    Wall spec;
    WallMotion motion;
    contact::PairParams params;
    Eigen::Vector3d force = Eigen::Vector3d::Zero();  // total force on the wall
    double normal_force = 0.0;  // compressive force along -normal (planes) / radial sum (cylinder)
    double shear_axial = 0.0;   // cylinder: force on the wall along -axis (downward drag)
    int contacts = 0;
  };
  const std::vector<WallState>& walls() const { return walls_; }
  std::vector<WallState>& walls() { return walls_; }
  const std::vector<contact::ContactHistory>& wall_histories() const { return wall_hist_; }
  std::vector<contact::ContactHistory>& wall_histories() {
    wall_live_stale_ = true;  // the caller may change them: look at every slot once more
    return wall_hist_;
  }
  bool motion_finished() const override;
  // Start-of-run placement: walls with start_gap move to rest that far above
  // the fibers; cycles without `upper` learn their start position.
  void place_walls(const Simulation& sim) override;
  double motion_end_time() const override;
  double total_fiber_volume() const { return fiber_volume_; }
  // Wetted height below the piston (downward-facing plane) above the bottom
  // (upward-facing plane); with no piston, the top of the fibers.
  double wetted_height(const Simulation& sim) const;
  // Fiber volume over the container volume below the wetted height (NaN
  // without a cylinder wall).
  double solid_fraction(const Simulation& sim) const;

 private:
  // The history of a contact that opened this step.
  struct Released {
    std::uint32_t pair;
    contact::ContactHistory history;
  };
  struct Elem {
    std::uint32_t n0, n1;
    int fiber, index, count;  // index within fiber, elements in fiber
    double radius, mass;
    int material;
  };
  // An active element-wall contact of this step (walls_ order of elements).
  struct WallHit {
    std::uint32_t element, slot;  // slot: (element * walls + wall) * kWallSlots + end
    contact::ContactType type;
    double s, fn, ft, delta;
    Eigen::Vector3d force_on_elem, point;
    double theta, contact_length;  // geometry of the law, for elastic_energy()
    double friction_s;             // where the friction acts (contact::wall_friction_point)
    Eigen::Vector3d friction;      // the tangential part of force_on_elem
    double profile_energy;         // contact::wall_profile_energy, for elastic_energy()
  };
  void update_candidates(const Simulation& sim);
  void fiber_pairs(const Simulation& sim);
  // Pair k: geometry, joint rule, laws, loads; false if not in contact.
  // Opened contacts append their history to *released.
  bool evaluate_pair(const Simulation& sim, std::size_t k, double dt, std::vector<Released>* released);
  void carry_over_joints(const Simulation& sim, double dt);
  std::int64_t find_pair(std::uint32_t i, std::uint32_t j) const;
  void wall_contacts(const Simulation& sim);
  contact::Segment segment(const Simulation& sim, std::size_t e) const {
    return contact::Segment{sim.nodes().x[elems_[e].n0], sim.nodes().x[elems_[e].n1]};
  }
  // Velocity of element e's material point at p (axis parameter s).
  Eigen::Vector3d point_velocity(const Simulation& sim, std::size_t e, double s,
                                 const Eigen::Vector3d& p) const {
    const auto& nd = sim.nodes();
    const Elem& el = elems_[e];
    const Eigen::Vector3d axis_pt = (1.0 - s) * nd.x[el.n0] + s * nd.x[el.n1];
    const Eigen::Vector3d v = (1.0 - s) * nd.v[el.n0] + s * nd.v[el.n1];
    const Eigen::Vector3d w = (1.0 - s) * nd.w[el.n0] + s * nd.w[el.n1];
    return v + w.cross(p - axis_pt);
  }

  ContactOptions copt_;
  std::vector<Material> mats_;
  std::vector<double> fiber_len_;
  bool fiber_fiber_ = false;
  contact::GeometryOptions gopt_;
  std::vector<Elem> elems_;
  std::vector<neighbor::Element> nelems_;
  std::vector<double> radius_;
  neighbor::VerletList list_;
  neighbor::Options nopt_;
  bool force_rebuild_ = false;
  std::vector<PairSlot> pairs_;
  // The part of a slot the skip test reads, kept apart so that skipped pairs
  // cost 24 bytes of streaming, not a whole slot: the axes were `margin`
  // farther apart than touching when the travel of the two elements summed
  // to `stamp` (see elem_travel_). Same order as pairs_; a pair without one
  // (margin < 0) is evaluated.
  struct PairBound {
    std::uint32_t i, j;
    double margin = -1.0, stamp = 0.0;
  };
  std::vector<PairBound> bounds_;
  // Node loads of the fiber-fiber contacts. Each pair writes one record per
  // side (force, lever moment, axis parameter: Eqs. 11-14 as
  // contact::distribute) into `side_loads_` (records 2k and 2k + 1 for pair
  // k). The gather then visits the elements fiber by fiber and sums, per
  // element, the weighted loads of its records in ascending pair order:
  // first its i-side records (pairs (e, j): a contiguous range of the list,
  // `iside_offset_`), then its j-side records (pairs (i, e): CSR
  // `jside_offset_` / `jside_`), and adds the two end sums to its nodes
  // (node n gets element n-1's end-1 sum, then element n's end-0 sum).
  // Each record is read once; the terms and their order per node do not
  // depend on the thread count (bitwise identical results). An inactive
  // pair's records are zero (adding +0.0 changes no sum except the sign of
  // a zero). Remade, all zero, after each list rebuild: every active pair is
  // evaluated (never skipped) before the next gather.
  struct SideLoad {
    Eigen::Vector3d f, m;
    double u;  // axis parameter: node0 gets (1 - u), node1 u
    static SideLoad zero() { return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0}; }
  };
  std::vector<std::uint32_t> iside_offset_;  // per element: its pairs (e, j) are [offset[e], offset[e+1])
  std::vector<std::uint32_t> jside_offset_;  // per element: CSR into jside_
  std::vector<std::uint32_t> jside_;         // pair indices k of pairs (i, e), ascending
  std::vector<std::uint32_t> jside_fill_;    // scratch of build_incidence
  std::vector<std::uint32_t> fiber_first_elem_;  // per fiber, its first element (+ one past the last)
  std::vector<SideLoad> side_loads_;
  void build_incidence();
  void gather_pairs(Simulation& sim);
  bool incidence_valid_ = false;  // the layout matches pairs_ (cleared by every rebuild)
  // This step's contacts that became active without history, and the
  // histories of contacts that opened (kept for this step only, for a
  // contact that reappears across a joint), by thread (static
  // schedule); then merged and sorted.
  std::vector<std::vector<std::uint32_t>> fresh_thread_;
  std::vector<std::uint32_t> fresh_;
  std::vector<std::vector<Released>> released_thread_;
  std::vector<Released> released_;       // merged, ascending pair
  std::vector<Released> released_late_;  // opened again while carrying over
  contact::ContactHistory* released_of(std::uint32_t pair);
  std::vector<contact::PairParams> ff_params_;  // per material pair (ma * nmat + mb)
  std::vector<contact::PairParams> fw_params_;  // per wall and material (w * nmat + m)
  int nmat_ = 1;
  std::vector<WallState> walls_;
  static constexpr std::size_t kWallSlots = 2;  // per (element, wall): one per element end
  std::vector<contact::ContactHistory> wall_hist_;   // elems x walls x kWallSlots
  // Per (element, wall): bit k set if slot k may hold a history, so that a
  // step clears only the slots of contacts that ended instead of writing all
  // elems x walls x kWallSlots histories (1 MB for the paper's bed).
  std::vector<std::uint8_t> wall_live_;
  bool wall_live_stale_ = true;  // set every bit before the next step (conservative)
  // Per element, the skip bound of its wall tests (see wall_contacts).
  struct WallGap {
    double gap = -1.0, stamp = 0.0;
  };
  std::vector<WallGap> wall_gap_;
  std::vector<Eigen::Vector3d> wall_prev_;  // wall points at the last call
  double wall_travel_ = 0.0;
  std::vector<WallHit> wall_hits_;                   // this step's wall contacts, by slot
  std::vector<std::vector<WallHit>> wall_hits_thread_;
  ContactStats stats_;
  double fiber_volume_ = 0.0;
  double dt_ = 0.0;
  int threads_ = 1;
  std::int64_t carried_ = 0;
  // Per element, the sum over steps of the larger displacement of its two
  // nodes (plus a round-off allowance): the distance of two element axes
  // shrinks by at most the sum of both elements' increases, so a pair whose
  // margin exceeds that since it was measured cannot touch and is skipped
  // exactly. Per element, not global: one fast fiber end does not force
  // every pair of a slow bed to be evaluated.
  std::vector<double> elem_travel_;
  std::vector<double> node_d2_;          // scratch: squared node displacement of the step
  std::vector<Eigen::Vector3d> x_prev_;  // positions at the last compute
  std::int64_t skipped_ = 0, evaluated_ = 0, skipped_walls_ = 0;
  bool skip_pairs_ = true;
};

}  // namespace fiberdem
