#pragma once
// Fiber-wall contacts: per element and wall, the contact geometry (plane or
// inside of the cylinder), the joint ownership rule and the laws; the
// step's contacts as a list of hits in slot order for the assembly pass.
// Owns the wall contact histories (elements x walls x kWallSlots) and the
// per-element skip bounds of the wall tests.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/travel_bounds.hpp"
#include "engine/wall_set.hpp"

namespace fiberdem {

// An active element-wall contact of this step.
struct WallHit {
  std::uint32_t element, slot;  // slot: (element * walls + wall) * kWallSlots + end
  contact::ContactType type;
  double s, fn, ft, delta;
  Eigen::Vector3d force_on_elem, point;
  double theta, contact_length;  // geometry of the law, for the elastic energy
  double friction_s;             // where the friction acts (contact::wall_friction_point)
  Eigen::Vector3d friction;      // the tangential part of force_on_elem
  double profile_energy;         // contact::wall_profile_energy, for the elastic energy
  // Flat walls (contact::plane_line_contact): the elastic normal force as
  // node loads (-grad U) and the node overlaps U(p0, p1) is evaluated from.
  Eigen::Vector3d line_f0 = Eigen::Vector3d::Zero(), line_f1 = Eigen::Vector3d::Zero();
  double line_p0 = 0.0, line_p1 = 0.0;
  bool line = false;
  bool sticking = false;  // the kernel's static flag (contact_records.hpp)
};

class FiberWallContacts {
 public:
  static constexpr std::size_t kWallSlots = 2;  // per (element, wall): one per element end

  FiberWallContacts() = default;
  FiberWallContacts(const ElementTable& el, const WallSet& walls, double max_overlap_ratio);

  // This step's contacts into hits() (slot order for any thread count).
  // `wall_travel` is this step's WallSet::update_travel().
  void run(const StepInput& in, const ElementTable& el, WallSet& walls, const TravelBounds& travel,
           double wall_travel);
  // True when no element can be touching any wall now: at the last run every
  // element was at least min_gap away from touching (its own bound), and
  // since then no node moved farther than the growth of
  // TravelBounds::scene_travel and no wall farther than the growth of the
  // walls' travel. The step's tests are then not run (skip_all).
  bool out_of_reach(double scene_travel, double wall_travel) const;
  // Instead of run(): no hit this step (out_of_reach was true).
  void skip_all(std::size_t elements) {
    hits_.clear();
    skipped_ += static_cast<std::int64_t>(elements);
  }
  const std::vector<WallHit>& hits() const { return hits_; }
  std::size_t wall_of(const WallHit& h, std::size_t walls) const {
    return (h.slot / kWallSlots) % walls;
  }

  const std::vector<contact::ContactHistory>& histories() const { return hist_; }
  // Replace the histories (a restored checkpoint): every slot is looked at
  // once more at the next run.
  void restore_histories(std::vector<contact::ContactHistory> h);

  // e plus the normal law energies, profile energies and Mindlin springs of
  // this step's wall contacts.
  double add_elastic_energy(double e, const ElementTable& el, const WallSet& walls) const;
  std::string check_health(const ElementTable& el, const WallSet& walls, std::int64_t step) const;

  void set_skipping(bool on) { skip_ = on; }
  std::int64_t skipped_wall_tests() const { return skipped_; }

 private:
  // One contact g of element e (segment sa) with wall w (`count` contacts
  // of the pair this step): its history slot, laws and hit.
  void evaluate(const StepInput& in, const ElementTable& el, const WallSet& walls, std::size_t e,
                std::size_t w, const contact::Segment& sa, const contact::ContactGeometry& g,
                const contact::WallLineContact* line, int count,
                std::array<bool, kWallSlots>& seen, std::vector<WallHit>& hits);
  // Clear the histories of the (element, wall) slots without a contact now.
  void clear_ended(std::size_t pair, std::size_t base, const std::array<bool, kWallSlots>& seen);

  double max_overlap_ratio_ = 0.5;
  contact::GeometryOptions gopt_;
  std::vector<contact::ContactHistory> hist_;  // elems x walls x kWallSlots
  // Per (element, wall): bit k set if slot k may hold a history, so that a
  // step clears only the slots of contacts that ended instead of writing all
  // elems x walls x kWallSlots histories (1 MB for the paper's bed).
  std::vector<std::uint8_t> live_;
  bool live_stale_ = true;  // set every bit before the next step (conservative)
  // Per element, the skip bound of its wall tests (see run).
  struct WallGap {
    double gap = -1.0, stamp = 0.0;
  };
  std::vector<WallGap> gap_;
  // The last run: the smallest distance from touching over all elements
  // (each element's own bound at that step), and the scene's and walls'
  // travel then. reach_valid_ is false until a run with skipping on.
  double min_gap_ = -1.0, scene_travel_at_run_ = 0.0, wall_travel_at_run_ = 0.0;
  bool reach_valid_ = false;
  std::vector<WallHit> hits_;  // this step's wall contacts, by slot
  std::vector<std::vector<WallHit>> hits_thread_;
  std::int64_t skipped_ = 0;
  bool skip_ = true;
};

}  // namespace fiberdem
